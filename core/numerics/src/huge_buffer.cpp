#include "spin/numerics/huge_buffer.h"

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace spin::solver_detail {

void* hugeBufferAllocate(std::size_t bytes, bool& mapped) {
  mapped = false;
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  if (bytes >= (std::size_t(8) << 20)) {
    void* p = mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (p != MAP_FAILED) {
      (void)madvise(p, bytes, MADV_HUGEPAGE); // advice: ignored where THP is off
      mapped = true;
      return p;
    }
  }
#endif
  return ::operator new(bytes);
}

void hugeBufferDeallocate(void* p, std::size_t bytes, bool mapped) {
#if defined(__linux__)
  if (mapped) {
    munmap(p, bytes);
    return;
  }
#endif
  (void)bytes;
  ::operator delete(p);
}

} // namespace spin::solver_detail
