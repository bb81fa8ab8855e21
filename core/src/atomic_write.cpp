#include "spin/atomic_write.h"

#include <atomic>
#include <filesystem>
#include <fstream>
#include <unistd.h>

namespace spin {

namespace {
std::atomic<unsigned> counter{0};
}

Status writeAtomically(const std::string& path, const std::function<bool(const std::string&)>& write) {
  // A name of its own per writer (process and call), so two writers of one file (a background autosave and a
  // save) never share a temporary file.
  const std::string tmp = path + ".tmp-spinpaint-" + std::to_string(::getpid()) + "-" + std::to_string(++counter);
  std::error_code ec;
  if (!write(tmp)) {
    std::filesystem::remove(tmp, ec);
    return Status::fail(StatusCode::IoError, path + ": cannot write");
  }
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    return Status::fail(StatusCode::IoError, path + ": cannot rename into place (" + ec.message() + ")");
  }
  return Status::success();
}

Status writeTextAtomically(const std::string& path, const std::string& text) {
  return writeAtomically(path, [&](const std::string& tmp) {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    out.close();
    return static_cast<bool>(out);
  });
}

} // namespace spin
