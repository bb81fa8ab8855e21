#include "spin/base/memory.h"

#include <sys/resource.h>

#include <atomic>
#include <cstdio>
#include <cstring>

namespace spin {

namespace {
std::atomic<std::uint64_t> override{0};
} // namespace

void setAvailableMemoryOverride(std::uint64_t bytes) {
  override = bytes;
}

// A "Key: N kB" line of a /proc file, in bytes (0 when it is not there).
std::uint64_t procKilobytes(const char* path, const char* format) {
  std::uint64_t bytes = 0;
  if (std::FILE* f = std::fopen(path, "r")) {
    char line[256];
    while (std::fgets(line, sizeof line, f)) {
      unsigned long long kb = 0;
      if (std::sscanf(line, format, &kb) == 1) {
        bytes = static_cast<std::uint64_t>(kb) * 1024;
        break;
      }
    }
    std::fclose(f);
  }
  return bytes;
}

std::uint64_t availableMemoryBytes() {
  if (const std::uint64_t o = override.load()) return o;
  std::uint64_t available = procKilobytes("/proc/meminfo", "MemAvailable: %llu kB");
  // Under an address-space limit, what is left of it: the limit less the process's size now (VmSize).
  rlimit limit{};
  if (getrlimit(RLIMIT_AS, &limit) == 0 && limit.rlim_cur != RLIM_INFINITY) {
    const std::uint64_t used = procKilobytes("/proc/self/status", "VmSize: %llu kB");
    const std::uint64_t left = limit.rlim_cur > used ? limit.rlim_cur - used : 1;
    if (available == 0 || left < available) available = left;
  }
  return available;
}

} // namespace spin
