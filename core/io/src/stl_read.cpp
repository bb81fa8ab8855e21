// STL reading, ASCII and binary, our own bounded reader (docs/formats.md says why not assimp's). The triangle
// soup is welded by exact position, so a closed surface comes back closed.

#include "spin/io/mesh_io.h"

#include "mesh_read_util.h"

#include <string>

namespace spin {

using namespace meshread;

namespace {

bool isBinaryStlSize(const std::string& text) {
  if (text.size() < 84) return false;
  std::uint32_t n = 0;
  loadBytes(text.data() + 80, 4, true, &n);
  return 84 + 50 * static_cast<std::uint64_t>(n) == text.size();
}

Status readBinaryStl(const std::string& path, const std::string& text, ObjModel& out) {
  std::uint32_t n = 0;
  loadBytes(text.data() + 80, 4, true, &n);
  if (n == 0) return Status::invalid(path + ": the binary STL has no triangles");
  Welder weld;
  std::vector<int> corners(3);
  for (std::uint32_t t = 0; t < n; ++t) {
    const char* rec = text.data() + 84 + 50 * static_cast<std::size_t>(t);
    for (int k = 0; k < 3; ++k) {
      Eigen::Vector3d p;
      for (int c = 0; c < 3; ++c) {
        float f;
        loadBytes(rec + 12 + 12 * k + 4 * c, 4, true, &f);
        p[c] = f;
      }
      if (!p.allFinite())
        return Status::invalid(path + ": triangle " + std::to_string(t + 1) + ": a vertex is not a finite number");
      corners[static_cast<std::size_t>(k)] = weld.add(p, out.positions);
    }
    addPolygon(out, corners, nullptr, 0);
  }
  out.positionLine.assign(out.positions.size(), 0);
  return Status::success();
}

Status readAsciiStl(const std::string& path, const std::string& text, ObjModel& out) {
  Tokens tok(text, 0, 1);
  std::string_view w;
  const auto where = [&] { return path + ":" + std::to_string(tok.line()) + ": "; };
  const auto expect = [&](std::string_view word) -> Status {
    if (!tok.next(w))
      return Status::invalid(path + ": the file ends inside a facet (expected '" + std::string(word) + "')");
    if (w != word)
      return Status::invalid(where() + "expected '" + std::string(word) + "', found '" +
                             cutForMessage(std::string(w), 40) + "'");
    return Status::success();
  };
  Welder weld;
  std::vector<int> corners(3), cornerLines(3);
  bool inSolid = false;
  while (tok.next(w)) {
    if (w == "solid") { // the rest of the line is the name
      inSolid = true;
      const int line = tok.line();
      std::size_t save = tok.pos();
      Tokens peek(text, save, line);
      while (peek.next(w) && peek.line() == line) tok.next(w);
      continue;
    }
    if (w == "endsolid") {
      inSolid = false;
      const int line = tok.line();
      Tokens peek(text, tok.pos(), line);
      while (peek.next(w) && peek.line() == line) tok.next(w);
      continue;
    }
    if (w != "facet")
      return Status::invalid(where() + "expected 'facet', found '" + cutForMessage(std::string(w), 40) + "'");
    if (!inSolid) return Status::invalid(where() + "a facet outside 'solid ... endsolid'");
    const int facetLine = tok.line();
    if (Status s = expect("normal"); !s.ok()) return s;
    for (int c = 0; c < 3; ++c) { // the normal is not kept (recomputed from the triangle)
      double x;
      if (!tok.next(w) || !parseDouble(w, x))
        return Status::invalid(where() + "the facet's normal is not three numbers");
    }
    if (Status s = expect("outer"); !s.ok()) return s;
    if (Status s = expect("loop"); !s.ok()) return s;
    for (int k = 0; k < 3; ++k) {
      if (Status s = expect("vertex"); !s.ok()) return s;
      Eigen::Vector3d p;
      for (int c = 0; c < 3; ++c)
        if (!tok.next(w) || !parseDouble(w, p[c]) || !coordinateOk(p[c]))
          return Status::invalid(where() + "a vertex needs three finite numbers of magnitude at most 1e30");
      const std::size_t before = out.positions.size();
      corners[static_cast<std::size_t>(k)] = weld.add(p, out.positions);
      if (out.positions.size() > before) out.positionLine.push_back(tok.line());
    }
    if (tok.next(w) && w == "vertex") return Status::invalid(where() + "a facet has more than three vertices");
    if (w != "endloop") return Status::invalid(where() + "expected 'endloop'");
    if (Status s = expect("endfacet"); !s.ok()) return s;
    addPolygon(out, corners, nullptr, facetLine);
  }
  if (out.polyLine.empty()) return Status::invalid(path + ": the ASCII STL has no facets");
  return Status::success();
}

} // namespace

Status readStl(const std::string& path, const std::string& text, ObjModel& out) {
  out = ObjModel();
  out.sourcePath = path;
  if (isBinaryStlSize(text)) return readBinaryStl(path, text, out);
  std::size_t i = 0;
  while (i < text.size() && (text[i] == ' ' || text[i] == '\t' || text[i] == '\r' || text[i] == '\n')) ++i;
  if (text.compare(i, 5, "solid") == 0 && text.find("facet") != std::string::npos) return readAsciiStl(path, text, out);
  if (text.size() >= 84) {
    std::uint32_t n = 0;
    loadBytes(text.data() + 80, 4, true, &n);
    return Status::invalid(path + ": a binary STL of " + std::to_string(n) + " triangles has 84 + 50 x " +
                           std::to_string(n) + " bytes, the file " + std::to_string(text.size()) +
                           " (truncated or not an STL)");
  }
  return Status::invalid(path + ": too short for a binary STL (" + std::to_string(text.size()) +
                         " bytes; 84 + 50 per triangle) and not an ASCII one ('solid')");
}

} // namespace spin
