#pragma once
// The workers' clock: std::chrono::steady_clock as nanoseconds, which fit a std::atomic shared between the
// worker and the threads that read its progress. Not a public header.

#include <chrono>
#include <cstdint>

namespace spin {

inline std::int64_t steadyNowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

/// Seconds from one steadyNowNs() reading to another.
inline double secondsBetweenNs(std::int64_t from, std::int64_t to) {
  return std::chrono::duration<double>(std::chrono::nanoseconds(to - from)).count();
}

} // namespace spin
