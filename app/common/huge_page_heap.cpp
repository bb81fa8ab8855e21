#include "huge_page_heap.h"

#include <cstdlib>
#include <fstream>
#include <string>
#if defined(__linux__) && defined(__GLIBC__)
#include <unistd.h>
#endif

namespace spin::app {

void rerunWithHugePageHeap(char** argv) {
#if defined(__linux__) && defined(__GLIBC__) && (__GLIBC__ > 2 || (__GLIBC__ == 2 && __GLIBC_MINOR__ >= 35))
  if (std::getenv("SPINPAINT_HEAP_PAGES")) return; // done once already, or switched off
  std::ifstream f("/sys/kernel/mm/transparent_hugepage/enabled");
  std::string mode;
  if (!std::getline(f, mode) || mode.find("[madvise]") == std::string::npos) return; // "always" or "never"
  const char* old = std::getenv("GLIBC_TUNABLES");
  const std::string before = old ? old : "";
  if (before.find("glibc.malloc.hugetlb") != std::string::npos) return; // the user's own choice
  const std::string tunables = before.empty() ? "glibc.malloc.hugetlb=1" : before + ":glibc.malloc.hugetlb=1";
  if (setenv("GLIBC_TUNABLES", tunables.c_str(), 1) != 0 || setenv("SPINPAINT_HEAP_PAGES", "1", 1) != 0) return;
  execv("/proc/self/exe", argv);
  // The exec failed: go on in this process, its environment as it was (but marked, so no retry).
  if (old)
    setenv("GLIBC_TUNABLES", before.c_str(), 1);
  else
    unsetenv("GLIBC_TUNABLES");
#else
  (void)argv;
#endif
}

bool hugePageHeap() {
  const char* t = std::getenv("GLIBC_TUNABLES");
  return t && std::string(t).find("glibc.malloc.hugetlb=1") != std::string::npos;
}

} // namespace spin::app
