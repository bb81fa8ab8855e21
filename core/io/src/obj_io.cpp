// OBJ reading. tinyobjloader parses faces, groups and materials; the pre-scan (obj_scan.cpp) supplies what
// tinyobj does not keep: the line of every `v` and `f`, the `mtllib` names as written, the `usemtl` name of every
// face and which corners have a `vt`/`vn` field, and the `v` and `vt` numbers themselves.

#include "spin/io/obj_io.h"

#include "spin/base/atomic_write.h"

#include <tiny_obj_loader.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <system_error>
#include <unistd.h>
#include <unordered_map>
#include <unordered_set>

#include "obj_io_files.h"
#include "obj_scan.h"

namespace spin {

namespace fs = std::filesystem;
using namespace objfiles;
using namespace objscan;

namespace {

// What is kept of a tinyobj material: a material_t is 2.7 kB (every map and option of the format), so 10^6
// materials held as material_t cost 2.7 GB for a 28 MB library.
struct MaterialSummary {
  std::string name, diffuseTexture;
  double diffuse[3] = {0, 0, 0};
  int library = 0; // into MaterialLibraryReader::libraries
};

// tinyobj's material libraries, read through readWholeFile (a regular file of bounded size: never a FIFO or
// a device) from the OBJ's folder; a library that cannot be read is left out (the pre-scan warns). The library
// is parsed by tinyobj in pieces of kMaterialsPerPiece `newmtl` statements (a material's statements all follow
// its `newmtl`, so the pieces parse as the whole would), each kept as MaterialSummary: the peak is one piece of
// material_t, not the library. tinyobj's own list stays empty; its name map holds indices into `summaries`.
class MaterialLibraryReader : public tinyobj::MaterialReader {
public:
  static constexpr int kMaterialsPerPiece = 1024;
  std::vector<MaterialSummary> summaries;
  std::vector<fs::path> libraries; // the .mtl files read, in order

  explicit MaterialLibraryReader(fs::path folder) : folder_(std::move(folder)) {}
  bool operator()(const std::string& name, std::vector<tinyobj::material_t>*, std::map<std::string, int>* matMap,
                  std::string* warn, std::string* err) override {
    std::string text, reason;
    const fs::path library = folder_ / name;
    if (!readWholeFile(library.string(), text, reason)) {
      if (warn) *warn += "material library '" + cutForMessage(name) + "' cannot be read (" + reason + ")\n";
      return false;
    }
    libraries.push_back(library);
    std::string w, e;
    const std::vector<size_t> starts = objscan::materialPieces(text, kMaterialsPerPiece);
    for (size_t k = 0; k < starts.size(); ++k) {
      const size_t end = k + 1 < starts.size() ? starts[k + 1] : text.size();
      std::istringstream in(text.substr(starts[k], end - starts[k]));
      std::vector<tinyobj::material_t> piece;
      std::map<std::string, int> pieceMap;
      std::string pieceWarning, pieceError; // LoadMtl replaces what they held
      tinyobj::LoadMtl(&pieceMap, &piece, &in, &pieceWarning, &pieceError);
      w += pieceWarning;
      e += pieceError;
      for (const tinyobj::material_t& mat : piece) {
        matMap->emplace(mat.name, static_cast<int>(summaries.size())); // the first of a name wins, as in tinyobj
        MaterialSummary& s = summaries.emplace_back();
        s.name = mat.name;
        s.diffuseTexture = mat.diffuse_texname;
        for (int c = 0; c < 3; ++c) s.diffuse[c] = mat.diffuse[c];
        s.library = static_cast<int>(libraries.size()) - 1;
      }
    }
    if (warn) *warn += w;
    if (err) *err += e;
    return true;
  }

private:
  fs::path folder_;
};

Status readObjImpl(const std::string& path, ObjModel& out) {
  std::string text, reason;
  if (!readWholeFile(path, text, reason)) return Status::invalid(reason);
  if (const std::string bad = checkText(text); !bad.empty()) return Status::invalid(path + ": " + bad);
  if (!hasFaceStatement(text)) return Status::invalid(path + ": the file has no faces");

  Scan scan;
  if (Status st = scanObj(path, text, scan); !st.ok()) return st;

  const fs::path objFolder = fs::absolute(fs::path(path)).parent_path();
  // tinyobj parses the text as read (so a file that changes meanwhile cannot disagree with the pre-scan).
  tinyobj::attrib_t attrib;
  std::vector<tinyobj::shape_t> shapes;
  std::vector<tinyobj::material_t> unused; // the libraries' materials are in `libraries.summaries`
  std::string tinyWarning, tinyError;
  MaterialLibraryReader libraries(objFolder);
  {
    std::istringstream in(text);
    if (!tinyobj::LoadObj(&attrib, &shapes, &unused, &tinyWarning, &tinyError, &in, &libraries,
                          /*triangulate=*/false, /*default_vcols_fallback=*/false)) {
      std::string err = tinyError;
      while (!err.empty() && (err.back() == '\n' || err.back() == '.')) err.pop_back();
      if (err.empty()) err = "cannot parse the file";
      const size_t l = err.rfind("line ");
      const int line = l == std::string::npos ? 0 : std::atoi(err.c_str() + l + 5);
      return Status::invalid(line > 0 ? at(path, line) + err : path + ": " + err);
    }
  }

  auto mismatch = [&](const char* what) {
    return Status::fail(StatusCode::InternalError,
                        path + ": the line pre-scan and tinyobjloader disagree about the " + what);
  };
  if (attrib.vertices.size() != 3 * scan.positions.size()) return mismatch("vertices");
  if (attrib.texcoords.size() != 2 * scan.texcoords.size()) return mismatch("texture coordinates");
  if (attrib.normals.size() != 3 * static_cast<size_t>(scan.nNormals)) return mismatch("normals");

  // tinyobj's own copies of the coordinates are not used (the pre-scan has them in double precision): freed
  // before the model is built, so the peak is the text, the scan and tinyobj's faces, not two copies of each vertex.
  std::vector<tinyobj::real_t>().swap(attrib.vertices);
  std::vector<tinyobj::real_t>().swap(attrib.vertex_weights);
  std::vector<tinyobj::real_t>().swap(attrib.texcoords);
  std::vector<tinyobj::real_t>().swap(attrib.texcoord_ws);
  std::vector<tinyobj::real_t>().swap(attrib.colors);
  const std::vector<MaterialSummary>& materials = libraries.summaries;

  ObjModel m;
  m.sourcePath = path;
  m.positions = std::move(scan.positions);
  m.positionLine = std::move(scan.positionLine);
  m.texcoords = std::move(scan.texcoords);
  m.normals.resize(scan.nNormals);
  for (int i = 0; i < scan.nNormals; ++i)
    m.normals[i] = Eigen::Vector3d(attrib.normals[3 * i], attrib.normals[3 * i + 1], attrib.normals[3 * i + 2]);

  // Material libraries as written; a missing one is a warning.
  std::unordered_set<std::string> seenLibraries; // a name given again is read once (in linear time)
  for (const auto& [line, name] : scan.mtllibs) {
    if (!seenLibraries.insert(name).second) continue;
    m.mtllibs.push_back(name);
    const fs::path mtlPath = objFolder / name;
    if (!fileExists(mtlPath))
      m.warnings.push_back(at(path, line) + "material library '" + cutForMessage(name) + "' not found (looked for " +
                           cutForMessage(mtlPath.lexically_normal().string(), kMaxPathInMessage) + ")");
  }

  // Materials: tinyobj's, then `usemtl` names no library defines (kept so that writing keeps them).
  for (const MaterialSummary& mat : materials) m.materialNames.push_back(mat.name);
  std::vector<int> extraMaterial(scan.usemtlNames.size(), -1);

  const int nV = static_cast<int>(m.positions.size());
  const int nVT = static_cast<int>(m.texcoords.size());
  const int nVN = scan.nNormals;
  const size_t nCorners = scan.cornerFlags.size();
  m.polyStart.reserve(scan.faces.size() + 1);
  m.cornerV.reserve(nCorners);
  m.cornerVT.reserve(nCorners);
  m.cornerVN.reserve(nCorners);
  m.polyMaterial.reserve(scan.faces.size());
  m.polyLine.reserve(scan.faces.size());

  // Shapes in order are the faces in file order (tinyobj flushes a group at every `g`, `o` and `usemtl`
  // change and appends); corner counts are checked face by face to make sure the two stay aligned.
  size_t face = 0;
  for (const tinyobj::shape_t& shape : shapes) {
    const tinyobj::mesh_t& mesh = shape.mesh;
    size_t idx = 0;
    for (size_t f = 0; f < mesh.num_face_vertices.size(); ++f, ++face) {
      if (face >= scan.faces.size()) return mismatch("faces");
      const ScanFace& sf = scan.faces[face];
      const int n = scan.corners(face);
      // tinyobj stores the corner count in an unsigned char but keeps every corner's indices.
      if ((n & 0xff) != mesh.num_face_vertices[f] || idx + n > mesh.indices.size()) return mismatch("faces");
      for (int k = 0; k < n; ++k) {
        const tinyobj::index_t& ix = mesh.indices[idx + k];
        const unsigned char flags = scan.cornerFlags[sf.firstCorner + k];
        if (ix.vertex_index < 0 || ix.vertex_index >= nV)
          return Status::invalid(at(path, sf.line) + indexMessage(rawIndex(text, sf.offset, k, 0), ix.vertex_index, nV,
                                                                  "vertex", "vertices"));
        int vt = -1, vn = -1;
        if (flags & kHasVT) {
          if (ix.texcoord_index < 0 || ix.texcoord_index >= nVT)
            return Status::invalid(at(path, sf.line) + indexMessage(rawIndex(text, sf.offset, k, 1), ix.texcoord_index,
                                                                    nVT, "texture coordinate", "texture coordinates"));
          vt = ix.texcoord_index;
        } else if (ix.texcoord_index != -1) {
          return mismatch("faces");
        }
        if (flags & kHasVN) {
          if (ix.normal_index < 0 || ix.normal_index >= nVN)
            return Status::invalid(at(path, sf.line) + indexMessage(rawIndex(text, sf.offset, k, 2), ix.normal_index,
                                                                    nVN, "normal", "normals"));
          vn = ix.normal_index;
        } else if (ix.normal_index != -1) {
          return mismatch("faces");
        }
        m.cornerV.push_back(ix.vertex_index);
        m.cornerVT.push_back(vt);
        m.cornerVN.push_back(vn);
      }
      idx += n;
      m.polyStart.push_back(static_cast<int>(m.cornerV.size()));
      m.polyLine.push_back(sf.line);

      int mat = f < mesh.material_ids.size() ? mesh.material_ids[f] : -1;
      if (mat >= static_cast<int>(materials.size())) return mismatch("materials");
      if (mat < 0 && sf.material >= 0) {
        int& extra = extraMaterial[sf.material];
        if (extra < 0) {
          extra = static_cast<int>(m.materialNames.size());
          m.materialNames.push_back(scan.usemtlNames[sf.material]);
          m.warnings.push_back(at(path, scan.usemtlLine[sf.material]) + "material '" +
                               cutForMessage(scan.usemtlNames[sf.material]) +
                               "' is not defined in any material library");
        }
        mat = extra;
      }
      m.polyMaterial.push_back(mat);
    }
    if (idx != mesh.indices.size()) return mismatch("faces");
  }
  if (face != scan.faces.size()) return mismatch("faces");

  // map_Kd relative to the folder of the .mtl that defines the material; "" when missing (with a warning).
  m.diffuseTextures.assign(m.materialNames.size(), std::string());
  m.diffuseTextureNames.assign(m.materialNames.size(), std::string());
  m.diffuseColors.assign(m.materialNames.size(), Eigen::Vector3d::Zero());
  for (size_t i = 0; i < materials.size(); ++i)
    for (int k = 0; k < 3; ++k)
      m.diffuseColors[i][k] =
          std::isfinite(materials[i].diffuse[k]) ? std::clamp<double>(materials[i].diffuse[k], 0, 1) : 0;
  // Each texture name is resolved once per folder (a file may give 10^5 materials the same map_Kd, and resolving
  // can list a folder); a missing one is said once, with how many other materials name it.
  struct Resolved {
    std::string path;
    int warning = -1, others = 0; // the warning about it, the further materials that name it
  };
  std::unordered_map<std::string, Resolved> resolvedNames;
  for (size_t i = 0; i < materials.size(); ++i) {
    const std::string& tex = materials[i].diffuseTexture;
    if (tex.empty()) continue;
    const fs::path& definedIn = libraries.libraries[materials[i].library];
    const fs::path library = definedIn.lexically_normal();
    const fs::path folder = definedIn.parent_path();
    m.diffuseTextureNames[i] = tex;
    const auto [known, isNew] = resolvedNames.try_emplace(library.string() + '\n' + tex);
    Resolved& r = known->second;
    if (isNew) {
      r.path = resolveMaterialFile(folder, tex);
      if (r.path.empty()) {
        r.warning = static_cast<int>(m.warnings.size());
        m.warnings.push_back(cutForMessage(library.string(), kMaxPathInMessage) + ": texture '" + cutForMessage(tex) +
                             "' of material '" + cutForMessage(materials[i].name) + "' not found (looked for " +
                             cutForMessage((folder / tex).lexically_normal().string(), kMaxPathInMessage) + ")");
      }
    } else if (r.warning >= 0) {
      ++r.others;
    }
    m.diffuseTextures[i] = r.path;
  }
  for (const auto& [name, r] : resolvedNames)
    if (r.warning >= 0 && r.others > 0)
      m.warnings[r.warning] += " and of " + std::to_string(r.others) + " other materials";
  if (!tinyError.empty()) m.warnings.push_back(path + ": " + tinyError);

  out = std::move(m);
  return Status::success();
}

} // namespace

std::string resolveMaterialFile(const fs::path& folder, const std::string& name) {
  if (name.empty() || name.size() > 4096 || name.find('\0') != std::string::npos) return {};
  std::error_code ec;
  const auto regular = [&ec](const fs::path& p) { return fs::is_regular_file(p, ec); };
  std::vector<std::string> spellings{name};
  if (name.find('\\') != std::string::npos) { // a Windows path: .\Tex.jpg, maps\Tex.jpg
    std::string slashed = name;
    std::replace(slashed.begin(), slashed.end(), '\\', '/');
    spellings.push_back(slashed);
  }
  for (const std::string& s : spellings) {
    const fs::path p = fs::path(s).is_absolute() ? fs::path(s) : folder / s;
    if (regular(p)) return p.lexically_normal().string();
  }
  // The same name in another case (files made on a case-insensitive disk): the folder's one match, if unique.
  const fs::path wanted = fs::path(spellings.back());
  const fs::path dir = (wanted.is_absolute() ? wanted.parent_path() : (folder / wanted).parent_path());
  const auto lower = [](std::string t) {
    for (char& c : t) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return t;
  };
  const std::string key = lower(wanted.filename().string());
  std::string found;
  int entries = 0;
  for (fs::directory_iterator d(dir, ec), end; !ec && d != end && entries < 100000; d.increment(ec), ++entries)
    if (lower(d->path().filename().string()) == key && regular(d->path())) {
      if (!found.empty()) return {}; // two candidates: neither is chosen
      found = d->path().lexically_normal().string();
    }
  return found;
}

Status readObj(const std::string& path, ObjModel& out) {
  try {
    return readObjImpl(path, out);
  } catch (const std::exception& e) {
    return Status::invalid(path + ": " + e.what());
  }
}

Status loadMesh(const std::string& path, ObjModel& model, TriMesh& mesh) {
  ObjModel m;
  if (Status st = readObj(path, m); !st.ok()) return st;
  TriMesh t;
  if (Status st = buildTriMesh(m, t); !st.ok()) return st;
  model = std::move(m);
  mesh = std::move(t);
  return Status::success();
}

} // namespace spin
