#include "spin/base/atomic_write.h"

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <string>
#include <sys/stat.h>
#include <unistd.h>

namespace spin {

namespace fs = std::filesystem;

namespace {
std::atomic<unsigned> counter{0};
const char* const kTmpTag = ".tmp-spinpaint-";

// fsync of a file or folder by path; false with errno set when it cannot be done.
bool syncPath(const std::string& path, bool folder) {
  const int fd = ::open(path.c_str(), folder ? (O_RDONLY | O_DIRECTORY) : O_RDONLY);
  if (fd < 0) return false;
  const bool ok = ::fsync(fd) == 0 || errno == EINVAL; // some file systems cannot sync a folder
  ::close(fd);
  return ok;
}

// Temporary files of earlier writers of `path` whose process is gone (killed mid-write): PATH.tmp-spinpaint-PID-N.
void removeStaleTemporaries(const fs::path& path) {
  std::error_code ec;
  const fs::path folder = path.has_parent_path() ? path.parent_path() : fs::path(".");
  const std::string prefix = path.filename().string() + kTmpTag;
  for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.compare(0, prefix.size(), prefix) != 0) continue;
    const long pid = std::strtol(name.c_str() + prefix.size(), nullptr, 10);
    if (pid <= 0 || pid == ::getpid()) continue; // not one of ours, or this process's (another call in flight)
    if (::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH) {
      std::error_code ignored;
      fs::remove(it->path(), ignored);
    }
  }
}
Status renameIntoPlace(const std::string& tmp, const std::string& path) {
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    return Status::fail(StatusCode::IoError, path + ": cannot rename into place (" + ec.message() + ")");
  }
  const fs::path folder = fs::path(path).has_parent_path() ? fs::path(path).parent_path() : fs::path(".");
  syncPath(folder.string(), true); // the rename itself survives a power cut
  return Status::success();
}
} // namespace

Status checkOutputPath(const std::string& path) {
  const fs::path folder = fs::path(path).has_parent_path() ? fs::path(path).parent_path() : fs::path(".");
  std::error_code exists;
  if (!fs::is_directory(folder, exists))
    return Status::fail(StatusCode::IoError, path + ": cannot write: the folder " + folder.string() +
                                                 (fs::exists(folder, exists) ? " is not a folder" : " does not exist"));
  if (fs::is_directory(path, exists)) // checked now, not at the rename (which may wait for a group's commit)
    return Status::fail(StatusCode::IoError, path + ": cannot write: a folder has that name");
  const fs::file_status st = fs::status(path, exists);
  if (fs::exists(st) && !fs::is_regular_file(st)) // a device or a FIFO: the rename would replace it by a file
    return Status::fail(StatusCode::IoError, path + ": cannot write: it is not a regular file (a device or a FIFO)");
  return Status::success();
}

Status writeAtomically(const std::string& path, const std::function<bool(const std::string&)>& write) {
  if (Status s = checkOutputPath(path); !s.ok()) return s;
  // A file replaced keeps its permissions (and its owner and group where this process may set them); one that
  // nobody may write, or this user may not, is not replaced.
  struct stat old {};
  const bool replacing = ::stat(path.c_str(), &old) == 0 && S_ISREG(old.st_mode);
  if (replacing && ((old.st_mode & (S_IWUSR | S_IWGRP | S_IWOTH)) == 0 || ::access(path.c_str(), W_OK) != 0)) {
    char mode[16];
    std::snprintf(mode, sizeof mode, "%04o", static_cast<unsigned>(old.st_mode & 07777));
    return Status::fail(StatusCode::IoError,
                        path + ": cannot write: the file is read-only (mode " + mode + "); the file as it was is kept");
  }
  removeStaleTemporaries(path);
  // A name of its own per writer (process and call), so two writers of one file (a background autosave and a
  // save) never share a temporary file; the process id lets a later run recognise a killed run's leftovers.
  const std::string tmp = path + kTmpTag + std::to_string(::getpid()) + "-" + std::to_string(++counter);
  std::error_code ec;
  errno = 0;
  bool written = write(tmp);
  if (written && replacing) {
    // The owner and group where permitted (another owner needs privilege), else the group alone, else neither.
    const bool owned = ::chown(tmp.c_str(), old.st_uid, old.st_gid) == 0 ||
                       ::chown(tmp.c_str(), static_cast<uid_t>(-1), old.st_gid) == 0;
    static_cast<void>(owned);
    written = ::chmod(tmp.c_str(), old.st_mode & 07777) == 0; // after chown, which may clear set-id bits
  }
  if (!written || !syncPath(tmp, false)) {
    const int err = errno;
    fs::remove(tmp, ec);
    return Status::fail(StatusCode::IoError, path + ": cannot write" +
                                                 (err ? std::string(" (") + std::strerror(err) + ")" : std::string()) +
                                                 "; the file as it was is kept");
  }
  if (OutputGroup::collecting()) {
    OutputGroup::stage(tmp, path);
    return Status::success();
  }
  return renameIntoPlace(tmp, path);
}

// === OutputGroup

namespace {
thread_local OutputGroup* currentGroup = nullptr;
}

OutputGroup::OutputGroup() : outer_(currentGroup) {
  if (!outer_) currentGroup = this;
}

OutputGroup::~OutputGroup() {
  if (outer_) return;
  currentGroup = nullptr;
  if (done_) return;
  for (const auto& [tmp, path] : staged_) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
  }
}

bool OutputGroup::collecting() {
  return currentGroup != nullptr;
}

void OutputGroup::stage(std::string temporaryPath, std::string path) {
  currentGroup->staged_.emplace_back(std::move(temporaryPath), std::move(path));
}

Status OutputGroup::commit() {
  if (outer_ || done_) return Status::success();
  done_ = true;
  currentGroup = nullptr;
  Status result;
  for (const auto& [tmp, path] : staged_) {
    if (!result.ok()) { // a rename failed: the rest are not renamed, and go
      std::error_code ignored;
      fs::remove(tmp, ignored);
      continue;
    }
    result = renameIntoPlace(tmp, path);
  }
  return result;
}

Status writeBytesAtomically(const std::string& path, const std::string& bytes) {
  return writeAtomically(path, [&](const std::string& tmp) {
    const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0) return false;
    const char* p = bytes.data();
    std::size_t left = bytes.size();
    while (left > 0) { // every write checked: a full disk is an error, not a short file
      const ssize_t n = ::write(fd, p, left);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) {
        const int err = n == 0 ? ENOSPC : errno;
        ::close(fd);
        errno = err;
        return false;
      }
      p += n, left -= static_cast<std::size_t>(n);
    }
    return ::close(fd) == 0;
  });
}

Status writeTextAtomically(const std::string& path, const std::string& text) {
  return writeBytesAtomically(path, text);
}

} // namespace spin
