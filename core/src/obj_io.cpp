// OBJ reading and writing. tinyobjloader parses faces, groups and materials; a cheap pre-scan of the lines
// supplies what tinyobj does not keep: the line of every `v` and `f`, the `mtllib` names as written, the
// `usemtl` name of every face and which corners have a `vt`/`vn` field. The pre-scan also reads the `v` and
// `vt` numbers itself: tinyobj's number parser is not round-trip exact and reads nan/inf as 0.

#include "spin/obj_io.h"

#include "spin/atomic_write.h"

#include <tiny_obj_loader.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <map>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <system_error>
#include <unistd.h>
#include <unordered_map>

#include "obj_io_files.h"

namespace spin {

namespace fs = std::filesystem;
using namespace objfiles;

bool ObjModel::hasTexcoords() const {
  if (cornerVT.empty()) return false;
  return std::all_of(cornerVT.begin(), cornerVT.end(), [](int i) { return i >= 0; });
}

namespace {

bool isBlank(char c) {
  return c == ' ' || c == '\t';
}

std::string at(const std::string& path, int line) {
  return path + ":" + std::to_string(line) + ": ";
}

// Calls fn(lineNumber, begin, end) for every line, splitting like tinyobj (\n, \r\n and \r end a line). The
// range stops at an embedded NUL, as tinyobj parses the line's c_str(). fn returns false to stop.
template <class Fn>
void forEachLine(const std::string& text, Fn&& fn) {
  const char* const base = text.data();
  const size_t n = text.size();
  size_t pos = 0;
  int lineNo = 0;
  while (pos < n) {
    size_t end = pos;
    while (end < n && base[end] != '\n' && base[end] != '\r') ++end;
    ++lineNo;
    const char* b = base + pos;
    const char* e = base + end;
    if (const void* nul = std::memchr(b, '\0', end - pos)) e = static_cast<const char*>(nul);
    if (!fn(lineNo, b, e, pos)) return;
    pos = (end + 1 < n && base[end] == '\r' && base[end + 1] == '\n') ? end + 2 : end + 1;
  }
}

const char* skipBlanks(const char* p, const char* e) {
  while (p < e && isBlank(*p)) ++p;
  return p;
}

const char* tokenEnd(const char* p, const char* e) {
  while (p < e && !isBlank(*p)) ++p;
  return p;
}

// Character i of the line, '\0' past its end (tinyobj looks at the NUL-terminated buffer).
char charAt(const char* p, const char* e, size_t i) {
  return p + i < e ? p[i] : '\0';
}

// Exact number parsing (from_chars is locale independent and correctly rounded).
bool parseNumber(const char* b, const char* e, double& out) {
  if (b < e && *b == '+') {
    ++b;
    if (b < e && *b == '-') return false;
  }
  if (b == e) return false;
  const auto r = std::from_chars(b, e, out);
  if (r.ec == std::errc::result_out_of_range && r.ptr == e) {
    out = std::strtod(std::string(b, e).c_str(), nullptr); // overflow -> inf, underflow -> 0 or subnormal
    return true;
  }
  return r.ec == std::errc() && r.ptr == e;
}

// Reads up to `want` numbers of a statement; returns how many were read, -1 on a bad token (put in `bad`).
int parseNumbers(const char* p, const char* e, int want, double* out, std::string& bad) {
  int got = 0;
  while (got < want) {
    p = skipBlanks(p, e);
    if (p == e) break;
    const char* t = tokenEnd(p, e);
    if (!parseNumber(p, t, out[got])) {
      bad.assign(p, t);
      return -1;
    }
    ++got;
    p = t;
  }
  return got;
}

// An index: digits with an optional sign, and (checked in 64 bits before tinyobj narrows it to int) within
// int's range, so 4294967297 is refused instead of wrapping around to 1.
bool isIndexField(const char* b, const char* e) {
  if (b < e && (*b == '-' || *b == '+')) ++b;
  if (b == e) return false;
  unsigned long long value = 0;
  for (const char* p = b; p < e; ++p) {
    if (*p < '0' || *p > '9') return false;
    value = value * 10 + static_cast<unsigned>(*p - '0');
    if (value > 2147483647ull) return false;
  }
  return true;
}

bool isZeroField(const char* b, const char* e) {
  if (b < e && (*b == '-' || *b == '+')) ++b;
  for (const char* p = b; p < e; ++p)
    if (*p != '0') return false;
  return true;
}

enum : unsigned char { kHasVT = 1, kHasVN = 2 };

struct ScanFace {
  int line = 0;
  int firstCorner = 0; // into Scan::cornerFlags
  int material = -1;   // into Scan::usemtlNames
  size_t offset = 0;   // start of its line in the text
};

struct Scan {
  std::vector<Eigen::Vector3d> positions;
  std::vector<int> positionLine;
  std::vector<Eigen::Vector2d> texcoords;
  int nNormals = 0;
  std::vector<ScanFace> faces;
  std::vector<unsigned char> cornerFlags;           // per corner, kHasVT | kHasVN
  std::vector<std::pair<int, std::string>> mtllibs; // line, name
  std::vector<std::string> usemtlNames;             // distinct, non-empty
  std::vector<int> usemtlLine;                      // first line of each name

  int corners(size_t f) const {
    const size_t next = f + 1 < faces.size() ? faces[f + 1].firstCorner : cornerFlags.size();
    return static_cast<int>(next) - faces[f].firstCorner;
  }
};

// tinyobj's SplitString: split on ' ' with '\' escaping the next character.
std::vector<std::string> splitMtllib(const char* b, const char* e) {
  std::vector<std::string> names;
  std::string cur;
  bool escaping = false;
  auto flush = [&] {
    const size_t s = cur.find_first_not_of(" \t");
    if (s != std::string::npos) names.push_back(cur.substr(s, cur.find_last_not_of(" \t") - s + 1));
    cur.clear();
  };
  for (const char* p = b; p < e; ++p) {
    if (escaping) {
      escaping = false;
    } else if (*p == '\\') {
      escaping = true;
      continue;
    } else if (*p == ' ') {
      flush();
      continue;
    }
    cur += *p;
  }
  flush();
  return names;
}

// One corner token of a face: which optional fields it has; false when malformed.
bool classifyCorner(const char* b, const char* e, unsigned char& flags, bool& zero) {
  const char* s1 = std::find(b, e, '/');
  flags = 0;
  zero = false;
  if (!isIndexField(b, s1)) return false;
  zero = isZeroField(b, s1);
  if (s1 == e) return true;
  const char* s2 = std::find(s1 + 1, e, '/');
  if (s2 == e) { // v/vt
    if (!isIndexField(s1 + 1, e)) return false;
    zero = zero || isZeroField(s1 + 1, e);
    flags = kHasVT;
    return true;
  }
  if (std::find(s2 + 1, e, '/') != e) return false;
  if (!isIndexField(s2 + 1, e)) return false; // v/vt/vn or v//vn: vn required
  zero = zero || isZeroField(s2 + 1, e);
  flags = kHasVN;
  if (s2 > s1 + 1) {
    if (!isIndexField(s1 + 1, s2)) return false;
    zero = zero || isZeroField(s1 + 1, s2);
    flags |= kHasVT;
  }
  return true;
}

Status scanObj(const std::string& path, const std::string& text, Scan& s) {
  Status st;
  int currentMaterial = -1;
  std::unordered_map<std::string, int> materialIndex;
  forEachLine(text, [&](int line, const char* b, const char* e, size_t offset) {
    const char* p = skipBlanks(b, e);
    if (p == e || *p == '#') return true;
    const char c0 = charAt(p, e, 0), c1 = charAt(p, e, 1);
    if (c0 == 'v' && isBlank(c1)) {
      double xyz[3];
      std::string bad;
      const int got = parseNumbers(p + 2, e, 3, xyz, bad);
      if (got < 0) {
        st = Status::invalid(at(path, line) + "cannot read the vertex coordinate '" + bad + "'");
        return false;
      }
      if (got < 3) {
        st = Status::invalid(at(path, line) + "a vertex needs 3 coordinates, this one has " + std::to_string(got));
        return false;
      }
      if (!std::isfinite(xyz[0]) || !std::isfinite(xyz[1]) || !std::isfinite(xyz[2])) {
        // Decided here, used or not: an unused one would otherwise fail the export at the very end.
        st = Status::invalid(at(path, line) + "vertex " + std::to_string(s.positions.size() + 1) +
                             " has a non-finite coordinate");
        return false;
      }
      if (std::max({std::abs(xyz[0]), std::abs(xyz[1]), std::abs(xyz[2])}) > kMaxObjCoordinate) {
        // Squares of lengths must stay finite in the solver, and positions must fit a float to be drawn.
        st = Status::invalid(at(path, line) + "vertex " + std::to_string(s.positions.size() + 1) +
                             " has a coordinate beyond +-1e30 (scale the model down)");
        return false;
      }
      s.positions.emplace_back(xyz[0], xyz[1], xyz[2]);
      s.positionLine.push_back(line);
    } else if (c0 == 'v' && c1 == 'n' && isBlank(charAt(p, e, 2))) {
      ++s.nNormals;
    } else if (c0 == 'v' && c1 == 't' && isBlank(charAt(p, e, 2))) {
      double uv[2] = {0.0, 0.0};
      std::string bad;
      const int got = parseNumbers(p + 3, e, 2, uv, bad);
      if (got < 0) {
        st = Status::invalid(at(path, line) + "cannot read the texture coordinate '" + bad + "'");
        return false;
      }
      if (got < 1) {
        st = Status::invalid(at(path, line) + "a texture coordinate needs at least 1 value");
        return false;
      }
      if (!std::isfinite(uv[0]) || !std::isfinite(uv[1]) || std::abs(uv[0]) > kMaxObjCoordinate ||
          std::abs(uv[1]) > kMaxObjCoordinate) {
        st = Status::invalid(at(path, line) + "texture coordinate " + std::to_string(s.texcoords.size() + 1) +
                             " is not finite or beyond +-1e30");
        return false;
      }
      s.texcoords.emplace_back(uv[0], uv[1]);
    } else if (c0 == 'f' && isBlank(c1)) {
      ScanFace f;
      f.line = line;
      f.firstCorner = static_cast<int>(s.cornerFlags.size());
      f.material = currentMaterial;
      f.offset = offset;
      int n = 0;
      for (const char* q = skipBlanks(p + 2, e); q < e; q = skipBlanks(q, e)) {
        const char* t = tokenEnd(q, e);
        unsigned char flags;
        bool zero;
        if (!classifyCorner(q, t, flags, zero)) {
          st = Status::invalid(at(path, line) + "malformed face corner '" + std::string(q, t) +
                               "' (expected v, v/vt, v//vn or v/vt/vn with indices up to 2147483647)");
          return false;
        }
        if (zero) {
          st = Status::invalid(at(path, line) + "face corner '" + std::string(q, t) +
                               "' uses index 0 (OBJ indices start at 1)");
          return false;
        }
        s.cornerFlags.push_back(flags);
        ++n;
        q = t;
      }
      if (n < 3) {
        st = Status::invalid(at(path, line) + "face has fewer than 3 corners (" + std::to_string(n) + ")");
        return false;
      }
      s.faces.push_back(f);
    } else if (e - p >= 6 && std::strncmp(p, "usemtl", 6) == 0) {
      const char* q = skipBlanks(p + 6, e);
      const std::string name(q, tokenEnd(q, e));
      if (name.empty()) {
        currentMaterial = -1;
      } else {
        auto it = materialIndex.find(name);
        if (it == materialIndex.end()) {
          it = materialIndex.emplace(name, static_cast<int>(s.usemtlNames.size())).first;
          s.usemtlNames.push_back(name);
          s.usemtlLine.push_back(line);
        }
        currentMaterial = it->second;
      }
    } else if (e - p >= 7 && std::strncmp(p, "mtllib", 6) == 0 && isBlank(p[6])) {
      for (std::string& name : splitMtllib(p + 7, e)) s.mtllibs.emplace_back(line, std::move(name));
    }
    return true;
  });
  return st;
}

// Field `component` (0 v, 1 vt, 2 vn) of corner `k` of the face whose line starts at `offset`, as written.
std::string rawIndex(const std::string& text, size_t offset, int k, int component) {
  std::string result;
  forEachLine(text.substr(offset, text.find_first_of("\r\n", offset) - offset),
              [&](int, const char* b, const char* e, size_t) {
                const char* q = skipBlanks(b, e);
                q = skipBlanks(q + 1, e); // past `f`
                for (int i = 0; i < k && q < e; ++i) q = skipBlanks(tokenEnd(q, e), e);
                const char* t = tokenEnd(q, e);
                for (int c = 0; c < component && q < t; ++c) q = std::min(t, std::find(q, t, '/') + 1);
                result.assign(q, std::find(q, t, '/'));
                return false;
              });
  return result;
}

// "face refers to vertex 120 but the file defines 100 vertices" (relative indices explained).
std::string indexMessage(const std::string& raw, int resolved, int count, const char* what, const char* whats) {
  const long rawValue = std::strtol(raw.c_str(), nullptr, 10);
  std::string msg = std::string("face refers to ") + what + " " + raw;
  if (rawValue < 0) {
    const long before = static_cast<long>(resolved) - rawValue;
    msg += " (relative) but only " + std::to_string(before) + " " + (before == 1 ? what : whats) +
           " are defined before this line";
  } else {
    msg += " but the file defines " + std::to_string(count) + " " + (count == 1 ? what : whats);
  }
  return msg;
}

// "newmtl" name -> the .mtl that defines it (first definition wins, like tinyobj's map).
void scanMaterialLibrary(const fs::path& mtlPath, std::unordered_map<std::string, fs::path>& libraryOf) {
  std::string text, reason;
  if (!readWholeFile(mtlPath.string(), text, reason)) return;
  forEachLine(text, [&](int, const char* b, const char* e, size_t) {
    const char* p = skipBlanks(b, e);
    if (e - p >= 7 && std::strncmp(p, "newmtl", 6) == 0 && isBlank(p[6])) {
      std::string name(p + 7, e);
      name.erase(name.find_last_not_of(" \t") + 1);
      libraryOf.emplace(name, mtlPath);
    }
    return true;
  });
}

// What a file that is not a UTF-8 (or ASCII) text is: UTF-16 (a byte-order mark, or NUL bytes between ASCII
// ones), or binary (a NUL or another control character that no text has). "" for a text. A UTF-8 byte-order
// mark is blanked (three spaces keep every offset), as tinyobj would read it as part of the first statement.
std::string checkText(std::string& text) {
  const auto byte = [&](size_t i) { return static_cast<unsigned char>(text[i]); };
  if (text.size() >= 2 && ((byte(0) == 0xFF && byte(1) == 0xFE) || (byte(0) == 0xFE && byte(1) == 0xFF)))
    return "UTF-16 is not supported: save as UTF-8";
  if (text.size() >= 4 && ((byte(1) == 0 && byte(3) == 0 && byte(0) >= 0x20 && byte(0) < 0x80) ||
                           (byte(0) == 0 && byte(2) == 0 && byte(1) >= 0x20 && byte(1) < 0x80)))
    return "UTF-16 is not supported: save as UTF-8";
  if (text.size() >= 3 && byte(0) == 0xEF && byte(1) == 0xBB && byte(2) == 0xBF) text.replace(0, 3, "   ");
  for (size_t i = 0; i < text.size(); ++i) {
    const unsigned char c = byte(i);
    if (c < 0x20 && c != '\t' && c != '\n' && c != '\r' && c != '\f' && c != '\v' && c != 0x1A)
      return "not a text OBJ: binary data at byte " + std::to_string(i);
  }
  return "";
}

// tinyobj's material libraries, read through readWholeFile (a regular file of bounded size: never a FIFO or
// a device) from the OBJ's folder; a library that cannot be read is left out (the pre-scan warns).
class MaterialLibraryReader : public tinyobj::MaterialReader {
public:
  explicit MaterialLibraryReader(fs::path folder) : folder_(std::move(folder)) {}
  bool operator()(const std::string& name, std::vector<tinyobj::material_t>* materials,
                  std::map<std::string, int>* matMap, std::string* warn, std::string* err) override {
    std::string text, reason;
    if (!readWholeFile((folder_ / name).string(), text, reason)) {
      if (warn) *warn += "material library '" + name + "' cannot be read (" + reason + ")\n";
      return false;
    }
    std::istringstream in(text);
    std::string w, e;
    tinyobj::LoadMtl(matMap, materials, &in, &w, &e);
    if (warn) *warn += w;
    if (err) *err += e;
    return true;
  }

private:
  fs::path folder_;
};

// Whether any line is a face statement ("f" then a blank): a file without one is refused before it is parsed,
// which for a huge file of vertices alone saves the parse and all its memory (measured: 10^8 `v` lines took 81 s
// and 8.4 GB to say it had no faces; now one pass over the text).
bool hasFaceStatement(const std::string& text) {
  const char* p = text.data();
  const char* const end = p + text.size();
  while (p < end) {
    while (p < end && (*p == ' ' || *p == '\t')) ++p;
    if (p + 1 < end && *p == 'f' && (p[1] == ' ' || p[1] == '\t')) return true;
    const void* newline = std::memchr(p, '\n', static_cast<size_t>(end - p));
    if (!newline) break;
    p = static_cast<const char*>(newline) + 1;
  }
  return false;
}

Status readObjImpl(const std::string& path, ObjModel& out) {
  std::string text, reason;
  if (!readWholeFile(path, text, reason)) return Status::invalid(path + ": cannot open file (" + reason + ")");
  if (const std::string bad = checkText(text); !bad.empty()) return Status::invalid(path + ": " + bad);
  if (!hasFaceStatement(text)) return Status::invalid(path + ": the file has no faces");

  Scan scan;
  if (Status st = scanObj(path, text, scan); !st.ok()) return st;

  const fs::path objFolder = fs::absolute(fs::path(path)).parent_path();
  // tinyobj parses the text as read (so a file that changes meanwhile cannot disagree with the pre-scan).
  tinyobj::attrib_t attrib;
  std::vector<tinyobj::shape_t> shapes;
  std::vector<tinyobj::material_t> materials;
  std::string tinyWarning, tinyError;
  {
    std::istringstream in(text);
    MaterialLibraryReader libraries(objFolder);
    if (!tinyobj::LoadObj(&attrib, &shapes, &materials, &tinyWarning, &tinyError, &in, &libraries,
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

  ObjModel m;
  m.sourcePath = path;
  m.positions = std::move(scan.positions);
  m.positionLine = std::move(scan.positionLine);
  m.texcoords = std::move(scan.texcoords);
  m.normals.resize(scan.nNormals);
  for (int i = 0; i < scan.nNormals; ++i)
    m.normals[i] = Eigen::Vector3d(attrib.normals[3 * i], attrib.normals[3 * i + 1], attrib.normals[3 * i + 2]);

  // Material libraries as written; a missing one is a warning.
  std::unordered_map<std::string, fs::path> libraryOf; // material name -> .mtl defining it
  for (const auto& [line, name] : scan.mtllibs) {
    if (std::find(m.mtllibs.begin(), m.mtllibs.end(), name) != m.mtllibs.end()) continue;
    m.mtllibs.push_back(name);
    const fs::path mtlPath = objFolder / name;
    if (fileExists(mtlPath))
      scanMaterialLibrary(mtlPath, libraryOf);
    else
      m.warnings.push_back(at(path, line) + "material library '" + name + "' not found (looked for " +
                           mtlPath.lexically_normal().string() + ")");
  }

  // Materials: tinyobj's, then `usemtl` names no library defines (kept so that writing keeps them).
  for (const tinyobj::material_t& mat : materials) m.materialNames.push_back(mat.name);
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
          m.warnings.push_back(at(path, scan.usemtlLine[sf.material]) + "material '" + scan.usemtlNames[sf.material] +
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
  m.diffuseColors.assign(m.materialNames.size(), Eigen::Vector3d::Zero());
  for (size_t i = 0; i < materials.size(); ++i)
    for (int k = 0; k < 3; ++k)
      m.diffuseColors[i][k] =
          std::isfinite(materials[i].diffuse[k]) ? std::clamp<double>(materials[i].diffuse[k], 0, 1) : 0;
  for (size_t i = 0; i < materials.size(); ++i) {
    const std::string& tex = materials[i].diffuse_texname;
    if (tex.empty()) continue;
    const auto it = libraryOf.find(materials[i].name);
    const fs::path library = it != libraryOf.end() ? it->second.lexically_normal() : fs::path(path);
    const fs::path folder = it != libraryOf.end() ? it->second.parent_path() : objFolder;
    fs::path resolved = (folder / tex).lexically_normal();
    if (!fileExists(resolved) && tex.find('\\') != std::string::npos) {
      std::string slashed = tex;
      std::replace(slashed.begin(), slashed.end(), '\\', '/');
      const fs::path alt = (folder / slashed).lexically_normal();
      if (fileExists(alt)) resolved = alt;
    }
    if (fileExists(resolved))
      m.diffuseTextures[i] = resolved.string();
    else
      m.warnings.push_back(library.string() + ": texture '" + tex + "' of material '" + materials[i].name +
                           "' not found (looked for " + resolved.string() + ")");
  }
  if (!tinyError.empty()) m.warnings.push_back(path + ": " + tinyError);

  out = std::move(m);
  return Status::success();
}

} // namespace

Status readObj(const std::string& path, ObjModel& out) {
  try {
    return readObjImpl(path, out);
  } catch (const std::exception& e) {
    return Status::invalid(path + ": " + e.what());
  }
}

} // namespace spin
