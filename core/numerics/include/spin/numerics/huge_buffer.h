#pragma once
// A fixed-size buffer of trivially copyable values whose large instances ask the kernel for transparent huge
// pages (madvise MADV_HUGEPAGE; Linux with THP in "madvise" mode, Debian's default). For the solver and its
// tests (namespace solver_detail), not an interface for programs.
//
// Why: the solver's big work arrays (the quaternion factor's L, its fronts and update stack, 1.9 GB at 1.8M
// faces) are written once per mesh before use, and on the VMs this project is measured on a 4 KB page fault
// costs ~15 us: 1.9 GB of first touches took 8-9 s, against about 1 s in 2 MB pages (docs/performance.md).
// Elsewhere the advice is ignored and the buffer behaves like any other allocation.

#include <cstddef>
#include <cstring>
#include <new>
#include <type_traits>
#include <utility>

namespace spin::solver_detail {

// Large blocks (>= 8 MB) are mapped whole and advised; small ones come from operator new.
void* hugeBufferAllocate(std::size_t bytes, bool& mapped);
void hugeBufferDeallocate(void* p, std::size_t bytes, bool mapped);

template <typename T>
class HugeBuffer {
  static_assert(std::is_trivially_copyable<T>::value, "HugeBuffer holds plain values");

public:
  HugeBuffer() = default;
  /// n values, all bits zero, touched (faulted in) once here. Throws std::bad_alloc.
  explicit HugeBuffer(std::size_t n) : size_(n) {
    if (n == 0) return;
    data_ = static_cast<T*>(hugeBufferAllocate(n * sizeof(T), mapped_));
    std::memset(static_cast<void*>(data_), 0, n * sizeof(T));
  }
  ~HugeBuffer() { release(); }
  HugeBuffer(HugeBuffer&& o) noexcept { swap(o); }
  HugeBuffer& operator=(HugeBuffer&& o) noexcept {
    HugeBuffer tmp(std::move(o));
    swap(tmp);
    return *this;
  }
  HugeBuffer(const HugeBuffer&) = delete;
  HugeBuffer& operator=(const HugeBuffer&) = delete;

  T* data() { return data_; }
  const T* data() const { return data_; }
  T& operator[](std::size_t i) { return data_[i]; }
  const T& operator[](std::size_t i) const { return data_[i]; }
  std::size_t size() const { return size_; }

private:
  void release() {
    if (data_) hugeBufferDeallocate(data_, size_ * sizeof(T), mapped_);
    data_ = nullptr;
    size_ = 0;
  }
  void swap(HugeBuffer& o) noexcept {
    std::swap(data_, o.data_);
    std::swap(size_, o.size_);
    std::swap(mapped_, o.mapped_);
  }
  T* data_ = nullptr;
  std::size_t size_ = 0;
  bool mapped_ = false;
};

} // namespace spin::solver_detail
