#include "spin/base/file_read.h"

#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace spin {

std::string describeBytes(std::uint64_t bytes) {
  const char* const units[] = {"bytes", "KB", "MB", "GB", "TB"};
  double value = static_cast<double>(bytes);
  int unit = 0;
  while (value >= 1024 && unit < 4) {
    value /= 1024;
    ++unit;
  }
  char text[96];
  if (unit == 0)
    std::snprintf(text, sizeof text, "%llu bytes", static_cast<unsigned long long>(bytes));
  else
    std::snprintf(text, sizeof text, "%.1f %s (%llu bytes)", value, units[unit],
                  static_cast<unsigned long long>(bytes));
  return text;
}

std::string cutForMessage(const std::string& text, std::size_t maxChars) {
  if (text.size() <= maxChars) return text;
  std::size_t cut = maxChars;
  while (cut > 0 && (static_cast<unsigned char>(text[cut]) & 0xC0) == 0x80) --cut; // never inside a UTF-8 letter
  return text.substr(0, cut) + "\xE2\x80\xA6(" + std::to_string(text.size()) + " bytes)";
}

namespace {

// What a file that is not a regular file is, for a message.
const char* kindOf(mode_t mode) {
  if (S_ISDIR(mode)) return "a folder, not a file";
  if (S_ISFIFO(mode)) return "a FIFO (named pipe), not a regular file";
  if (S_ISCHR(mode)) return "a character device, not a regular file";
  if (S_ISBLK(mode)) return "a block device, not a regular file";
  if (S_ISSOCK(mode)) return "a socket, not a regular file";
  return "not a regular file";
}

std::string tooLarge(std::uint64_t size, std::uint64_t maxBytes, const char* what, bool grew) {
  return std::string(grew ? "grew past " : "is ") + (grew ? describeBytes(maxBytes) : describeBytes(size)) +
         (grew ? " while it was read: more than the " : ", more than the ") + describeBytes(maxBytes) + " a " + what +
         " may have";
}

// Opens `path` for reading and checks it on the descriptor; -1 with the reason in `error` when refused.
int openChecked(const std::string& path, std::uint64_t maxBytes, const char* what, std::uint64_t& size,
                std::string& error) {
  // O_NONBLOCK: opening a FIFO with no writer would otherwise wait for one.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
  if (fd < 0) {
    const int err = errno;
    if (err == ENOENT || err == ENOTDIR)
      error = cutForMessage(path, kMaxPathInMessage) + ": not found";
    else
      error = cutForMessage(path, kMaxPathInMessage) + ": cannot open (" + std::strerror(err) + ")";
    return -1;
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    error = cutForMessage(path, kMaxPathInMessage) + ": cannot read (" + std::strerror(errno) + ")";
    ::close(fd);
    return -1;
  }
  if (!S_ISREG(st.st_mode)) {
    error = cutForMessage(path, kMaxPathInMessage) + ": " + kindOf(st.st_mode);
    ::close(fd);
    return -1;
  }
  size = static_cast<std::uint64_t>(st.st_size);
  if (size > maxBytes) {
    error = cutForMessage(path, kMaxPathInMessage) + ": the " + what + " " + tooLarge(size, maxBytes, what, false);
    ::close(fd);
    return -1;
  }
  // Back to blocking reads: a regular file never blocks, but stdio on the descriptor expects no EAGAIN.
  const int flags = ::fcntl(fd, F_GETFL);
  if (flags >= 0) ::fcntl(fd, F_SETFL, flags & ~O_NONBLOCK);
  return fd;
}

} // namespace

Status readFileBounded(const std::string& path, std::uint64_t maxBytes, std::string& out, const char* what) {
  out.clear();
  std::string error;
  std::uint64_t size = 0;
  const int fd = openChecked(path, maxBytes, what, size, error);
  if (fd < 0) return Status::invalid(error);
  std::string text;
  text.reserve(static_cast<std::size_t>(size));
  char buffer[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n < 0) {
      if (errno == EINTR) continue;
      error = cutForMessage(path, kMaxPathInMessage) + ": read error (" + std::strerror(errno) + ")";
      break;
    }
    if (n == 0) break;
    if (text.size() + static_cast<std::uint64_t>(n) > maxBytes) {
      error = cutForMessage(path, kMaxPathInMessage) + ": the " + what + " " + tooLarge(0, maxBytes, what, true);
      break;
    }
    text.append(buffer, static_cast<std::size_t>(n));
  }
  ::close(fd);
  if (!error.empty()) return Status::invalid(error);
  out = std::move(text);
  return Status::success();
}

Status openFileBounded(const std::string& path, std::uint64_t maxBytes, std::FILE*& out, std::uint64_t* size,
                       const char* what) {
  out = nullptr;
  std::string error;
  std::uint64_t bytes = 0;
  const int fd = openChecked(path, maxBytes, what, bytes, error);
  if (fd < 0) return Status::invalid(error);
  out = ::fdopen(fd, "rb");
  if (!out) {
    error = cutForMessage(path, kMaxPathInMessage) + ": cannot open (" + std::strerror(errno) + ")";
    ::close(fd);
    return Status::invalid(error);
  }
  if (size) *size = bytes;
  return Status::success();
}

} // namespace spin
