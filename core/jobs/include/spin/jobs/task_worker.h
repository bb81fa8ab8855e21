#pragma once
// A background thread for the editor's long jobs that are not solves: filtering rho, the Dirac spectrum, opening
// a mesh, writing an autosave. The rules are SolverWorker's (STYLE 3.5):
//
// - Latest wins: one pending slot. submit() replaces a task not started yet and makes the running one stale; a
//   task polls its CancelToken and returns early when it is stale. A stale task's result is never delivered.
// - The task writes its result into state it owns (captured by the closure, e.g. a shared_ptr); the UI reads it
//   after takeFinished() has returned the task's generation (the worker's mutex orders the two).
// - Progress (a fraction and a stage) through atomics; the UI polls, the worker never calls back into the UI
//   (but for an optional wake-up callback, e.g. glfwPostEmptyEvent).
// - Nothing escapes the thread: an exception becomes the task's failure text. The destructor cancels and joins.

#include "spin/base/cancel.h"

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

namespace spin {

/// What a running task reports; written by the task, read by the UI.
class TaskProgress {
public:
  void set(double fraction, const char* stage = nullptr) {
    fraction_.store(fraction, std::memory_order_relaxed);
    if (stage) stage_.store(stage, std::memory_order_relaxed);
  }
  double fraction() const { return fraction_.load(std::memory_order_relaxed); }
  /// A static string ("reading", ...), nullptr when none was given.
  const char* stage() const { return stage_.load(std::memory_order_relaxed); }
  void reset() { fraction_.store(0.0), stage_.store(nullptr); }

private:
  std::atomic<double> fraction_{0.0};
  std::atomic<const char*> stage_{nullptr};
};

class TaskWorker {
public:
  /// The task: runs on the worker thread; returns "" on success, else what went wrong (for the UI).
  using Task = std::function<std::string(const CancelToken& cancel, TaskProgress& progress)>;

  /// `background`: the thread runs at a lower priority (nice 10), so the UI's frames and the solver go first
  /// while it reads a mesh or writes a file.
  explicit TaskWorker(bool background = false);
  ~TaskWorker();
  TaskWorker(const TaskWorker&) = delete;
  TaskWorker& operator=(const TaskWorker&) = delete;

  /// Replaces the pending task and makes the running one stale. @return its generation (1, 2, ...)
  std::uint64_t submit(Task task);
  /// Makes every submitted task stale and drops a result not taken yet.
  void cancelAll();
  /// A task is pending or running (or its result not taken yet).
  bool busy() const { return busy_.load(std::memory_order_acquire); }
  /// The newest finished task: its generation and its failure text ("" on success). Once per finished task.
  struct Finished {
    std::uint64_t generation = 0;
    std::string error;
  };
  std::optional<Finished> takeFinished();
  /// Progress of the running task (0 when none).
  const TaskProgress& progress() const { return progress_; }
  /// Seconds since the running task started (0 when none runs).
  double elapsedSeconds() const;
  /// Called on the worker thread after a task finished (cheap, thread-safe).
  void setOnFinished(std::function<void()> callback);

private:
  void run();

  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::optional<std::pair<Task, std::uint64_t>> pending_;
  std::optional<Finished> finished_;
  bool stopping_ = false;
  std::function<void()> onFinished_;
  std::atomic<std::uint64_t> latest_{0};
  std::atomic<bool> busy_{false};
  std::atomic<bool> running_{false};
  std::atomic<std::int64_t> startedNs_{0};
  TaskProgress progress_;
  bool background_ = false;
  std::thread thread_; // last: started once every member above exists
};

} // namespace spin
