// Long work off the interpreter's thread: the GIL released, signals checked every 50 ms, a Ctrl+C cancelling the
// work through its CancelToken (the core polls it between stages and iterations).

#include "common.h"

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>

namespace spin::python {

void runInterruptible(const std::function<void(const CancelToken&)>& work) {
  std::atomic<std::uint64_t> generation{0};
  const CancelToken token(&generation, 0);
  std::exception_ptr failure;
  std::mutex mutex;
  std::condition_variable finished;
  bool done = false, interrupted = false;
  {
    py::gil_scoped_release release;
    std::thread worker([&] {
      try {
        work(token);
      } catch (...) {
        failure = std::current_exception();
      }
      std::lock_guard<std::mutex> lock(mutex);
      done = true;
      finished.notify_one();
    });
    std::unique_lock<std::mutex> lock(mutex);
    while (!done) {
      if (finished.wait_for(lock, std::chrono::milliseconds(50), [&] { return done; })) break;
      if (interrupted) continue; // cancelled: waiting for the work to reach its next check
      lock.unlock();
      {
        // Signal handlers run on the main thread only; elsewhere this is a no-op returning 0. A handler that
        // raises leaves its exception set on this thread's state, raised below once the work has stopped.
        py::gil_scoped_acquire gil;
        interrupted = PyErr_CheckSignals() != 0;
      }
      if (interrupted) generation.fetch_add(1, std::memory_order_relaxed);
      lock.lock();
    }
    lock.unlock();
    worker.join();
  }
  if (interrupted) throw py::error_already_set();
  if (failure) std::rethrow_exception(failure);
}

void runWithoutGil(const std::function<void()>& work) {
  std::exception_ptr failure;
  {
    py::gil_scoped_release release;
    try {
      work();
    } catch (...) {
      failure = std::current_exception();
    }
  }
  if (failure) std::rethrow_exception(failure);
}

} // namespace spin::python
