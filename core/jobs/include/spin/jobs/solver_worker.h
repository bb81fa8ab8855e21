#pragma once
// The solver thread between the editor and SpinSolver (STYLE 3.5).
//
// - Snapshot in: a SolveJob holds the mesh by shared_ptr<const TriMesh> and its own copy of rho per face, so the
//   UI may edit its rho while a solve runs.
// - Latest wins: one pending slot, not a queue. submit() replaces it and bumps an atomic generation; the running
//   job polls a CancelToken on that generation and quits when it is stale. A stale or cancelled job never
//   produces an outcome.
// - The UI polls (takeOutcome(), once per frame); the worker never calls back and never touches GL or ImGui.
// - One SpinSolver, rebuilt only when the job's meshVersion changes (its per-mesh set-up is reused).
// - Nothing escapes the thread: exceptions (bad_alloc, ...) become an InternalError outcome.
// - The per-mesh set-up runs on a thread of its own, so a cancelled one is not waited for: the worker stops
//   waiting at once, and the set-up stops at its next stage (SpinSolver polls between them). It is kept for a
//   pending request of the same mesh, which adopts it, and abandoned otherwise. A large mesh's proxy for previews
//   (proxy_preview.h) is built there too, after the solver's own set-up.
// - The destructor cancels the running job, wakes the thread and joins it, and joins abandoned set-ups (each
//   stops at its next stage); nothing is detached.

#include "spin/base/status.h"
#include "spin/mesh/tri_mesh.h"
#include "spin/solver/ordering_cache.h"
#include "spin/solver/proxy_preview.h"
#include "spin/solver/spin_solver.h"

#include <Eigen/Core>
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

namespace spin {

/// One request to the worker: everything the solve reads, by value or as an immutable snapshot.
struct SolveJob {
  std::shared_ptr<const TriMesh> mesh; // must stay the same object for one meshVersion
  std::uint64_t meshVersion = 0;       // changes whenever the document loads another mesh
  Eigen::VectorXd rho;                 // #F rho per face (a copy)
  SpinOptions options;
  bool preview = false; // SpinSolver::preview (previous factor, few steps) instead of solve
  // Instead of solving for rho: the surface of this similarity field (SpinSolver::reconstruct; #V quaternions),
  // e.g. a blend of a projection or a Dirac sphere. No factorisation of E.
  std::shared_ptr<const Eigen::MatrixX4d> lambda;
  // A projection (Sec. 7.2): the similarities mu of this deformation and the rho fitted to them replace `rho`;
  // the solve's lambda, aligned to mu, is blended with mu by `blend` (0: the spin transformation). The outcome
  // carries mu, rho and the aligned lambda.
  std::shared_ptr<const Eigen::MatrixX3d> projectOnto;
  double blend = 0;
  // Placed onto these positions by the best similarity afterwards (a projection's target), when set.
  std::shared_ptr<const Eigen::MatrixX3d> placeOnto;
  std::uintptr_t tag = 0; // the caller's mark (which tool asked), handed back in the outcome
};

/// The answer to the newest job, taken by the UI thread.
struct SolveOutcome {
  std::uint64_t generation = 0;  // what submit() returned for the job
  std::uint64_t meshVersion = 0; // the job's meshVersion
  std::uintptr_t tag = 0;        // the job's tag
  SpinResult result;             // status InternalError when the job threw; never Cancelled
  bool solverRebuilt = false;    // this job built a new SpinSolver (first job, or a new meshVersion)
  SetupTimes setupTimes;         // of the solver that did the job (seconds, once per mesh)
  double seconds = 0;            // wall time of the whole job, set-up included
  // Of a projection job: the fitted similarities, the fitted rho and the solve's lambda aligned to mu.
  Eigen::MatrixX4d mu, alignedLambda;
  Eigen::VectorXd fittedRho;
};

/// What the worker is doing now.
enum class SolveStage {
  Idle,
  Waiting,       // submitted, not picked up by the thread yet
  Setup,         // building the SpinSolver for a new mesh (pattern, analysis, Laplacian)
  Solving,       // SpinSolver::solve
  Previewing,    // SpinSolver::preview
  Reconstructing // the surface of a given lambda

};
const char* solveStageName(SolveStage stage);

/// A consistent-enough snapshot for a status line ("solving... 0.4 s"); read from atomics, never blocks.
struct SolveProgress {
  bool busy = false;                   // a job is pending or running: an outcome may still come
  SolveStage stage = SolveStage::Idle; // of the running job; Waiting while only a pending one exists
  std::uint64_t generation = 0;        // of the running job (0 when none runs)
  double elapsedSeconds = 0;           // since the running job started (0 when none runs)
  int solves = 0;                      // linear solves of the running job so far
  double residual = -1;                // its eigen residual after the last step (-1: none yet)
};

class SolverWorker {
public:
  /// Starts the thread; it sleeps until the first submit().
  SolverWorker();
  /// Cancels the running job, drops the pending one and joins the thread.
  ~SolverWorker();
  SolverWorker(const SolverWorker&) = delete;
  SolverWorker& operator=(const SolverWorker&) = delete;

  /// UI thread. Replaces the pending job (latest wins), makes the running one stale and drops a finished
  /// outcome not taken yet (it is older than this job).
  /// @return the job's generation (1, 2, ...), as found again in its SolveOutcome
  std::uint64_t submit(SolveJob job);

  /// UI thread. Makes every submitted job stale (the running one stops at its next poll, the pending one is
  /// dropped) and drops an outcome not yet taken, e.g. before loading another mesh.
  void cancelAll();

  /// UI thread, non-blocking: the finished outcome, if there is one not taken yet.
  std::optional<SolveOutcome> takeOutcome();

  /// Called on the worker thread right after an outcome is published (e.g. glfwPostEmptyEvent, so a UI that
  /// sleeps in its event wait draws the new surface at once). Must be cheap and thread-safe; never from a lock.
  void setOnOutcome(std::function<void()> callback) {
    std::lock_guard<std::mutex> lock(mutex_);
    onOutcome_ = std::move(callback);
  }

  /// Previews of a mesh (or of each part) of at least minFaces triangles solve on a proxy of about targetFaces
  /// (proxy_preview.h), built with the set-up; minFaces 0 turns proxies off. Takes effect at the next mesh's
  /// set-up. Default: kProxyPreviewMinFaces and kProxyPreviewFaces.
  void setProxyPreview(int minFaces, int targetFaces) {
    proxyMinFaces_.store(minFaces, std::memory_order_relaxed);
    proxyFaces_.store(targetFaces, std::memory_order_relaxed);
  }

  /// Set-ups read the vertex graph's ordering from this cache and store it there (ordering_cache.h); null, the
  /// default, computes it every time. Takes effect at the next mesh's set-up.
  void setOrderingCache(std::shared_ptr<const OrderingCache> cache) {
    std::lock_guard<std::mutex> lock(mutex_);
    orderings_ = std::move(cache);
  }

  /// Any thread, non-blocking.
  SolveProgress progress() const;
  /// A job is pending or running (from submit() until its outcome is published or dropped).
  bool busy() const { return busy_.load(std::memory_order_acquire); }
  /// The generation of the newest submit() (or cancelAll()).
  std::uint64_t latestGeneration() const { return latest_.load(std::memory_order_acquire); }
  /// The destructor would wait: a job runs (a factorisation is not interrupted) or an abandoned set-up has not
  /// reached its next stage yet. The editor's quit ends the process instead (it has nothing to write).
  bool destructorWouldWait() const {
    return busy() || running_.load(std::memory_order_acquire) != 0 ||
           setupThreads_.load(std::memory_order_acquire) != 0;
  }

private:
  struct Pending {
    SolveJob job;
    std::uint64_t generation = 0;
  };

  void run(); // the thread's body
  SolveOutcome execute(const Pending& pending);
  void project(const SolveJob& job, const CancelToken& cancel, SolveOutcome& outcome);
  void setStage(SolveStage stage) { stage_.store(static_cast<int>(stage), std::memory_order_release); }

  // A SpinSolver being set up on its own thread.
  struct SetupTask {
    std::shared_ptr<const TriMesh> mesh;
    std::uint64_t meshVersion = 0;
    std::atomic<std::uint64_t> abandoned{0}; // the set-up's CancelToken is (&abandoned, 0): cancelled once 1
    std::unique_ptr<SpinSolver> solver;      // written by the set-up thread before `done`
    Status failure;                          // an exception of the set-up
    std::atomic<bool> done{false};
    std::thread thread;
  };
  /// Makes solver_ the set-up solver of job's mesh (adopting a set-up in flight for it): success, the set-up's
  /// failure, or Cancelled as soon as `cancel` is.
  Status awaitSetup(const SolveJob& job, const CancelToken& cancel);
  void abandonSetup();              // setup_ is told to stop and moved to abandoned_
  void reapAbandoned(bool waitAll); // joins the abandoned set-ups that are done (all of them: waitAll)

  // === Guarded by mutex_
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::optional<Pending> pending_;
  std::optional<SolveOutcome> finished_;
  bool stopping_ = false;
  std::function<void()> onOutcome_;

  // === Atomics (read without the lock)
  std::atomic<std::uint64_t> latest_{0};   // the newest generation; CancelTokens point here
  std::atomic<bool> busy_{false};          // a job is pending or running
  std::atomic<int> stage_{0};              // SolveStage of the running job
  std::atomic<std::uint64_t> running_{0};  // generation of the running job
  std::atomic<std::int64_t> startedNs_{0}; // steady_clock time the running job started, in nanoseconds
  SolveCounters counters_;                 // of the running job
  std::atomic<int> setupThreads_{0};       // set-up threads not finished yet
  std::atomic<int> proxyMinFaces_{kProxyPreviewMinFaces}, proxyFaces_{kProxyPreviewFaces};
  std::shared_ptr<const OrderingCache> orderings_; // under mutex_

  // === Worker thread only
  std::unique_ptr<SpinSolver> solver_;
  std::uint64_t solverMeshVersion_ = 0;
  std::unique_ptr<SetupTask> setup_;                  // the set-up in flight, if any
  std::vector<std::unique_ptr<SetupTask>> abandoned_; // set-ups told to stop, not joined yet

  std::thread thread_; // last: started once every member above exists
};

} // namespace spin
