// The background task thread (TaskWorker): the newest task wins and a stale one is never delivered, a running
// task sees its cancellation, failures and exceptions come back as text, progress is readable while it runs,
// and the destructor joins a running task. Built into spin_worker_tests, so ThreadSanitizer checks it too.

#include "spin/jobs/task_worker.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <memory>
#include <stdexcept>
#include <thread>

namespace spin {
namespace {

using namespace std::chrono_literals;

std::optional<TaskWorker::Finished> waitFinished(TaskWorker& worker) {
  for (int i = 0; i < 20000; ++i) {
    if (std::optional<TaskWorker::Finished> f = worker.takeFinished()) return f;
    std::this_thread::sleep_for(100us);
  }
  return std::nullopt;
}

TEST(TaskWorker, TheNewestTaskWinsAndAStaleOneIsNeverDelivered) {
  TaskWorker worker;
  auto first = std::make_shared<std::atomic<bool>>(false), stopped = std::make_shared<std::atomic<bool>>(false);
  worker.submit([first, stopped](const CancelToken& cancel, TaskProgress& progress) {
    first->store(true);
    for (int i = 0; i < 10000 && !cancel.cancelled(); ++i) {
      progress.set(i / 10000.0, "spinning");
      std::this_thread::sleep_for(100us);
    }
    stopped->store(cancel.cancelled());
    return std::string();
  });
  while (!first->load()) std::this_thread::sleep_for(100us);
  auto value = std::make_shared<int>(0);
  const std::uint64_t second = worker.submit([value](const CancelToken&, TaskProgress&) {
    *value = 42;
    return std::string();
  });
  const std::optional<TaskWorker::Finished> done = waitFinished(worker);
  ASSERT_TRUE(done);
  EXPECT_EQ(done->generation, second); // the first task's end is not delivered
  EXPECT_TRUE(done->error.empty());
  EXPECT_EQ(*value, 42);
  EXPECT_TRUE(stopped->load()); // it saw its cancellation
  EXPECT_FALSE(worker.takeFinished());
  EXPECT_FALSE(worker.busy());
}

TEST(TaskWorker, FailuresAndExceptionsComeBackAsText) {
  TaskWorker worker;
  worker.submit([](const CancelToken&, TaskProgress&) { return std::string("the file is gone"); });
  std::optional<TaskWorker::Finished> done = waitFinished(worker);
  ASSERT_TRUE(done);
  EXPECT_EQ(done->error, "the file is gone");
  worker.submit([](const CancelToken&, TaskProgress&) -> std::string { throw std::runtime_error("boom"); });
  done = waitFinished(worker);
  ASSERT_TRUE(done);
  EXPECT_NE(done->error.find("boom"), std::string::npos);
}

TEST(TaskWorker, CancelAllDropsTheResultAndProgressIsReadable) {
  TaskWorker worker(/*background=*/true);
  auto started = std::make_shared<std::atomic<bool>>(false);
  worker.submit([started](const CancelToken& cancel, TaskProgress& progress) {
    progress.set(0.5, "half");
    started->store(true);
    while (!cancel.cancelled()) std::this_thread::sleep_for(100us);
    return std::string();
  });
  while (!started->load()) std::this_thread::sleep_for(100us);
  EXPECT_TRUE(worker.busy());
  EXPECT_EQ(worker.progress().fraction(), 0.5);
  EXPECT_STREQ(worker.progress().stage(), "half");
  EXPECT_GE(worker.elapsedSeconds(), 0.0);
  worker.cancelAll();
  for (int i = 0; i < 20000 && worker.busy(); ++i) std::this_thread::sleep_for(100us);
  EXPECT_FALSE(worker.busy());
  EXPECT_FALSE(worker.takeFinished());
}

TEST(TaskWorker, TheDestructorJoinsARunningTask) {
  auto done = std::make_shared<std::atomic<bool>>(false);
  {
    TaskWorker worker;
    worker.submit([done](const CancelToken& cancel, TaskProgress&) {
      while (!cancel.cancelled()) std::this_thread::sleep_for(100us);
      done->store(true);
      return std::string();
    });
    std::this_thread::sleep_for(5ms);
  }
  EXPECT_TRUE(done->load());
}

} // namespace
} // namespace spin
