#pragma once
// Between the document and the solver thread (SolverWorker): what to send, when, and what to do with the
// answer. Edits go through edited(live): with auto-solve on, a live edit (a brush dab, a moving slider) sends
// a live preview — one in flight at a time; an edit during a running preview waits for it, and the next preview
// takes the newest rho — and a final edit (the release) sends the converged solve. poll() takes a finished
// outcome once per frame and puts it into the document when it belongs to this mesh and is not older than
// what is shown; a failed solve keeps the last good surface and says why.

#include "document.h"
#include "messages.h"

#include "spin/jobs/solver_worker.h"
#include "spin/solver/spin_solver.h"

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>

namespace spin::app {

/// What a projection found (Sec. 7.2), kept for its blend slider: the fitted similarities, the fitted rho and the
/// solve's lambda aligned to mu.
struct ProjectionFit {
  Eigen::MatrixX4d mu, alignedLambda;
  Eigen::VectorXd rho;
};

/// The last outcome shown (the positions live in Document::deformed).
struct SolveSummary {
  enum class Kind { Solve, Preview, Reconstruction, Projection };
  bool valid = false;
  Kind kind = Kind::Solve;
  const void* owner = nullptr; // the tool that asked for it (nullptr: the document's own solve)
  std::uint64_t generation = 0;
  SpinResult result; // positions and lambda cleared
  SetupTimes setupTimes;
  bool solverRebuilt = false;
  double seconds = 0; // wall time of the job
  SpinOptions options;
  std::shared_ptr<const ProjectionFit> projection; // of a projection job
  std::string quality; // qualityWarning() of a converged result far from conformal ("" when it is fine)
};

class SolveController {
public:
  SolveController(Document& document, Messages& messages, bool autoSolve);

  SpinOptions& options() { return options_; }
  const SpinOptions& options() const { return options_; }
  bool& autoSolve() { return autoSolve_; }
  bool autoSolve() const { return autoSolve_; }

  /// The converged solve of the document as it is now (never blocks). @return its generation, 0 without a mesh
  std::uint64_t requestSolve();
  /// A live preview (the previous factor, a few steps), throttled to one in flight.
  void requestPreview();
  /// After an edit of rho: with auto-solve, a preview when `live`, else the converged solve.
  void edited(bool live);
  /// The surface of a given lambda (a projection's blend, a Dirac sphere), placed onto `placeOnto` when given;
  /// throttled like previews (one in flight, the newest waits). @return its generation (0 when it waits)
  std::uint64_t requestReconstruction(std::shared_ptr<const Eigen::MatrixX4d> lambda,
                                      std::shared_ptr<const Eigen::MatrixX3d> placeOnto, const void* owner);
  /// A projection onto `target` (same vertices and faces) with a blend: its fit lands in last().projection.
  std::uint64_t requestProjection(std::shared_ptr<const Eigen::MatrixX3d> target, double blend, const void* owner);
  /// The generation of the newest request (also a throttled one still waiting), 0 when none was made.
  std::uint64_t newestRequest() const { return newest_; }
  void cancel();
  /// Whether destroying the controller would wait for the solver thread (SolverWorker::destructorWouldWait).
  bool shutdownWouldWait() const { return worker_.destructorWouldWait(); }
  /// Takes a finished outcome, if any (UI thread, once per frame). @return true when the document changed
  bool poll();
  /// A new mesh: every request for the old one is dropped, and nothing is shown yet.
  void meshChanged();

  /// A solve is pending or running (or its outcome not polled yet).
  bool solving() const { return worker_.busy() || awaiting_ != 0; }
  /// A live job (a preview, a reconstruction) is in flight: a stroke or a drag goes on.
  bool live() const { return liveInFlight_; }
  SolveProgress progress() const { return worker_.progress(); }
  const SolveSummary& last() const { return last_; }
  /// Live previews shown since the mesh was opened.
  int previewsShown() const { return previewsShown_; }
  /// Why the newest solve failed ("" after a success).
  const std::string& lastError() const { return lastError_; }
  /// Called on the solver thread when an outcome is ready (the platform layer wakes its event loop).
  void setOnOutcome(std::function<void()> callback) { worker_.setOnOutcome(std::move(callback)); }
  /// The set-ups' ordering cache (SolverWorker::setOrderingCache).
  void setOrderingCache(std::shared_ptr<const OrderingCache> cache) { worker_.setOrderingCache(std::move(cache)); }

private:
  /// A job of the document as it is; `withBoundary`: under the document's boundary condition (solves and
  /// previews), else the free boundary (reconstructions and projections of a given deformation).
  SolveJob job(bool preview, bool withBoundary = true) const;
  std::uint64_t submit(SolveJob job, SolveSummary::Kind kind);
  void submitThrottled(SolveJob job, SolveSummary::Kind kind);
  bool take(); // poll's part that shows a finished outcome

  Document& doc_;
  Messages& messages_;
  SolverWorker worker_;
  SpinOptions options_;
  // What each request in flight asked for (its kind and options), by generation: an outcome is labelled by its
  // own request, also when a newer one was sent meanwhile.
  struct Submitted {
    SolveSummary::Kind kind = SolveSummary::Kind::Solve;
    SpinOptions options;
  };
  std::map<std::uint64_t, Submitted> submitted_;
  bool autoSolve_ = true;
  std::uint64_t awaiting_ = 0;     // generation submitted and not answered yet (0 = none)
  bool liveInFlight_ = false;      // a throttled job (preview, reconstruction) is running
  std::optional<SolveJob> wanted_; // the newest throttled job, waiting for the running one
  SolveSummary::Kind wantedKind_ = SolveSummary::Kind::Preview;
  std::uint64_t newest_ = 0;
  SolveSummary last_;
  int previewsShown_ = 0;
  std::string lastError_;
};

} // namespace spin::app
