#pragma once
// What the PLY, STL and OFF readers share: numbers parsed exactly (from_chars) and held to kMaxObjCoordinate, a
// whitespace tokenizer that knows its line, binary scalars of either byte order, and the weld by exact position.
// Not a public header.

#include "spin/base/file_read.h"
#include "spin/io/obj_io.h"

#include <Eigen/Core>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace spin::meshread {

inline bool coordinateOk(double x) {
  return std::isfinite(x) && std::abs(x) <= kMaxObjCoordinate;
}

// A number as written (decimal or exponent form); false for anything else, "nan" and "inf" included.
inline bool parseDouble(std::string_view s, double& out) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  const char* end = s.data() + s.size();
  const auto r = std::from_chars(s.data(), end, out, std::chars_format::general);
  return r.ec == std::errc() && r.ptr == end && std::isfinite(out);
}

inline bool parseInt(std::string_view s, long long& out) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  const char* end = s.data() + s.size();
  const auto r = std::from_chars(s.data(), end, out);
  return r.ec == std::errc() && r.ptr == end;
}

// Whitespace-separated tokens of text[pos..], with the 1-based line of the last token given.
class Tokens {
public:
  Tokens(const std::string& text, std::size_t pos, int line) : text_(text), pos_(pos), line_(line) {}
  bool next(std::string_view& token) {
    while (pos_ < text_.size() && isSpace(text_[pos_])) {
      if (text_[pos_] == '\n') ++line_;
      ++pos_;
    }
    if (pos_ >= text_.size()) return false;
    const std::size_t start = pos_;
    while (pos_ < text_.size() && !isSpace(text_[pos_])) ++pos_;
    token = std::string_view(text_).substr(start, pos_ - start);
    return true;
  }
  int line() const { return line_; }
  std::size_t pos() const { return pos_; }
  std::size_t remaining() const { return text_.size() - pos_; }

private:
  static bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v'; }
  const std::string& text_;
  std::size_t pos_;
  int line_;
};

inline bool hostIsLittleEndian() {
  const std::uint16_t one = 1;
  unsigned char b;
  std::memcpy(&b, &one, 1);
  return b == 1;
}

// n bytes at p (n <= 8) in the file's byte order into `out` (host order).
inline void loadBytes(const char* p, int n, bool littleEndian, void* out) {
  unsigned char tmp[8];
  std::memcpy(tmp, p, static_cast<std::size_t>(n));
  if (littleEndian != hostIsLittleEndian())
    for (int i = 0; i < n / 2; ++i) std::swap(tmp[i], tmp[n - 1 - i]);
  std::memcpy(out, tmp, static_cast<std::size_t>(n));
}

// Positions welded by exact value (-0 and 0 are one): the index of `p`, added when new.
class Welder {
public:
  int add(const Eigen::Vector3d& p, std::vector<Eigen::Vector3d>& positions) {
    Key k{p.x() == 0 ? 0.0 : p.x(), p.y() == 0 ? 0.0 : p.y(), p.z() == 0 ? 0.0 : p.z()};
    const auto [it, fresh] = index_.emplace(k, static_cast<int>(positions.size()));
    if (fresh) positions.push_back(p);
    return it->second;
  }

private:
  struct Key {
    double x, y, z;
    bool operator==(const Key& o) const { return x == o.x && y == o.y && z == o.z; }
  };
  struct Hash {
    std::size_t operator()(const Key& k) const {
      std::uint64_t h = 1469598103934665603ull;
      for (double d : {k.x, k.y, k.z}) {
        std::uint64_t b;
        std::memcpy(&b, &d, 8);
        h = (h ^ b) * 1099511628211ull;
        h ^= h >> 29;
      }
      return static_cast<std::size_t>(h);
    }
  };
  std::unordered_map<Key, int, Hash> index_;
};

// Appends polygon `corners` (vertex indices) to the model, from line `line` (0 when not from a line).
inline void addPolygon(ObjModel& m, const std::vector<int>& corners, const std::vector<int>* texcoords, int line) {
  for (std::size_t k = 0; k < corners.size(); ++k) {
    m.cornerV.push_back(corners[k]);
    m.cornerVT.push_back(texcoords ? (*texcoords)[k] : -1);
    m.cornerVN.push_back(-1);
  }
  m.polyStart.push_back(static_cast<int>(m.cornerV.size()));
  m.polyMaterial.push_back(m.materialNames.empty() ? -1 : 0);
  m.polyLine.push_back(line);
}

} // namespace spin::meshread
