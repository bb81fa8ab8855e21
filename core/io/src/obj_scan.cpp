// The OBJ reader's pre-scan (obj_io.cpp): one pass over the text for what tinyobjloader does not keep — the
// line of every `v` and `f`, the `mtllib` names as written, the `usemtl` name of every face, which corners have a
// `vt`/`vn` field — and the `v` and `vt` numbers themselves (tinyobj's number parser is not round-trip exact and
// reads nan/inf as 0). Also the checks made before tinyobj sees a file (text or not, any face at all).

#include "obj_scan.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <string>
#include <unordered_map>

#include "obj_io_files.h"

namespace spin::objscan {

using namespace objfiles;

std::string at(const std::string& path, int line) {
  return path + ":" + std::to_string(line) + ": ";
}

namespace {

bool isBlank(char c) {
  return c == ' ' || c == '\t';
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

} // namespace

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
        st = Status::invalid(at(path, line) + "cannot read the vertex coordinate '" + cutForMessage(bad) + "'");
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
        st = Status::invalid(at(path, line) + "cannot read the texture coordinate '" + cutForMessage(bad) + "'");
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
          st = Status::invalid(at(path, line) + "malformed face corner '" + cutForMessage(std::string(q, t)) +
                               "' (expected v, v/vt, v//vn or v/vt/vn with indices up to 2147483647)");
          return false;
        }
        if (zero) {
          st = Status::invalid(at(path, line) + "face corner '" + cutForMessage(std::string(q, t)) +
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
std::vector<size_t> materialPieces(const std::string& text, int perPiece) {
  std::vector<size_t> starts{0};
  int inPiece = 0;
  forEachLine(text, [&](int, const char* b, const char* e, size_t offset) {
    const char* p = skipBlanks(b, e);
    if (e - p >= 7 && std::strncmp(p, "newmtl", 6) == 0 && isBlank(p[6]) && ++inPiece > perPiece) {
      starts.push_back(offset);
      inPiece = 1;
    }
    return true;
  });
  return starts;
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

} // namespace spin::objscan
