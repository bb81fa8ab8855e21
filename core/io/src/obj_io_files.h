#pragma once
// File helpers shared by the OBJ reader (obj_io.cpp) and writer (obj_write.cpp). Not a public header.

#include "spin/base/file_read.h"

#include <cerrno>
#include <cstdint>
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

// Reads a whole file through readFileBounded: a regular file only (a FIFO would block, a device never end), up
// to 4 GB; false with the message ("PATH: ...") on failure.
constexpr std::uint64_t kMaxTextFileBytes = std::uint64_t(4) << 30;

inline bool readWholeFile(const std::string& path, std::string& text, std::string& reason) {
  const Status s = readFileBounded(path, kMaxTextFileBytes, text, "file");
  if (!s.ok()) reason = s.message;
  return s.ok();
}

inline bool fileExists(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec);
}

} // namespace spin::objfiles
