// PLY reading (ASCII, binary little and big endian), our own bounded reader: the header's elements and
// properties, then `vertex` (x y z; texture coordinates as s/t, u/v, texture_u/texture_v or texture_s/texture_t;
// colours and normals are skipped: the model holds neither), `face` (vertex_indices or vertex_index, and a
// per-corner `texcoord` list as MeshLab writes it) and any other element skipped. "comment TextureFile NAME"
// names the texture, as MeshLab writes it.

#include "spin/io/mesh_io.h"

#include "mesh_read_util.h"

#include <filesystem>
#include <string>

namespace spin {

using namespace meshread;

namespace {

enum class Type { None, I8, U8, I16, U16, I32, U32, F32, F64 };

Type typeOf(std::string_view s) {
  if (s == "char" || s == "int8") return Type::I8;
  if (s == "uchar" || s == "uint8") return Type::U8;
  if (s == "short" || s == "int16") return Type::I16;
  if (s == "ushort" || s == "uint16") return Type::U16;
  if (s == "int" || s == "int32") return Type::I32;
  if (s == "uint" || s == "uint32") return Type::U32;
  if (s == "float" || s == "float32") return Type::F32;
  if (s == "double" || s == "float64") return Type::F64;
  return Type::None;
}

int sizeOf(Type t) {
  switch (t) {
  case Type::I8:
  case Type::U8:
    return 1;
  case Type::I16:
  case Type::U16:
    return 2;
  case Type::I32:
  case Type::U32:
  case Type::F32:
    return 4;
  case Type::F64:
    return 8;
  case Type::None:
    break;
  }
  return 0;
}

bool isInteger(Type t) {
  return t != Type::F32 && t != Type::F64;
}

struct Property {
  std::string name;
  Type type = Type::None;      // the value's type (the items' for a list)
  Type countType = Type::None; // None: not a list
};

struct Element {
  std::string name;
  std::uint64_t count = 0;
  std::vector<Property> props;
  int headerLine = 0;
};

enum class Format { Ascii, Little, Big };

// Reads values one by one from the body, ASCII or binary, saying where it is for messages.
class Body {
public:
  Body(const std::string& text, std::size_t pos, int line, Format f)
      : text_(text), pos_(pos), tok_(text, pos, line), format_(f) {}

  // One value of type t as a double; false with `error` set at the end of the file or on a bad token.
  bool value(Type t, double& out, std::string& error) {
    if (format_ == Format::Ascii) {
      std::string_view w;
      if (!tok_.next(w)) return fail("the file ends early", error);
      if (isInteger(t)) {
        long long i;
        if (!parseInt(w, i)) return fail("'" + cutForMessage(std::string(w), 40) + "' is not an integer", error);
        out = static_cast<double>(i);
      } else if (!parseDouble(w, out)) {
        return fail("'" + cutForMessage(std::string(w), 40) + "' is not a finite number", error);
      }
      return true;
    }
    const int n = sizeOf(t);
    if (text_.size() - pos_ < static_cast<std::size_t>(n)) return fail("the file ends early (truncated)", error);
    const bool le = format_ == Format::Little;
    const char* p = text_.data() + pos_;
    pos_ += static_cast<std::size_t>(n);
    switch (t) {
    case Type::I8:
      out = static_cast<signed char>(*p);
      break;
    case Type::U8:
      out = static_cast<unsigned char>(*p);
      break;
    case Type::I16:
      out = load<std::int16_t>(p, le);
      break;
    case Type::U16:
      out = load<std::uint16_t>(p, le);
      break;
    case Type::I32:
      out = load<std::int32_t>(p, le);
      break;
    case Type::U32:
      out = load<std::uint32_t>(p, le);
      break;
    case Type::F32:
      out = load<float>(p, le);
      break;
    case Type::F64:
      out = load<double>(p, le);
      break;
    case Type::None:
      break;
    }
    if (!std::isfinite(out)) return fail("a value is not a finite number", error);
    return true;
  }
  int line() const { return format_ == Format::Ascii ? tok_.line() : 0; }
  std::size_t remaining() const { return format_ == Format::Ascii ? tok_.remaining() : text_.size() - pos_; }

private:
  template <class T>
  static double load(const char* p, bool le) {
    T v;
    loadBytes(p, sizeof(T), le, &v);
    return static_cast<double>(v);
  }
  bool fail(const std::string& what, std::string& error) {
    error = what;
    return false;
  }
  const std::string& text_;
  std::size_t pos_;
  Tokens tok_;
  Format format_;
};

struct Header {
  Format format = Format::Ascii;
  std::vector<Element> elements;
  std::string textureName;
  std::size_t bodyStart = 0;
  int bodyLine = 1;
};

Status parseHeader(const std::string& path, const std::string& text, Header& h) {
  std::size_t pos = 0;
  int line = 0;
  std::string l;
  bool sawFormat = false;
  while (nextLine(text, pos, l)) {
    ++line;
    if (!l.empty() && l.back() == '\r') l.pop_back();
    const std::string at = path + ":" + std::to_string(line) + ": ";
    if (line == 1) {
      if (l != "ply") return Status::invalid(at + "not a PLY file (expected 'ply')");
      continue;
    }
    Tokens tok(l, 0, line);
    std::string_view w;
    if (!tok.next(w)) continue;
    if (w == "end_header") {
      if (!sawFormat) return Status::invalid(at + "no 'format' line before end_header");
      h.bodyStart = pos;
      h.bodyLine = line + 1;
      return Status::success();
    }
    if (w == "comment" || w == "obj_info") {
      std::string_view key, name;
      if (w == "comment" && tok.next(key) && key == "TextureFile" && tok.next(name)) {
        const std::size_t start = static_cast<std::size_t>(name.data() - l.data());
        h.textureName = l.substr(start);
        while (!h.textureName.empty() && h.textureName.back() == ' ') h.textureName.pop_back();
      }
      continue;
    }
    if (w == "format") {
      std::string_view f, v;
      if (!tok.next(f) || !tok.next(v) || v != "1.0") return Status::invalid(at + "expected 'format FORMAT 1.0'");
      if (f == "ascii")
        h.format = Format::Ascii;
      else if (f == "binary_little_endian")
        h.format = Format::Little;
      else if (f == "binary_big_endian")
        h.format = Format::Big;
      else
        return Status::invalid(at + "unknown format '" + cutForMessage(std::string(f), 40) + "'");
      sawFormat = true;
      continue;
    }
    if (w == "element") {
      std::string_view name, count;
      long long n = 0;
      if (!tok.next(name) || !tok.next(count) || !parseInt(count, n) || n < 0)
        return Status::invalid(at + "expected 'element NAME COUNT'");
      Element& e = h.elements.emplace_back();
      e.name = std::string(name);
      e.count = static_cast<std::uint64_t>(n);
      e.headerLine = line;
      continue;
    }
    if (w == "property") {
      if (h.elements.empty()) return Status::invalid(at + "a property before any element");
      Property p;
      std::string_view t1, t2, t3, name;
      if (!tok.next(t1)) return Status::invalid(at + "expected 'property TYPE NAME'");
      if (t1 == "list") {
        if (!tok.next(t2) || !tok.next(t3) || !tok.next(name))
          return Status::invalid(at + "expected 'property list COUNT-TYPE TYPE NAME'");
        p.countType = typeOf(t2);
        p.type = typeOf(t3);
        if (p.countType == Type::None || !isInteger(p.countType) || p.type == Type::None)
          return Status::invalid(at + "unknown list types '" + cutForMessage(std::string(t2), 20) + " " +
                                 cutForMessage(std::string(t3), 20) + "'");
      } else {
        p.type = typeOf(t1);
        if (p.type == Type::None || !tok.next(name))
          return Status::invalid(at + "unknown property type '" + cutForMessage(std::string(t1), 40) + "'");
      }
      p.name = std::string(name);
      h.elements.back().props.push_back(p);
      continue;
    }
    return Status::invalid(at + "unknown header line '" + cutForMessage(std::string(w), 40) + "'");
  }
  return Status::invalid(path + ": the header has no end_header");
}

int find(const Element& e, std::initializer_list<const char*> names) {
  for (const char* n : names)
    for (std::size_t k = 0; k < e.props.size(); ++k)
      if (e.props[k].name == n && e.props[k].countType == Type::None) return static_cast<int>(k);
  return -1;
}

} // namespace

Status readPly(const std::string& path, const std::string& text, ObjModel& out) {
  out = ObjModel();
  out.sourcePath = path;
  Header h;
  if (Status s = parseHeader(path, text, h); !s.ok()) return s;
  // Every count against the bytes left: an ASCII value takes at least 2 bytes, a binary one its size.
  const std::uint64_t left = text.size() - h.bodyStart;
  std::uint64_t need = 0;
  for (const Element& e : h.elements) {
    std::uint64_t per = 0;
    for (const Property& p : e.props)
      per += h.format == Format::Ascii
                 ? 2
                 : static_cast<std::uint64_t>(sizeOf(p.countType == Type::None ? p.type : p.countType));
    if (per == 0 && e.count > 0)
      return Status::invalid(path + ":" + std::to_string(e.headerLine) + ": element '" + cutForMessage(e.name, 40) +
                             "' has no properties");
    if (per && e.count > left / per)
      return Status::invalid(path + ":" + std::to_string(e.headerLine) + ": " + std::to_string(e.count) + " " +
                             cutForMessage(e.name, 40) + " elements do not fit in the " + std::to_string(left) +
                             " bytes after the header");
    need += per * e.count;
  }
  if (need > left)
    return Status::invalid(path + ": the elements the header declares need at least " + std::to_string(need) +
                           " bytes, the file has " + std::to_string(left) +
                           " after the header (truncated, or the counts are wrong)");
  const bool hasUV = !h.textureName.empty();
  if (hasUV) {
    out.materialNames.push_back("texture");
    out.diffuseTextureNames.push_back(h.textureName);
    const std::string file =
        resolveMaterialFile(std::filesystem::absolute(std::filesystem::path(path)).parent_path(), h.textureName);
    out.diffuseTextures.push_back(file);
    out.diffuseColors.push_back(Eigen::Vector3d::Zero());
    if (file.empty()) out.warnings.push_back("texture '" + cutForMessage(h.textureName) + "' not found");
  }
  Body body(text, h.bodyStart, h.bodyLine, h.format);
  std::string error;
  bool sawVertex = false, sawFace = false;
  std::vector<int> corners;
  std::vector<double> uvList;
  std::vector<Eigen::Vector2d> vertexUV, cornerUV; // per vertex (s t), per corner (the face's texcoord list)
  std::vector<int> faceStart{0}, faceCorners, faceLines;
  bool faceUV = false;
  for (const Element& e : h.elements) {
    const bool isVertex = e.name == "vertex" && !sawVertex, isFace = e.name == "face" && !sawFace;
    const int ix = find(e, {"x"}), iy = find(e, {"y"}), iz = find(e, {"z"});
    const int is = find(e, {"s", "u", "texture_u", "texture_s"}), it = find(e, {"t", "v", "texture_v", "texture_t"});
    if (isVertex && (ix < 0 || iy < 0 || iz < 0))
      return Status::invalid(path + ":" + std::to_string(e.headerLine) + ": the vertex element has no x, y and z");
    const bool hasVertexUV = isVertex && is >= 0 && it >= 0;
    int iList = -1, iTex = -1;
    for (std::size_t k = 0; k < e.props.size(); ++k) {
      if (e.props[k].countType == Type::None) continue;
      if (e.props[k].name == "vertex_indices" || e.props[k].name == "vertex_index") iList = static_cast<int>(k);
      if (e.props[k].name == "texcoord") iTex = static_cast<int>(k);
    }
    if (isFace && iList < 0)
      return Status::invalid(path + ":" + std::to_string(e.headerLine) +
                             ": the face element has no vertex_indices list");
    faceUV = faceUV || (isFace && iTex >= 0);
    if (isVertex) out.positions.reserve(e.count);
    for (std::uint64_t n = 0; n < e.count; ++n) {
      const auto at = [&] {
        const int line = body.line();
        return path + (line ? ":" + std::to_string(line) : std::string()) + ": " + e.name + " " +
               std::to_string(n + 1) + ": ";
      };
      Eigen::Vector3d p = Eigen::Vector3d::Zero();
      Eigen::Vector2d st = Eigen::Vector2d::Zero();
      corners.clear();
      uvList.clear();
      int line = 0;
      for (std::size_t k = 0; k < e.props.size(); ++k) {
        const Property& prop = e.props[k];
        const int ki = static_cast<int>(k);
        double v = 0;
        if (prop.countType == Type::None) {
          if (!body.value(prop.type, v, error)) return Status::invalid(at() + error);
          if (line == 0) line = body.line();
          if (ki == ix || ki == iy || ki == iz || ki == is || ki == it)
            if (!coordinateOk(v)) return Status::invalid(at() + prop.name + " is larger than 1e30");
          if (ki == ix) p.x() = v;
          if (ki == iy) p.y() = v;
          if (ki == iz) p.z() = v;
          if (ki == is) st.x() = v;
          if (ki == it) st.y() = v;
          continue;
        }
        double count = 0;
        if (!body.value(prop.countType, count, error)) return Status::invalid(at() + error);
        if (line == 0) line = body.line();
        const std::size_t perItem = h.format == Format::Ascii ? 2 : static_cast<std::size_t>(sizeOf(prop.type));
        if (count < 0 || count > static_cast<double>(body.remaining() / perItem))
          return Status::invalid(at() + "a list of " + std::to_string(static_cast<long long>(count)) +
                                 " items does not fit in the rest of the file");
        const bool list = ki == iList && isFace, tex = ki == iTex && isFace;
        for (long long j = 0; j < static_cast<long long>(count); ++j) {
          if (!body.value(prop.type, v, error)) return Status::invalid(at() + error);
          if (list) {
            if (v < 0 || v > 2147483647.0 || v != std::floor(v))
              return Status::invalid(at() + "vertex index " + std::to_string(v) + " is not a vertex number");
            corners.push_back(static_cast<int>(v));
          } else if (tex) {
            if (!coordinateOk(v)) return Status::invalid(at() + "a texture coordinate is larger than 1e30");
            uvList.push_back(v);
          }
        }
      }
      if (isVertex) {
        out.positions.push_back(p);
        out.positionLine.push_back(line);
        if (hasVertexUV) vertexUV.push_back(st);
      } else if (isFace) {
        if (corners.size() < 3)
          return Status::invalid(at() + "a face needs at least 3 vertices, it has " + std::to_string(corners.size()));
        if (iTex >= 0 && uvList.size() != 2 * corners.size())
          return Status::invalid(at() + "the texcoord list has " + std::to_string(uvList.size()) +
                                 " numbers, 2 per corner (" + std::to_string(2 * corners.size()) + ") expected");
        faceCorners.insert(faceCorners.end(), corners.begin(), corners.end());
        for (std::size_t c = 0; c < uvList.size() / 2; ++c) cornerUV.emplace_back(uvList[2 * c], uvList[2 * c + 1]);
        faceStart.push_back(static_cast<int>(faceCorners.size()));
        faceLines.push_back(line);
      }
    }
    sawVertex = sawVertex || isVertex;
    sawFace = sawFace || isFace;
  }
  if (faceLines.empty()) return Status::invalid(path + ": the file has no faces");
  const int nV = static_cast<int>(out.positions.size());
  const bool useVertexUV = !faceUV && !vertexUV.empty();
  out.texcoords = faceUV ? cornerUV : vertexUV;
  std::vector<int> uv;
  for (std::size_t f = 0; f + 1 < faceStart.size(); ++f) {
    corners.assign(faceCorners.begin() + faceStart[f], faceCorners.begin() + faceStart[f + 1]);
    uv.clear();
    for (std::size_t c = 0; c < corners.size(); ++c) {
      if (corners[c] >= nV) {
        const std::string line = faceLines[f] ? ":" + std::to_string(faceLines[f]) : std::string();
        return Status::invalid(path + line + ": face " + std::to_string(f + 1) + ": vertex index " +
                               std::to_string(corners[c]) + " out of range (" + std::to_string(nV) +
                               " vertices, numbered from 0)");
      }
      uv.push_back(faceUV ? faceStart[f] + static_cast<int>(c) : corners[c]);
    }
    addPolygon(out, corners, faceUV || useVertexUV ? &uv : nullptr, faceLines[f]);
  }
  return Status::success();
}

} // namespace spin
