#include "spin/jobs/solver_worker.h"

#include "spin/solver/projection.h"
#include "steady_clock.h"

#include <chrono>
#include <exception>
#include <new>
#include <string>
#include <utility>

namespace spin {

namespace {

SolveStage stageOf(const SolveJob& job) {
  return job.lambda ? SolveStage::Reconstructing : job.preview ? SolveStage::Previewing : SolveStage::Solving;
}

} // namespace

const char* solveStageName(SolveStage stage) {
  switch (stage) {
  case SolveStage::Idle:
    return "idle";
  case SolveStage::Waiting:
    return "waiting";
  case SolveStage::Setup:
    return "setting up";
  case SolveStage::Solving:
    return "solving";
  case SolveStage::Previewing:
    return "previewing";
  case SolveStage::Reconstructing:
    return "reconstructing";
  }
  return "?";
}

SolverWorker::SolverWorker() : thread_([this] { run(); }) {}

SolverWorker::~SolverWorker() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
    pending_.reset();
    latest_.fetch_add(1, std::memory_order_acq_rel); // the running job is stale from its next poll on
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
  if (setup_) abandonSetup();
  reapAbandoned(true);
}

std::uint64_t SolverWorker::submit(SolveJob job) {
  std::uint64_t generation = 0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    generation = latest_.fetch_add(1, std::memory_order_acq_rel) + 1;
    pending_ = Pending{std::move(job), generation}; // replaces; never queues
    finished_.reset(); // an outcome not taken yet is superseded: only the newest generation is delivered
    if (running_.load(std::memory_order_acquire) == 0) setStage(SolveStage::Waiting);
    busy_.store(true, std::memory_order_release);
  }
  wake_.notify_one();
  return generation;
}

void SolverWorker::cancelAll() {
  std::lock_guard<std::mutex> lock(mutex_);
  latest_.fetch_add(1, std::memory_order_acq_rel);
  pending_.reset();
  finished_.reset();
  // A running job stays busy until it notices (at its next poll); it will publish nothing.
  const bool running = running_.load(std::memory_order_acquire) != 0;
  if (!running) setStage(SolveStage::Idle);
  busy_.store(running, std::memory_order_release);
}

std::optional<SolveOutcome> SolverWorker::takeOutcome() {
  std::lock_guard<std::mutex> lock(mutex_);
  std::optional<SolveOutcome> out = std::move(finished_);
  finished_.reset();
  return out;
}

SolveProgress SolverWorker::progress() const {
  SolveProgress p;
  p.busy = busy_.load(std::memory_order_acquire);
  if (!p.busy) return p;
  p.stage = static_cast<SolveStage>(stage_.load(std::memory_order_acquire));
  p.generation = running_.load(std::memory_order_acquire);
  if (p.generation == 0) return p;
  p.elapsedSeconds = secondsBetweenNs(startedNs_.load(std::memory_order_acquire), steadyNowNs());
  if (p.elapsedSeconds < 0) p.elapsedSeconds = 0;
  p.solves = counters_.solves.load(std::memory_order_relaxed);
  p.residual = counters_.residual.load(std::memory_order_relaxed);
  return p;
}

void SolverWorker::run() {
  for (;;) {
    Pending pending;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [&] { return stopping_ || pending_.has_value(); });
      if (stopping_) break;
      pending = std::move(*pending_);
      pending_.reset();
      // The start time first: a progress() that sees the generation also sees when the job started.
      startedNs_.store(steadyNowNs(), std::memory_order_release);
      running_.store(pending.generation, std::memory_order_release);
      setStage(stageOf(pending.job));
    }

    SolveOutcome outcome = execute(pending);
    // The job's snapshot (mesh, rho) is released here, before the outcome becomes visible.
    pending = Pending{};

    std::function<void()> notify;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      // Publish only an answer to the newest request: a stale job (a newer submit, cancelAll or the destructor
      // came while it ran) is dropped even when it got to the end before noticing.
      const bool current = outcome.generation == latest_.load(std::memory_order_acquire);
      if (current && outcome.result.status.code != StatusCode::Cancelled && !stopping_) {
        finished_ = std::move(outcome);
        notify = onOutcome_;
      }
      running_.store(0, std::memory_order_release);
      const bool more = pending_.has_value();
      setStage(more ? SolveStage::Waiting : SolveStage::Idle);
      busy_.store(more, std::memory_order_release);
    }
    if (notify) notify(); // outside the lock: it may call back into takeOutcome()
    reapAbandoned(false);
  }
  // Free the solver's factors on this thread, before join() returns.
  solver_.reset();
}

Status SolverWorker::awaitSetup(const SolveJob& job, const CancelToken& cancel) {
  reapAbandoned(false);
  if (setup_ && setup_->meshVersion != job.meshVersion) abandonSetup();
  if (!setup_) {
    setup_ = std::make_unique<SetupTask>();
    SetupTask* task = setup_.get();
    task->mesh = job.mesh;
    task->meshVersion = job.meshVersion;
    setupThreads_.fetch_add(1, std::memory_order_acq_rel);
    const int proxyMin = proxyMinFaces_.load(std::memory_order_relaxed);
    const int proxyFaces = proxyFaces_.load(std::memory_order_relaxed);
    std::shared_ptr<const OrderingCache> orderings;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      orderings = orderings_;
    }
    task->thread = std::thread([this, task, proxyMin, proxyFaces, orderings] {
      // Nothing escapes the thread (see execute()).
      try {
        const CancelToken abandoned(&task->abandoned, 0);
        task->solver = std::make_unique<SpinSolver>(task->mesh, abandoned, orderings);
        if (proxyMin > 0 && task->solver->setupStatus().ok())
          (void)task->solver->prepareProxyPreview(proxyMin, proxyFaces, abandoned);     // -1: abandoned, below
        if (task->abandoned.load(std::memory_order_acquire) != 0) task->solver.reset(); // free it now
      } catch (const std::bad_alloc&) {
        task->solver.reset();
        task->failure = Status::fail(StatusCode::InternalError, "out of memory during the solver's set-up");
      } catch (const std::exception& e) {
        task->solver.reset();
        task->failure = Status::fail(StatusCode::InternalError, std::string("the set-up failed: ") + e.what());
      } catch (...) {
        task->solver.reset();
        task->failure = Status::fail(StatusCode::InternalError, "the set-up failed with an unknown exception");
      }
      task->done.store(true, std::memory_order_release);
      setupThreads_.fetch_sub(1, std::memory_order_acq_rel);
    });
  }
  while (!setup_->done.load(std::memory_order_acquire)) {
    if (cancel.cancelled()) {
      bool keep = false; // a pending request of the same mesh will adopt it
      {
        std::lock_guard<std::mutex> lock(mutex_);
        keep = !stopping_ && pending_ && pending_->job.meshVersion == setup_->meshVersion;
      }
      if (!keep) abandonSetup();
      return Status::cancelled();
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  setup_->thread.join();
  std::unique_ptr<SetupTask> task = std::move(setup_);
  if (!task->solver) return task->failure.ok() ? Status::cancelled() : task->failure;
  solver_ = std::move(task->solver);
  solverMeshVersion_ = task->meshVersion;
  return Status::success(); // a set-up that failed on its own (setupStatus()) is reported by the caller
}

void SolverWorker::abandonSetup() {
  setup_->abandoned.store(1, std::memory_order_release);
  abandoned_.push_back(std::move(setup_));
}

void SolverWorker::reapAbandoned(bool waitAll) {
  for (auto it = abandoned_.begin(); it != abandoned_.end();) {
    if (waitAll || (*it)->done.load(std::memory_order_acquire)) {
      (*it)->thread.join();
      it = abandoned_.erase(it);
    } else {
      ++it;
    }
  }
}

void SolverWorker::project(const SolveJob& job, const CancelToken& cancel, SolveOutcome& outcome) {
  Status s = fitSimilarities(*job.mesh, *job.projectOnto, outcome.mu, outcome.fittedRho);
  if (!s.ok()) {
    outcome.result.status = s;
    return;
  }
  SpinOptions o = job.options;
  o.warmStart = false; // the fitted rho is far from the last one
  const SpinResult solved = solver_->solve(outcome.fittedRho, o, cancel);
  if (!solved.status.ok()) {
    outcome.result = solved;
    return;
  }
  outcome.alignedLambda = alignToSimilarities(solved.lambda, outcome.mu);
  const Eigen::MatrixX4d mixed = (1 - job.blend) * outcome.alignedLambda + job.blend * outcome.mu;
  outcome.result = solver_->reconstruct(mixed, job.options);
  // The eigen solve's numbers, with the blend's surface and quality.
  outcome.result.eigenvalue = solved.eigenvalue;
  outcome.result.eigenResidual = solved.eigenResidual;
  outcome.result.residualFloor = solved.residualFloor;
  outcome.result.iterations = solved.iterations;
  outcome.result.converged = solved.converged;
  outcome.result.times = solved.times;
}

SolveOutcome SolverWorker::execute(const Pending& pending) {
  const SolveJob& job = pending.job;
  counters_.reset();
  const CancelToken cancel(&latest_, pending.generation, &counters_);
  const std::int64_t t0 = steadyNowNs();
  SolveOutcome outcome;
  outcome.generation = pending.generation;
  outcome.meshVersion = job.meshVersion;
  outcome.tag = job.tag;
  // Job boundary: an exception leaving a std::thread is std::terminate, so everything is caught here.
  try {
    if (!job.mesh) {
      outcome.result.status = Status::invalid("the solve request has no mesh");
    } else if (!job.lambda && !job.projectOnto && isIdentityRequest(*job.mesh, job.rho, job.options)) {
      // Nothing to do (rho = 0, or a constant on a closed surface): the input as it is, without a set-up or a
      // factorisation.
      outcome.result = identityResult(*job.mesh, job.options, job.rho[0]);
      outcome.result.preview = job.preview;
      if (job.placeOnto && outcome.result.status.ok() && outcome.result.positions.rows() == job.placeOnto->rows())
        outcome.result.positions = placeOnto(*job.mesh, outcome.result.positions, *job.placeOnto);
    } else {
      if (!solver_ || solverMeshVersion_ != job.meshVersion) {
        setStage(SolveStage::Setup);
        solver_.reset(); // free the old factors before allocating the new ones
        const Status set = awaitSetup(job, cancel);
        if (!set.ok()) {
          outcome.result.status = set;
          outcome.seconds = secondsBetweenNs(t0, steadyNowNs());
          return outcome;
        }
        outcome.solverRebuilt = true;
        setStage(stageOf(job));
      }
      outcome.setupTimes = solver_->setupTimes();
      if (cancel.cancelled()) {
        outcome.result.status = Status::cancelled();
      } else if (!solver_->setupStatus().ok()) {
        outcome.result.status = solver_->setupStatus();
      } else if (job.lambda) {
        outcome.result = solver_->reconstruct(*job.lambda, job.options);
      } else if (job.projectOnto) {
        project(job, cancel, outcome);
      } else if (job.preview) {
        outcome.result = solver_->preview(job.rho, job.options, cancel);
      } else {
        outcome.result = solver_->solve(job.rho, job.options, cancel);
      }
      if (job.placeOnto && outcome.result.status.ok() && outcome.result.positions.rows() == job.placeOnto->rows())
        outcome.result.positions = placeOnto(*job.mesh, outcome.result.positions, *job.placeOnto);
    }
  } catch (const std::bad_alloc&) {
    solver_.reset(); // its state is unknown after a throw; the next job rebuilds it
    outcome.result = SpinResult{};
    outcome.result.status = Status::fail(StatusCode::InternalError, "out of memory during the solve");
  } catch (const std::exception& e) {
    solver_.reset();
    outcome.result = SpinResult{};
    outcome.result.status = Status::fail(StatusCode::InternalError, std::string("the solve failed: ") + e.what());
  } catch (...) {
    solver_.reset();
    outcome.result = SpinResult{};
    outcome.result.status = Status::fail(StatusCode::InternalError, "the solve failed with an unknown exception");
  }
  outcome.seconds = secondsBetweenNs(t0, steadyNowNs());
  return outcome;
}

} // namespace spin
