#pragma once
// The peak of the heap while a function runs, counted by a replacement of malloc and its family
// (heap_counter.cpp): only in executables that link heap_counter.cpp, never in sanitizer builds.

#include <functional>

namespace spin::test {

/// The peak of the bytes held on the heap above what was held before, while `run` runs.
long long heapPeakWhile(const std::function<void()>& run);

} // namespace spin::test
