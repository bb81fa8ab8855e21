// The solver thread (STYLE 3.5): latest wins, stale and cancelled jobs never produce an outcome, the solver is
// rebuilt only for a new meshVersion, failures come back as outcomes, and the destructor joins promptly.

#include "spin/jobs/solver_worker.h"
#include "test_util.h"

#include <atomic>
#include <chrono>
#include <cstdio>
#include <thread>
#include <vector>

namespace spin {
namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

using test::cubeSphereMesh;

SolveJob makeJob(std::shared_ptr<const TriMesh> mesh, std::uint64_t meshVersion, double amplitude = 2.0) {
  SolveJob job;
  job.rho = test::bumpRho(*mesh, {0, 0, 1}, amplitude, 0.5);
  job.mesh = std::move(mesh);
  job.meshVersion = meshVersion;
  return job;
}

/// Polls takeOutcome() like the UI does (once per "frame") until one arrives or the time is up.
std::optional<SolveOutcome> waitForOutcome(SolverWorker& worker, double timeoutSeconds = 60.0) {
  const Clock::time_point t0 = Clock::now();
  while (secondsSince(t0) < timeoutSeconds) {
    if (std::optional<SolveOutcome> o = worker.takeOutcome()) return o;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return std::nullopt;
}

/// Waits until the worker's thread has picked up the job of `generation` (not merely pending), false on timeout.
bool waitUntilRunning(const SolverWorker& worker, std::uint64_t generation, double timeoutSeconds = 10.0) {
  const Clock::time_point t0 = Clock::now();
  for (;;) {
    const SolveProgress p = worker.progress();
    if (p.generation == generation && p.stage != SolveStage::Waiting && p.stage != SolveStage::Idle) return true;
    if (secondsSince(t0) > timeoutSeconds) return false;
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  return true;
}

/// Waits until the worker is no longer busy (nothing pending or running), collecting every outcome delivered meanwhile;
/// then polls a little longer.
std::vector<SolveOutcome> drain(SolverWorker& worker, double timeoutSeconds = 60.0) {
  std::vector<SolveOutcome> outcomes;
  const Clock::time_point t0 = Clock::now();
  while (worker.busy() && secondsSince(t0) < timeoutSeconds) {
    if (std::optional<SolveOutcome> o = worker.takeOutcome()) outcomes.push_back(std::move(*o));
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  if (std::optional<SolveOutcome> o = worker.takeOutcome()) outcomes.push_back(std::move(*o));
  return outcomes;
}

TEST(SolverWorker, DeliversTheSameResultAsADirectSolve) {
  auto mesh = test::sphereMesh(4);
  SolverWorker worker;
  EXPECT_FALSE(worker.takeOutcome().has_value());
  SolveJob job = makeJob(mesh, 1);
  const Eigen::VectorXd rho = job.rho;
  const std::uint64_t generation = worker.submit(std::move(job));
  EXPECT_EQ(generation, 1u);

  const std::optional<SolveOutcome> outcome = waitForOutcome(worker);
  ASSERT_TRUE(outcome.has_value());
  EXPECT_EQ(outcome->generation, generation);
  EXPECT_EQ(outcome->meshVersion, 1u);
  EXPECT_TRUE(outcome->solverRebuilt);
  ASSERT_TRUE(outcome->result.status.ok()) << outcome->result.status.message;
  EXPECT_GT(outcome->seconds, 0.0);

  SpinSolver direct(mesh);
  const SpinResult expected = direct.solve(rho, SpinOptions());
  ASSERT_TRUE(expected.status.ok());
  ASSERT_EQ(outcome->result.positions.rows(), mesh->nVertices());
  EXPECT_LT((outcome->result.positions - expected.positions).norm(), 1e-8);
  // Taken once: nothing more until the next submit.
  EXPECT_FALSE(worker.takeOutcome().has_value());
  EXPECT_FALSE(worker.busy());
  EXPECT_EQ(worker.progress().stage, SolveStage::Idle);
}

// rho = 0 comes back at once as the input, bit for bit, with no set-up and no factorisation; the next real job
// sets the solver up.
TEST(SolverWorker, ZeroRhoIsAnsweredWithoutASetUp) {
  auto mesh = cubeSphereMesh(48);
  SolverWorker worker;
  SolveJob job = makeJob(mesh, 1);
  job.rho.setZero();
  const std::uint64_t before = factorizationCount();
  worker.submit(job);
  const std::optional<SolveOutcome> outcome = waitForOutcome(worker);
  ASSERT_TRUE(outcome);
  ASSERT_TRUE(outcome->result.status.ok()) << outcome->result.status.message;
  EXPECT_EQ(outcome->result.positions, mesh->V);
  EXPECT_FALSE(outcome->solverRebuilt);
  EXPECT_EQ(factorizationCount(), before);
  worker.submit(makeJob(mesh, 1));
  const std::optional<SolveOutcome> real = waitForOutcome(worker);
  ASSERT_TRUE(real && real->result.status.ok());
  EXPECT_TRUE(real->solverRebuilt);
  EXPECT_GT(factorizationCount(), before);
}

TEST(SolverWorker, TwoQuickSubmitsDeliverOnlyTheNewerGeneration) {
  auto big = cubeSphereMesh(64); // 24,578 vertices: set-up and solve take a good fraction of a second
  auto small = test::sphereMesh(3);
  SolverWorker worker;
  const std::uint64_t g1 = worker.submit(makeJob(big, 1));
  ASSERT_TRUE(waitUntilRunning(worker, g1)); // the big job is running, not merely pending
  const std::uint64_t g2 = worker.submit(makeJob(small, 2));
  EXPECT_GT(g2, g1);
  EXPECT_EQ(worker.latestGeneration(), g2);

  const std::vector<SolveOutcome> outcomes = drain(worker);
  ASSERT_EQ(outcomes.size(), 1u);
  EXPECT_EQ(outcomes[0].generation, g2);
  EXPECT_EQ(outcomes[0].meshVersion, 2u);
  ASSERT_TRUE(outcomes[0].result.status.ok()) << outcomes[0].result.status.message;
  EXPECT_EQ(outcomes[0].result.positions.rows(), small->nVertices());
  // Nothing of the older generation shows up afterwards either.
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  EXPECT_FALSE(worker.takeOutcome().has_value());
}

TEST(SolverWorker, LatestRhoWinsOnTheSameMesh) {
  auto mesh = test::sphereMesh(20); // 4,002 vertices
  SolverWorker worker;
  // Three submits in a row: the first may start, the second is replaced in the pending slot or cancelled.
  SolveJob last = makeJob(mesh, 7, 3.0);
  const Eigen::VectorXd lastRho = last.rho;
  const std::uint64_t g1 = worker.submit(makeJob(mesh, 7, 1.0));
  worker.submit(makeJob(mesh, 7, 2.0));
  const std::uint64_t g3 = worker.submit(std::move(last));

  const std::vector<SolveOutcome> outcomes = drain(worker);
  // Normally just the last one; an older job can only show up if it finished before the next submit (a
  // descheduled test thread), and then strictly before the newer ones.
  ASSERT_FALSE(outcomes.empty());
  for (size_t i = 1; i < outcomes.size(); ++i) EXPECT_GT(outcomes[i].generation, outcomes[i - 1].generation);
  EXPECT_GE(outcomes.front().generation, g1);
  EXPECT_EQ(outcomes.back().generation, g3);
  ASSERT_TRUE(outcomes.back().result.status.ok()) << outcomes.back().result.status.message;
  SpinSolver direct(mesh);
  const SpinResult expected = direct.solve(lastRho, SpinOptions());
  const double radius = expected.positions.rowwise().norm().maxCoeff();
  EXPECT_LT((outcomes.back().result.positions - expected.positions).rowwise().norm().maxCoeff(), 1e-6 * radius);
}

TEST(SolverWorker, CancelledJobNeverProducesAnOutcome) {
  auto big = cubeSphereMesh(64);
  SolverWorker worker;
  // Cancelled while running.
  const std::uint64_t g1 = worker.submit(makeJob(big, 1));
  ASSERT_TRUE(waitUntilRunning(worker, g1));
  worker.cancelAll();
  EXPECT_TRUE(drain(worker).empty());
  EXPECT_FALSE(worker.takeOutcome().has_value());

  // Cancelled while pending (or just picked up): dropped as well.
  worker.submit(makeJob(big, 1));
  worker.cancelAll();
  EXPECT_TRUE(drain(worker).empty());
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_FALSE(worker.takeOutcome().has_value());

  // The worker still answers afterwards.
  auto small = test::sphereMesh(2);
  const std::uint64_t g = worker.submit(makeJob(small, 2));
  const std::optional<SolveOutcome> outcome = waitForOutcome(worker);
  ASSERT_TRUE(outcome.has_value());
  EXPECT_EQ(outcome->generation, g);
  EXPECT_TRUE(outcome->result.status.ok()) << outcome->result.status.message;
}

TEST(SolverWorker, MeshVersionChangeRebuildsTheSolver) {
  auto a = test::sphereMesh(3); // 92 vertices
  auto b = cubeSphereMesh(6);   // 218 vertices
  ASSERT_NE(a->nVertices(), b->nVertices());
  SolverWorker worker;

  worker.submit(makeJob(a, 1));
  std::optional<SolveOutcome> o = waitForOutcome(worker);
  ASSERT_TRUE(o.has_value());
  EXPECT_TRUE(o->solverRebuilt);
  ASSERT_TRUE(o->result.status.ok()) << o->result.status.message;
  EXPECT_EQ(o->result.positions.rows(), a->nVertices());
  EXPECT_EQ(o->result.qcPerFace.size(), a->nFaces());

  // Same meshVersion: the solver (and its set-up) is reused.
  worker.submit(makeJob(a, 1, 1.0));
  o = waitForOutcome(worker);
  ASSERT_TRUE(o.has_value());
  EXPECT_FALSE(o->solverRebuilt);
  EXPECT_TRUE(o->result.status.ok()) << o->result.status.message;

  // A new meshVersion: rebuilt for the new mesh; the result has its vertex count.
  worker.submit(makeJob(b, 2));
  o = waitForOutcome(worker);
  ASSERT_TRUE(o.has_value());
  EXPECT_TRUE(o->solverRebuilt);
  EXPECT_EQ(o->meshVersion, 2u);
  ASSERT_TRUE(o->result.status.ok()) << o->result.status.message;
  EXPECT_EQ(o->result.positions.rows(), b->nVertices());
  EXPECT_EQ(o->result.qcPerFace.size(), b->nFaces());

  // And back to the first mesh under yet another version.
  worker.submit(makeJob(a, 3));
  o = waitForOutcome(worker);
  ASSERT_TRUE(o.has_value());
  EXPECT_TRUE(o->solverRebuilt);
  ASSERT_TRUE(o->result.status.ok()) << o->result.status.message;
  EXPECT_EQ(o->result.positions.rows(), a->nVertices());
}

// With an ordering cache the first set-up of a mesh stores its ordering and the next one (the mesh reopened:
// another version) reads it; both solve alike.
TEST(SolverWorker, ASecondSetUpOfTheSameMeshReadsItsOrderingFromTheCache) {
  auto mesh = cubeSphereMesh(8);
  SolverWorker worker;
  worker.setOrderingCache(std::make_shared<const OrderingCache>(test::tmpDir("worker_orderings")));
  worker.submit(makeJob(mesh, 1));
  std::optional<SolveOutcome> first = waitForOutcome(worker);
  ASSERT_TRUE(first.has_value() && first->result.status.ok());
  EXPECT_EQ(first->setupTimes.cachedOrderings, 0);
  worker.submit(makeJob(mesh, 2));
  std::optional<SolveOutcome> second = waitForOutcome(worker);
  ASSERT_TRUE(second.has_value() && second->result.status.ok());
  EXPECT_TRUE(second->solverRebuilt);
  EXPECT_EQ(second->setupTimes.cachedOrderings, 1);
  EXPECT_LT((first->result.positions - second->result.positions).cwiseAbs().maxCoeff(), 1e-8);
}

TEST(SolverWorker, FailuresComeBackAsOutcomes) {
  auto mesh = test::sphereMesh(2);
  SolverWorker worker;

  SolveJob noMesh;
  noMesh.meshVersion = 1;
  worker.submit(std::move(noMesh));
  std::optional<SolveOutcome> o = waitForOutcome(worker);
  ASSERT_TRUE(o.has_value());
  EXPECT_EQ(o->result.status.code, StatusCode::InvalidInput);

  SolveJob wrongRho = makeJob(mesh, 2);
  wrongRho.rho = Eigen::VectorXd::Zero(3);
  worker.submit(std::move(wrongRho));
  o = waitForOutcome(worker);
  ASSERT_TRUE(o.has_value());
  EXPECT_EQ(o->result.status.code, StatusCode::InvalidInput);
  EXPECT_FALSE(o->result.status.message.empty());

  // A good job on the same meshVersion still works (the solver survives a bad request).
  worker.submit(makeJob(mesh, 2));
  o = waitForOutcome(worker);
  ASSERT_TRUE(o.has_value());
  EXPECT_TRUE(o->result.status.ok()) << o->result.status.message;
}

/// A converged solve of the bump at amplitude a0, then a preview at a1: both outcomes (nullopt where none came).
std::pair<std::optional<SolveOutcome>, std::optional<SolveOutcome>>
solveThenPreview(SolverWorker& worker, const std::shared_ptr<TriMesh>& mesh, double a0, double a1) {
  worker.submit(makeJob(mesh, 1, a0));
  std::optional<SolveOutcome> solved = waitForOutcome(worker);
  SolveJob preview = makeJob(mesh, 1, a1);
  preview.preview = true;
  worker.submit(std::move(preview));
  return {std::move(solved), waitForOutcome(worker)};
}

TEST(SolverWorker, PreviewJobsUseThePreviousFactor) {
  auto mesh = test::sphereMesh(4);
  SolverWorker worker;
  const auto [solved, preview] = solveThenPreview(worker, mesh, 2.0, 2.2);
  ASSERT_TRUE(solved && preview);
  ASSERT_TRUE(solved->result.status.ok());
  EXPECT_FALSE(solved->result.preview);
  ASSERT_TRUE(preview->result.status.ok()) << preview->result.status.message;
  EXPECT_TRUE(preview->result.preview);
  EXPECT_EQ(preview->result.positions.rows(), mesh->nVertices());
}

TEST(SolverWorker, ProgressShowsTheRunningJob) {
  auto big = cubeSphereMesh(64);
  SolverWorker worker;
  EXPECT_FALSE(worker.progress().busy);
  const std::uint64_t g = worker.submit(makeJob(big, 1));
  EXPECT_TRUE(worker.progress().busy); // from the submit on, even before the thread picks it up
  ASSERT_TRUE(waitUntilRunning(worker, g));
  // Set-up (~0.5 s here) and solve (~0.3 s) each last long enough to be seen; elapsed time only grows.
  bool sawSetup = false, sawSolving = false;
  double lastElapsed = 0;
  while (worker.busy()) {
    const SolveProgress q = worker.progress();
    if (q.generation == g) {
      EXPECT_GE(q.elapsedSeconds, lastElapsed);
      EXPECT_LT(q.elapsedSeconds, 30.0);
      lastElapsed = q.elapsedSeconds;
      sawSetup |= q.stage == SolveStage::Setup;
      sawSolving |= q.stage == SolveStage::Solving;
    }
    std::this_thread::sleep_for(std::chrono::microseconds(500));
  }
  EXPECT_TRUE(sawSetup);
  EXPECT_TRUE(sawSolving);
  EXPECT_GT(lastElapsed, 0.0);
  const std::optional<SolveOutcome> o = waitForOutcome(worker, 5.0);
  ASSERT_TRUE(o.has_value());
  EXPECT_TRUE(o->result.status.ok()) << o->result.status.message;
  EXPECT_FALSE(worker.progress().busy);
  EXPECT_EQ(worker.progress().elapsedSeconds, 0.0);
}

// Shutdown cancels the running solve between its iterations: it takes a small part of what the solve takes when
// it is let finish (measured first, on the same job). A new job submitted just before would supersede the running
// one and could start its factorisation, which cannot be interrupted inside CHOLMOD.
TEST(SolverWorker, DestructorWithARunningJobReturnsPromptly) {
  auto big = cubeSphereMesh(64);
  // A faint bump: gamma is then near 0, where the stopping test has no rounding floor, so an unreachable tolerance
  // makes every one of the iterations run (a long solve by construction, not by the machine's speed).
  SolveJob slow = makeJob(big, 1, 1e-9);
  slow.options.tolerance = 1e-300;
  slow.options.maxIterations = 40;
  const auto untilSolving = [](SolverWorker& worker) {
    const Clock::time_point t0 = Clock::now();
    // Into the eigen iterations (the factorisation before them cannot be interrupted).
    while (!(worker.progress().stage == SolveStage::Solving && worker.progress().solves >= 2) &&
           secondsSince(t0) < 60.0)
      std::this_thread::sleep_for(std::chrono::microseconds(500));
  };
  double full = 0;
  {
    SolverWorker worker;
    worker.submit(slow);
    untilSolving(worker);
    const Clock::time_point t0 = Clock::now();
    ASSERT_TRUE(waitForOutcome(worker, 120.0));
    full = secondsSince(t0);
  }
  auto worker = std::make_unique<SolverWorker>();
  worker->submit(slow);
  untilSolving(*worker);
  EXPECT_TRUE(worker->busy());
  const Clock::time_point t0 = Clock::now();
  worker.reset();
  const double shutdown = secondsSince(t0);
  std::printf("  the solve alone %.2f s, shutdown during it %.3f s\n", full, shutdown);
  EXPECT_GT(full, 0.2); // else the comparison below tells nothing
  EXPECT_LT(shutdown, 0.25 * full);
}

// Esc during "setting up..." frees the worker at once (a large mesh's set-up takes seconds).
// The set-up runs on its own thread and polls the cancel token between its stages, so the next request (another
// mesh here) is not held up by the abandoned set-up, which stops at its next stage.
// With a proxy size set, the set-up builds the proxy and previews come from it: near the converged surface of
// their rho, from the last converged solve.
TEST(SolverWorker, PreviewJobsOfALargeMeshUseItsProxy) {
  auto mesh = cubeSphereMesh(32); // 12,288 faces, "large" for this worker
  SolverWorker worker;
  worker.setProxyPreview(10000, 3000);
  const auto [solved, o] = solveThenPreview(worker, mesh, 2.0, 2.4);
  ASSERT_TRUE(solved && o);
  ASSERT_TRUE(solved->result.status.ok()) << solved->result.status.message;
  EXPECT_GT(solved->setupTimes.proxy, 0.0);
  const Eigen::MatrixX3d& before = solved->result.positions;
  ASSERT_TRUE(o->result.status.ok()) << o->result.status.message;
  EXPECT_TRUE(o->result.preview);
  EXPECT_EQ(o->result.poissonResidual, 0.0); // no fine Poisson solve: the proxy's displacement, lifted
  SpinSolver direct(mesh);
  const SpinResult converged = direct.solve(makeJob(mesh, 1, 2.4).rho, SpinOptions());
  ASSERT_TRUE(converged.converged);
  const double change = (converged.positions - before).rowwise().norm().mean();
  const double off = (converged.positions - o->result.positions).rowwise().norm().mean();
  EXPECT_GT(change, 1e-3);
  EXPECT_LT(off, 0.2 * change) << "change " << change << " off " << off;
}

TEST(SolverWorker, CancellingDuringSetupReturnsWithinASecond) {
  auto big = cubeSphereMesh(192); // 221k vertices: a set-up of about 3 s here, longer under the sanitizers
  SolverWorker worker;
  const std::uint64_t generation = worker.submit(makeJob(big, 1));
  ASSERT_TRUE(waitUntilRunning(worker, generation));
  const Clock::time_point started = Clock::now();
  while (worker.progress().stage != SolveStage::Setup && secondsSince(started) < 10.0)
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  ASSERT_EQ(worker.progress().stage, SolveStage::Setup);
  std::this_thread::sleep_for(std::chrono::milliseconds(200)); // into the set-up's stages

  const Clock::time_point t0 = Clock::now();
  worker.cancelAll();
  while (worker.busy() && secondsSince(t0) < 60.0) std::this_thread::sleep_for(std::chrono::microseconds(200));
  const double cancelled = secondsSince(t0);
  EXPECT_FALSE(worker.busy());
  EXPECT_LT(cancelled, 1.0);
  EXPECT_FALSE(worker.takeOutcome()); // a cancelled job answers nothing

  const Clock::time_point t1 = Clock::now();
  worker.submit(makeJob(cubeSphereMesh(4), 2)); // 98 vertices, another mesh
  const std::optional<SolveOutcome> next = waitForOutcome(worker, 60.0);
  const double nextSeconds = secondsSince(t1);
  ASSERT_TRUE(next);
  EXPECT_TRUE(next->result.status.ok()) << next->result.status.message;
  EXPECT_EQ(next->meshVersion, 2u);
  EXPECT_LT(nextSeconds, 1.0); // under ThreadSanitizer, beside the abandoned set-up's last stage: 0.35 s
  std::printf("  idle %.3f s after the cancel; the next mesh's solve %.3f s\n", cancelled, nextSeconds);
}

// A newer request of the same mesh adopts the set-up in flight instead of starting another, and a cancelled
// set-up leaves no solver behind: the next request of its mesh sets up again, correctly.
TEST(SolverWorker, ARequestOfTheSameMeshAdoptsTheSetupInFlight) {
  auto mesh = cubeSphereMesh(64); // 24.6k vertices: a set-up of about 0.25 s
  SolverWorker worker;
  const std::uint64_t first = worker.submit(makeJob(mesh, 1, 1.0));
  ASSERT_TRUE(waitUntilRunning(worker, first));
  worker.submit(makeJob(mesh, 1, 2.0)); // supersedes the first during its set-up
  const std::optional<SolveOutcome> o = waitForOutcome(worker, 120.0);
  ASSERT_TRUE(o);
  ASSERT_TRUE(o->result.status.ok()) << o->result.status.message;
  EXPECT_TRUE(o->solverRebuilt);
  SpinSolver direct(mesh);
  const SpinResult r = direct.solve(makeJob(mesh, 1, 2.0).rho, SpinOptions());
  ASSERT_TRUE(r.status.ok());
  EXPECT_LT((o->result.positions - r.positions).cwiseAbs().maxCoeff(), 1e-6);

  const std::uint64_t third = worker.submit(makeJob(mesh, 3, 1.0)); // another version: a set-up of its own
  ASSERT_TRUE(waitUntilRunning(worker, third));
  worker.cancelAll();
  (void)drain(worker);
  worker.submit(makeJob(mesh, 3, 2.0));
  const std::optional<SolveOutcome> again = waitForOutcome(worker, 120.0);
  ASSERT_TRUE(again);
  ASSERT_TRUE(again->result.status.ok()) << again->result.status.message;
  EXPECT_TRUE(again->solverRebuilt);
  EXPECT_LT((again->result.positions - r.positions).cwiseAbs().maxCoeff(), 1e-6);
}

TEST(SolverWorker, DestructorOfAnIdleWorker) {
  const Clock::time_point t0 = Clock::now();
  { SolverWorker worker; }
  EXPECT_LT(secondsSince(t0), 5.0);
}

// While a job runs, progress() shows its solves and residual as the eigen iteration goes (the status line).
TEST(SolverWorker, ProgressShowsSolvesAndResidualWhileRunning) {
  SolverWorker worker;
  auto mesh = cubeSphereMesh(40); // 9,602 vertices: a solve of about 0.1 s here
  SolveJob job = makeJob(mesh, 1);
  job.options.tolerance = 1e-12;
  worker.submit(job);
  int maxSolves = 0;
  double lastResidual = -1;
  std::optional<SolveOutcome> outcome;
  const Clock::time_point t0 = Clock::now();
  while (!(outcome = worker.takeOutcome()) && secondsSince(t0) < 60) {
    const SolveProgress p = worker.progress();
    if (p.stage == SolveStage::Solving && p.solves > maxSolves) maxSolves = p.solves, lastResidual = p.residual;
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  ASSERT_TRUE(outcome);
  ASSERT_TRUE(outcome->result.status.ok()) << outcome->result.status.message;
  EXPECT_GE(maxSolves, 1);
  EXPECT_LE(maxSolves, outcome->result.iterations);
  EXPECT_GT(lastResidual, 0.0);
  EXPECT_GE(lastResidual, outcome->result.eigenResidual); // the residual falls as the solve goes
  EXPECT_EQ(worker.progress().solves, 0);                 // idle: nothing running
}

// The outcome callback runs once per published outcome, after the outcome can be taken, and never for a
// cancelled job.
TEST(SolverWorker, OnOutcomeRunsWhenAnOutcomeIsReady) {
  SolverWorker worker;
  std::atomic<int> calls{0};
  worker.setOnOutcome([&] { ++calls; });
  auto mesh = cubeSphereMesh(12);
  worker.submit(makeJob(mesh, 1));
  std::optional<SolveOutcome> first = waitForOutcome(worker);
  ASSERT_TRUE(first);
  const Clock::time_point t0 = Clock::now();
  while (calls.load() < 1 && secondsSince(t0) < 10) std::this_thread::yield();
  EXPECT_EQ(calls.load(), 1);
  // A job on a new mesh (its set-up alone takes tens of milliseconds) cancelled at once cannot have finished:
  // no outcome and no call for it.
  worker.submit(makeJob(cubeSphereMesh(48), 2, 3.0));
  worker.cancelAll();
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_FALSE(worker.takeOutcome());
  EXPECT_EQ(calls.load(), 1);
}

} // namespace
} // namespace spin
