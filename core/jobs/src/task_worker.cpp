#include "spin/jobs/task_worker.h"

#include "steady_clock.h"

#include <chrono>
#include <exception>
#include <new>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

namespace spin {

namespace {} // namespace

TaskWorker::TaskWorker(bool background) : background_(background), thread_([this] { run(); }) {}

TaskWorker::~TaskWorker() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
    pending_.reset();
    latest_.fetch_add(1, std::memory_order_acq_rel);
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
}

std::uint64_t TaskWorker::submit(Task task) {
  std::uint64_t generation = 0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    generation = latest_.fetch_add(1, std::memory_order_acq_rel) + 1;
    pending_.emplace(std::move(task), generation);
    finished_.reset();
    busy_.store(true, std::memory_order_release);
  }
  wake_.notify_one();
  return generation;
}

void TaskWorker::cancelAll() {
  std::lock_guard<std::mutex> lock(mutex_);
  latest_.fetch_add(1, std::memory_order_acq_rel);
  pending_.reset();
  finished_.reset();
  busy_.store(running_.load(std::memory_order_acquire), std::memory_order_release);
}

std::optional<TaskWorker::Finished> TaskWorker::takeFinished() {
  std::lock_guard<std::mutex> lock(mutex_);
  std::optional<Finished> out = std::move(finished_);
  finished_.reset();
  if (out && !pending_ && !running_.load(std::memory_order_acquire)) busy_.store(false, std::memory_order_release);
  return out;
}

double TaskWorker::elapsedSeconds() const {
  if (!running_.load(std::memory_order_acquire)) return 0.0;
  return secondsBetweenNs(startedNs_.load(std::memory_order_acquire), steadyNowNs());
}

void TaskWorker::setOnFinished(std::function<void()> callback) {
  std::lock_guard<std::mutex> lock(mutex_);
  onFinished_ = std::move(callback);
}

void TaskWorker::run() {
  if (background_) setpriority(PRIO_PROCESS, static_cast<id_t>(::syscall(SYS_gettid)), 10); // best effort
  for (;;) {
    std::pair<Task, std::uint64_t> job;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [this] { return stopping_ || pending_.has_value(); });
      if (stopping_) return;
      job = std::move(*pending_);
      pending_.reset();
      running_.store(true, std::memory_order_release);
      startedNs_.store(steadyNowNs(), std::memory_order_release);
      progress_.reset();
    }
    const CancelToken token(&latest_, job.second);
    std::string error;
    try {
      error = job.first(token, progress_);
    } catch (const std::bad_alloc&) {
      error = "out of memory";
    } catch (const std::exception& e) {
      error = std::string("internal error: ") + e.what();
    }
    job.first = nullptr; // the task's captures go with it, on this thread
    std::function<void()> notify;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      running_.store(false, std::memory_order_release);
      const bool stale = token.cancelled();
      if (!stale) {
        finished_ = Finished{job.second, std::move(error)};
        notify = onFinished_;
      }
      // Busy until the result is taken, or while another task waits.
      busy_.store(pending_.has_value() || finished_.has_value(), std::memory_order_release);
    }
    wake_.notify_all();
    if (notify) notify();
  }
}

} // namespace spin
