#include "spin/numerics/cholmod_threads.h"

#include <dlfcn.h>

#include <algorithm>
#include <thread>

namespace spin {

void limitCholmodOpenMPThreads(int threads) {
  if (threads == 0) threads = std::clamp(static_cast<int>(std::thread::hardware_concurrency()) / 2, 1, 4);
  thread_local int current = 0; // what this thread was last given; 0: never set
  if (threads == current) return;
  using SetInt = void (*)(int);
  static const auto setDynamic = reinterpret_cast<SetInt>(dlsym(RTLD_DEFAULT, "omp_set_dynamic"));
  static const auto setThreads = reinterpret_cast<SetInt>(dlsym(RTLD_DEFAULT, "omp_set_num_threads"));
  if (!setDynamic || !setThreads) return;
  current = threads;
  if (threads < 0) return setDynamic(0);
  setDynamic(1); // with dynamic adjustment an explicit num_threads(4) is bounded by the count below
  setThreads(threads);
}

} // namespace spin
