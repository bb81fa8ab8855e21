#pragma once
// Reading an input file: only a regular file is read, up to a size the caller gives, and every failure is a
// Status naming the path. The file is opened without blocking (a FIFO with no writer returns at once) and checked
// on the opened descriptor, so the file checked is the file read.

#include "spin/base/status.h"

#include <cstdint>
#include <cstdio>
#include <string>

namespace spin {

/// The size of a file in words and in bytes: "1.5 GB (1610612736 bytes)".
std::string describeBytes(std::uint64_t bytes);

/// The most of a path a message says (PATH_MAX: a real path is said whole, a hostile one is cut).
constexpr std::size_t kMaxPathInMessage = 4096;

/// `text` cut to `maxChars` bytes for a message, the rest said as "…(N bytes)"; shorter text is returned as is.
std::string cutForMessage(const std::string& text, std::size_t maxChars = 200);

/// Like std::getline on the text read: the line from `pos` up to the next '\n' (not included) in `line`, `pos`
/// moved past it; false when `pos` is at the end of `text`.
inline bool nextLine(const std::string& text, std::size_t& pos, std::string& line) {
  if (pos >= text.size()) return false;
  const std::size_t end = text.find('\n', pos);
  const std::size_t stop = end == std::string::npos ? text.size() : end;
  line.assign(text, pos, stop - pos);
  pos = end == std::string::npos ? text.size() : end + 1;
  return true;
}

/// Reads the whole file at `path` into `out` (left empty on failure). Refused, with a message "PATH: ...": a
/// missing file ("not found"), a folder, a FIFO, a device, a socket, a file larger than `maxBytes` (the message
/// gives its size and the limit; a file that grows past the limit while it is read is refused too) and a read
/// error. `what` names the kind of file in the size message ("rho file", "session").
Status readFileBounded(const std::string& path, std::uint64_t maxBytes, std::string& out, const char* what = "file");

/// The same checks, then the file as a stdio stream at its start, for readers that take a FILE* (the image
/// decoder); the caller closes it. `size` gets the file's size.
Status openFileBounded(const std::string& path, std::uint64_t maxBytes, std::FILE*& out, std::uint64_t* size = nullptr,
                       const char* what = "file");

} // namespace spin
