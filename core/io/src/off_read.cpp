// OFF reading (Geomview's Object File Format, ASCII): the header keyword with its prefixes (ST, C, N; 4 and n
// are refused), the counts, one vertex and one face per line; '#' starts a comment. Our own bounded reader.

#include "spin/io/mesh_io.h"

#include "mesh_read_util.h"

#include <string>

namespace spin {

using namespace meshread;

namespace {

// The next line with a token (comments cut), its tokens in `tokens`; false at the end of the text.
bool nextDataLine(const std::string& text, std::size_t& pos, int& line, std::vector<std::string_view>& tokens) {
  while (pos < text.size()) {
    const std::size_t end = text.find('\n', pos);
    const std::size_t stop = end == std::string::npos ? text.size() : end;
    std::string_view l = std::string_view(text).substr(pos, stop - pos);
    pos = end == std::string::npos ? text.size() : end + 1;
    ++line;
    if (const std::size_t hash = l.find('#'); hash != std::string_view::npos) l = l.substr(0, hash);
    tokens.clear();
    std::size_t i = 0;
    while (i < l.size()) {
      while (i < l.size() && (l[i] == ' ' || l[i] == '\t' || l[i] == '\r' || l[i] == '\f' || l[i] == '\v')) ++i;
      const std::size_t start = i;
      while (i < l.size() && !(l[i] == ' ' || l[i] == '\t' || l[i] == '\r' || l[i] == '\f' || l[i] == '\v')) ++i;
      if (i > start) tokens.push_back(l.substr(start, i - start));
    }
    if (!tokens.empty()) return true;
  }
  return false;
}

} // namespace

Status readOff(const std::string& path, const std::string& text, ObjModel& out) {
  out = ObjModel();
  out.sourcePath = path;
  std::size_t pos = 0;
  int line = 0;
  std::vector<std::string_view> t;
  const auto at = [&](int l) { return path + ":" + std::to_string(l) + ": "; };
  if (!nextDataLine(text, pos, line, t)) return Status::invalid(path + ": empty OFF file");
  std::string_view key = t[0];
  if (key.size() < 3 || key.substr(key.size() - 3) != "OFF") return Status::invalid(at(line) + "expected 'OFF'");
  std::string_view prefix = key.substr(0, key.size() - 3);
  bool uv = false, color = false, normal = false;
  if (prefix.substr(0, 2) == "ST") uv = true, prefix.remove_prefix(2);
  if (!prefix.empty() && prefix[0] == 'C') color = true, prefix.remove_prefix(1);
  if (!prefix.empty() && prefix[0] == 'N') normal = true, prefix.remove_prefix(1);
  if (!prefix.empty())
    return Status::invalid(at(line) + "'" + std::string(key) +
                           "': only 3D OFF is read (the prefixes ST, C and N; not 4 or n)");
  std::vector<std::string_view> counts(t.begin() + 1, t.end());
  if (!counts.empty() && counts[0] == "BINARY") return Status::invalid(at(line) + "binary OFF is not read");
  if (counts.empty()) {
    if (!nextDataLine(text, pos, line, t)) return Status::invalid(path + ": the file ends before the counts");
    counts = t;
  }
  long long nV = 0, nF = 0, nE = 0;
  if (counts.size() < 2 || !parseInt(counts[0], nV) || !parseInt(counts[1], nF) ||
      (counts.size() > 2 && !parseInt(counts[2], nE)) || nV < 0 || nF < 0)
    return Status::invalid(at(line) + "expected the counts: vertices faces [edges]");
  // Every vertex takes at least 6 bytes ("0 0 0\n"), every face 2: counts beyond the file are refused before
  // anything is allocated.
  const std::uint64_t left = text.size() - pos;
  if (static_cast<std::uint64_t>(nV) > left / 6 || static_cast<std::uint64_t>(nF) > left / 2 ||
      6 * static_cast<std::uint64_t>(nV) + 2 * static_cast<std::uint64_t>(nF) > left)
    return Status::invalid(at(line) + std::to_string(nV) + " vertices and " + std::to_string(nF) +
                           " faces do not fit in the " + std::to_string(left) + " bytes left of the file");
  if (nF == 0) return Status::invalid(path + ": the file has no faces");
  const std::size_t need = 3 + (normal ? 3 : 0) + (uv ? 2 : 0);
  out.positions.reserve(static_cast<std::size_t>(nV));
  for (long long v = 0; v < nV; ++v) {
    if (!nextDataLine(text, pos, line, t))
      return Status::invalid(path + ": the file ends at vertex " + std::to_string(v + 1) + " of " + std::to_string(nV));
    if (t.size() < need + (color ? 3u : 0u))
      return Status::invalid(at(line) + "vertex " + std::to_string(v + 1) + " has " + std::to_string(t.size()) +
                             " numbers, " + std::to_string(need + (color ? 3 : 0)) + " expected");
    Eigen::Vector3d p;
    for (int c = 0; c < 3; ++c)
      if (!parseDouble(t[static_cast<std::size_t>(c)], p[c]) || !coordinateOk(p[c]))
        return Status::invalid(at(line) + "vertex " + std::to_string(v + 1) +
                               ": a coordinate is not a finite number of magnitude at most 1e30");
    out.positions.push_back(p);
    out.positionLine.push_back(line);
    if (uv) { // s t are the last two numbers (after the normal and a colour of 3 or 4)
      Eigen::Vector2d st;
      for (int c = 0; c < 2; ++c)
        if (!parseDouble(t[t.size() - 2 + static_cast<std::size_t>(c)], st[c]) || !coordinateOk(st[c]))
          return Status::invalid(at(line) + "vertex " + std::to_string(v + 1) +
                                 ": a texture coordinate is not a number");
      out.texcoords.push_back(st);
    }
  }
  std::vector<int> corners;
  for (long long f = 0; f < nF; ++f) {
    if (!nextDataLine(text, pos, line, t))
      return Status::invalid(path + ": the file ends at face " + std::to_string(f + 1) + " of " + std::to_string(nF));
    long long n = 0;
    if (!parseInt(t[0], n) || n < 3 || static_cast<std::size_t>(n) + 1 > t.size())
      return Status::invalid(at(line) + "face " + std::to_string(f + 1) +
                             ": expected a corner count of at least 3 and that many vertex indices");
    corners.assign(static_cast<std::size_t>(n), 0);
    for (long long k = 0; k < n; ++k) {
      long long i = 0;
      if (!parseInt(t[static_cast<std::size_t>(k + 1)], i) || i < 0 || i >= nV)
        return Status::invalid(at(line) + "face " + std::to_string(f + 1) + ": vertex index '" +
                               cutForMessage(std::string(t[static_cast<std::size_t>(k + 1)]), 40) + "' out of range (" +
                               std::to_string(nV) + " vertices, numbered from 0)");
      corners[static_cast<std::size_t>(k)] = static_cast<int>(i);
    }
    addPolygon(out, corners, uv ? &corners : nullptr, line);
  }
  return Status::success();
}

} // namespace spin
