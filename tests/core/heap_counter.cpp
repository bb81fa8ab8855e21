#include "heap_counter.h"

#include <atomic>
#include <cerrno>
#include <cstddef>
#include <malloc.h>

// Every allocation goes through malloc (operator new, Eigen, stb_image, libpng), so this executable counts the
// heap by replacing malloc and its family (glibc allows it: "Replacing malloc" in its manual), each block
// counted by its usable size.
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void __libc_free(void*);
}

namespace {

std::atomic<long long> live{0}, peak{0};

void* counted(void* p) {
  if (!p) return p;
  const long long now = live += static_cast<long long>(malloc_usable_size(p));
  for (long long seen = peak.load(); now > seen && !peak.compare_exchange_weak(seen, now);) {
  }
  return p;
}

void uncount(void* p) {
  if (p) live -= static_cast<long long>(malloc_usable_size(p));
}

} // namespace

extern "C" {
void* malloc(std::size_t n) {
  return counted(__libc_malloc(n));
}
void* calloc(std::size_t n, std::size_t size) {
  return counted(__libc_calloc(n, size));
}
void* realloc(void* p, std::size_t n) {
  const long long before = p ? static_cast<long long>(malloc_usable_size(p)) : 0;
  void* q = __libc_realloc(p, n);
  if (!q) return q; // p is kept (or n was 0 and p is freed: not counted again below)
  live -= before;
  return counted(q);
}
void free(void* p) {
  uncount(p);
  __libc_free(p);
}
void* memalign(std::size_t alignment, std::size_t n) {
  return counted(__libc_memalign(alignment, n));
}
void* aligned_alloc(std::size_t alignment, std::size_t n) {
  return counted(__libc_memalign(alignment, n));
}
int posix_memalign(void** out, std::size_t alignment, std::size_t n) {
  void* p = __libc_memalign(alignment, n);
  if (!p) return ENOMEM;
  *out = counted(p);
  return 0;
}
}

namespace spin::test {

long long heapPeakWhile(const std::function<void()>& run) {
  const long long before = live.load();
  peak = before;
  run();
  return peak.load() - before;
}

} // namespace spin::test
