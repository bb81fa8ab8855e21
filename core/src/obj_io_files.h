#pragma once
// File helpers shared by the OBJ reader (obj_io.cpp) and writer (obj_write.cpp). Not a public header.

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <string>

namespace spin::objfiles {

namespace fs = std::filesystem;

using FilePtr = std::unique_ptr<std::FILE, int (*)(std::FILE*)>;

inline std::string errnoText(int err) {
  return std::strerror(err);
}

// Reads a whole file; false with a reason on failure.
// Only regular files are read (a FIFO would block, a device never end), up to 4 GB.
constexpr uintmax_t kMaxTextFileBytes = uintmax_t(4) << 30;

inline bool readWholeFile(const std::string& path, std::string& text, std::string& reason) {
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (fs::is_directory(st)) {
    reason = "it is a folder";
    return false;
  }
  if (!ec && fs::exists(st) && !fs::is_regular_file(st)) {
    reason = "not a regular file";
    return false;
  }
  if (fs::is_regular_file(st) && fs::file_size(path, ec) > kMaxTextFileBytes && !ec) {
    reason = "larger than 4 GB";
    return false;
  }
  FilePtr f(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!f) {
    reason = errnoText(errno);
    return false;
  }
  text.clear();
  const uintmax_t size = fs::file_size(path, ec);
  if (!ec && size < (uintmax_t(1) << 40)) text.reserve(static_cast<size_t>(size) + 1);
  char buf[1 << 16];
  size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, f.get())) > 0) text.append(buf, n);
  if (std::ferror(f.get())) {
    reason = errnoText(errno);
    return false;
  }
  return true;
}

inline bool fileExists(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec);
}

} // namespace spin::objfiles
