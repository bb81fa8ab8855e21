// Writing OBJ files (atomically, normals recomputed, mtllib relative to the output) and making an export
// self-contained (its material libraries and their images copied beside it).

#include "spin/io/image.h"
#include "spin/io/obj_io.h"
#include "spin/mesh/polygon_triangulation.h"

#include "obj_io_files.h"
#include "spin/base/atomic_write.h"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>
#include <string>

namespace spin {

using namespace objfiles;

namespace {

// Checks that the model's arrays fit together (a generated model may be inconsistent).
Status checkModel(const ObjModel& model) {
  const int nP = model.nPolygons();
  const size_t nC = model.cornerV.size();
  auto bad = [](const std::string& what) { return Status::invalid("writeObj: inconsistent model: " + what); };
  if (model.polyStart.empty() || model.polyStart.front() != 0 || static_cast<size_t>(model.polyStart.back()) != nC)
    return bad("polyStart does not span the corners");
  for (int p = 0; p < nP; ++p)
    if (model.polyStart[p + 1] < model.polyStart[p]) return bad("polyStart is not increasing");
  if (!model.cornerVT.empty() && model.cornerVT.size() != nC) return bad("cornerVT size");
  if (!model.polyMaterial.empty() && model.polyMaterial.size() != static_cast<size_t>(nP))
    return bad("polyMaterial size");
  const int nV = static_cast<int>(model.positions.size()), nVT = static_cast<int>(model.texcoords.size());
  for (size_t c = 0; c < nC; ++c) {
    if (model.cornerV[c] < 0 || model.cornerV[c] >= nV) return bad("a corner's vertex index is out of range");
    if (!model.cornerVT.empty() && (model.cornerVT[c] < -1 || model.cornerVT[c] >= nVT))
      return bad("a corner's texture coordinate index is out of range");
  }
  for (int mat : model.polyMaterial)
    if (mat < -1 || mat >= static_cast<int>(model.materialNames.size())) return bad("a material index is out of range");
  return Status::success();
}

// Escapes a name for an `mtllib` line (tinyobj splits on ' ' with '\' as escape).
std::string escapeMtllib(const std::string& name) {
  std::string s;
  for (char c : name) {
    if (c == ' ' || c == '\\') s += '\\';
    s += c;
  }
  return s;
}

// The file's lines: header, v, vt, vn, then the faces grouped by material.
void writeBody(std::FILE* o, const ObjModel& model, const std::vector<Eigen::Vector3d>& positions,
               const std::vector<Eigen::Vector3d>& normals, const std::vector<std::string>& mtllibs);

Status writeObjImpl(const std::string& path, const ObjModel& model, const std::vector<Eigen::Vector3d>& positions) {
  if (positions.size() != model.positions.size())
    return Status::invalid(path + ": writeObj got " + std::to_string(positions.size()) +
                           " positions for a model with " + std::to_string(model.positions.size()) + " vertices");
  if (Status st = checkModel(model); !st.ok()) return st;
  for (size_t i = 0; i < positions.size(); ++i)
    if (!positions[i].allFinite())
      return Status::invalid(path + ": vertex " + std::to_string(i + 1) + " has a non-finite position");

  // Area-weighted vertex normals from the polygons' triangles, cut as the triangle mesh cuts them.
  std::vector<Eigen::Vector3d> normals(positions.size(), Eigen::Vector3d::Zero());
  PolygonTriangulator triangulator;
  for (int p = 0; p < model.nPolygons(); ++p) {
    const int s = model.polyStart[p], n = model.polyStart[p + 1] - s;
    const int* v = model.cornerV.data() + s;
    for (const auto& t : triangulator.triangulate(positions, v, n)) {
      const int a = v[t[0]], b = v[t[1]], c = v[t[2]];
      const Eigen::Vector3d w = (positions[b] - positions[a]).cross(positions[c] - positions[a]);
      normals[a] += w;
      normals[b] += w;
      normals[c] += w;
    }
  }

  // mtllib names relative to the output's folder.
  const fs::path outFolder = fs::absolute(fs::path(path)).parent_path();
  std::vector<std::string> mtllibs;
  for (const std::string& name : model.mtllibs) {
    if (model.sourcePath.empty()) {
      mtllibs.push_back(name);
      continue;
    }
    const fs::path original = (fs::absolute(fs::path(model.sourcePath)).parent_path() / name).lexically_normal();
    std::error_code ec;
    fs::path rel = fs::relative(original, outFolder, ec);
    mtllibs.push_back((ec || rel.empty() ? original : rel).generic_string());
  }

  // Written under a temporary name and renamed (or staged in an OutputGroup) by writeAtomically, which syncs it.
  return writeAtomically(path, [&](const std::string& tmp) {
    std::vector<char> buffer(1 << 20); // outlives the stream: fclose below flushes into it
    std::FILE* o = std::fopen(tmp.c_str(), "wb");
    if (!o) return false;
    std::setvbuf(o, buffer.data(), _IOFBF, buffer.size());
    writeBody(o, model, positions, normals, mtllibs);
    const bool written = std::fflush(o) == 0 && !std::ferror(o);
    const int err = errno;
    const bool closed = std::fclose(o) == 0;
    if (!written) errno = err ? err : EIO;
    return written && closed;
  });
}

// Lines of numbers through a small buffer: std::to_chars writes the shortest text that reads back as the same
// double (a round trip as exact as %.17g, and shorter), several times faster than fprintf's %.17g, which took
// 2.2 s for a 1.8M-face mesh's vertex, normal and face lines.
class LineWriter {
public:
  explicit LineWriter(std::FILE* o) : o_(o) {}
  ~LineWriter() { flush(); }
  LineWriter(const LineWriter&) = delete;
  LineWriter& operator=(const LineWriter&) = delete;
  LineWriter& text(const char* s) {
    for (; *s; ++s) room(), *p_++ = *s;
    return *this;
  }
  LineWriter& number(double x) { // shortest round trip
    room();
    *p_++ = ' ';
    p_ = std::to_chars(p_, end_, x).ptr;
    return *this;
  }
  LineWriter& number(double x, int precision) { // as %.{precision}g
    room();
    *p_++ = ' ';
    p_ = std::to_chars(p_, end_, x, std::chars_format::general, precision).ptr;
    return *this;
  }
  LineWriter& integer(int i) {
    room();
    p_ = std::to_chars(p_, end_, i).ptr;
    return *this;
  }
  LineWriter& end() { return text("\n"); }
  void flush() {
    if (p_ != buffer_) std::fwrite(buffer_, 1, static_cast<size_t>(p_ - buffer_), o_);
    p_ = buffer_;
  }

private:
  void room() { // every write above needs at most 32 characters (a double's shortest form is 24)
    if (end_ - p_ < 64) flush();
  }
  std::FILE* o_;
  char buffer_[1 << 16];
  char* p_ = buffer_;
  char* const end_ = buffer_ + sizeof buffer_;
};

void writeBody(std::FILE* o, const ObjModel& model, const std::vector<Eigen::Vector3d>& positions,
               const std::vector<Eigen::Vector3d>& normals, const std::vector<std::string>& mtllibs) {
  LineWriter line(o); // holds nothing before the vertex lines, so the header's fprintf lines come first
  const std::string& origin = model.originPath.empty() ? model.sourcePath : model.originPath;
  std::fprintf(o, "# Written by SpinPaint%s%s\n", origin.empty() ? "" : " from ",
               origin.empty() ? "" : fs::path(origin).filename().string().c_str());
  std::fprintf(o, "# %zu vertices, %d faces\n", positions.size(), model.nPolygons());
  for (const std::string& comment : model.headerComments) std::fprintf(o, "# %s\n", comment.c_str());
  for (const std::string& name : mtllibs) std::fprintf(o, "mtllib %s\n", escapeMtllib(name).c_str());
  for (const Eigen::Vector3d& v : positions) line.text("v").number(v.x()).number(v.y()).number(v.z()).end();
  for (const Eigen::Vector2d& t : model.texcoords) line.text("vt").number(t.x()).number(t.y()).end();
  for (const Eigen::Vector3d& n : normals) {
    const double len = n.norm();
    if (len > 0 && std::isfinite(len))
      line.text("vn").number(n.x() / len, 9).number(n.y() / len, 9).number(n.z() / len, 9).end();
    else
      line.text("vn 0 0 1").end();
  }
  int material = -1;
  for (int p = 0; p < model.nPolygons(); ++p) {
    const int mat = model.polyMaterial.empty() ? -1 : model.polyMaterial[p];
    if (mat != material) {
      if (mat >= 0)
        line.text("usemtl ").text(model.materialNames[mat].c_str()).end();
      else
        line.text("usemtl").end(); // back to no material
      material = mat;
    }
    line.text("f");
    for (int c = model.polyStart[p]; c < model.polyStart[p + 1]; ++c) {
      const int v = model.cornerV[c] + 1;
      const int vt = model.cornerVT.empty() ? -1 : model.cornerVT[c];
      line.text(" ").integer(v);
      if (vt >= 0)
        line.text("/").integer(vt + 1).text("/").integer(v);
      else
        line.text("//").integer(v);
    }
    line.end();
  }
}

} // namespace

Status writeObj(const std::string& path, const ObjModel& model, const std::vector<Eigen::Vector3d>& positions) {
  try {
    return writeObjImpl(path, model, positions);
  } catch (const std::exception& e) {
    return Status::fail(StatusCode::IoError, path + ": " + e.what());
  }
}

namespace {

// A file name the reader reads back and no export file can have: letters, digits, '.', '-' and '_' kept,
// anything else (spaces, separators, quotes) made '_'; at most 100 characters of it.
std::string safeFileName(const std::string& name) {
  std::string out;
  for (char c : name.substr(0, 100)) {
    const bool ok = std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == '_';
    out += ok ? c : '_';
  }
  while (!out.empty() && out.front() == '.') out.erase(out.begin()); // never hidden, never ".."
  return out.empty() ? std::string("texture") : out;
}

bool sameContents(const fs::path& a, const fs::path& b) {
  std::string x, y, reason;
  return readWholeFile(a.string(), x, reason) && readWholeFile(b.string(), y, reason) && x == y;
}

std::string materialLibraryText(const ObjModel& model, const std::vector<std::string>& textureNames) {
  std::ostringstream mtl;
  mtl << "# Written by SpinPaint: the materials as drawn (Kd, map_Kd)\n";
  for (std::size_t i = 0; i < model.materialNames.size(); ++i) {
    mtl << "\nnewmtl " << model.materialNames[i] << "\n";
    const Eigen::Vector3d kd = i < model.diffuseColors.size() ? model.diffuseColors[i] : Eigen::Vector3d::Zero();
    mtl << "Kd " << kd.x() << " " << kd.y() << " " << kd.z() << "\n";
    if (i < textureNames.size() && !textureNames[i].empty()) mtl << "map_Kd " << textureNames[i] << "\n";
  }
  return mtl.str();
}

} // namespace

Status copyMaterials(const ObjModel& model, const std::string& objPath, ObjModel& out,
                     std::vector<std::string>& warnings) {
  out = model;
  if (model.sourcePath.empty() || model.materialNames.empty()) return Status::success();
  std::error_code ec;
  const fs::path target = fs::absolute(fs::path(objPath), ec).parent_path();
  if (ec) return Status::fail(StatusCode::IoError, objPath + ": cannot resolve the export's folder");
  // Said of the OBJ, not of the first texture copied beside it.
  if (Status s = checkOutputPath(objPath); !s.ok()) return s;
  const std::string stem = fs::path(objPath).stem().string();
  const std::string library = stem + ".mtl";
  std::vector<std::string> names(model.materialNames.size()); // each material's map_Kd in the export
  std::map<std::string, std::string> copied;                  // source image (absolute) -> its name beside the OBJ
  std::set<std::string> undecodable;                          // images checked once that do not decode
  for (std::size_t i = 0; i < model.materialNames.size(); ++i) {
    const std::string& material = model.materialNames[i];
    const std::string written = i < model.diffuseTextureNames.size() ? model.diffuseTextureNames[i] : "";
    const std::string source = i < model.diffuseTextures.size() ? model.diffuseTextures[i] : "";
    if (source.empty()) {
      if (!written.empty())
        warnings.push_back("material '" + cutForMessage(material) + "': its texture '" + cutForMessage(written) +
                           "' was not found when the mesh was read; exported without it");
      continue;
    }
    auto it = copied.find(source);
    if (it == copied.end()) {
      if (undecodable.count(source)) continue; // said for the first material that names it
      if (Status decodes = checkImageDecodes(source, kMaxTexturePixels); !decodes.ok()) {
        warnings.push_back("material '" + cutForMessage(material) + "': texture " + source +
                           " is not copied: it does not decode as an image (" + decodes.message + ")");
        undecodable.insert(source);
        continue;
      }
      const fs::path image(source);
      if (fs::equivalent(image.parent_path(), target, ec) &&
          safeFileName(image.filename().string()) == image.filename().string()) {
        it = copied.emplace(source, image.filename().string()).first; // already beside the export, by a safe name
        names[i] = it->second;
        continue;
      }
      // The next free name: a file already there with other contents is never replaced.
      const std::string base = safeFileName(stem + "_" + image.stem().string());
      const std::string extension = safeFileName(image.extension().string());
      std::string name;
      bool present = false;
      for (int k = 1;; ++k) {
        name = base + (k == 1 ? "" : "-" + std::to_string(k)) + (image.extension().empty() ? "" : "." + extension);
        const bool taken = std::any_of(copied.begin(), copied.end(), [&](const auto& c) { return c.second == name; });
        if (taken || name == library || name == stem + ".obj") continue;
        const fs::path to = target / name;
        if (!fs::exists(to, ec)) break;
        if (fs::is_regular_file(to, ec) && (fs::equivalent(to, image, ec) || sameContents(to, image))) {
          present = true; // this image, from an earlier export
          break;
        }
      }
      if (!present) {
        const Status s = writeAtomically((target / name).string(), [&](const std::string& tmp) {
          std::error_code copyError;
          return fs::copy_file(image, tmp, fs::copy_options::overwrite_existing, copyError) && !copyError;
        });
        if (!s.ok()) return s;
      }
      it = copied.emplace(source, name).first;
    }
    names[i] = it->second;
  }
  if (Status s = writeTextAtomically((target / library).string(), materialLibraryText(model, names)); !s.ok()) return s;
  out.mtllibs = {library};
  out.diffuseTextures.assign(model.materialNames.size(), std::string());
  for (std::size_t i = 0; i < names.size(); ++i)
    if (!names[i].empty()) out.diffuseTextures[i] = (target / names[i]).string();
  out.diffuseTextureNames = names;
  if (out.originPath.empty()) out.originPath = model.sourcePath; // the header still names the mesh it came from
  out.sourcePath = (target / (stem + ".obj")).string();          // writeObj writes the names relative to this folder
  return Status::success();
}

} // namespace spin
