#pragma once
// The stand-in of a large mesh on screen (core's stand_in.h): a copy of about 30k faces, built in the
// background when a mesh of at least 200k faces is shown, and drawn instead of the mesh while the view moves
// (a camera drag, the wheel, a brush stroke, and kLinger seconds after) when the mesh's own frames are slower
// than the budget (50 ms: measured on the mesh's frames, glFinish included, so a GPU that draws the mesh fast
// never sees the stand-in). Once the view rests, the next frame is the mesh's, with every upload that waited.

#include "spin/jobs/task_worker.h"
#include "spin/mesh/stand_in.h"
#include "spin/mesh/tri_mesh.h"
#include "spin/render/renderer.h"

#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace spin::app {

class StandInDisplay {
public:
  /// How long after the last motion frames still draw the stand-in (seconds), by default.
  static constexpr double kLinger = 0.35;
  /// The mesh's frames slower than this (ms) make moving frames draw the stand-in, by default.
  static constexpr double kFrameBudgetMs = 50.0;

  StandInDisplay();
  /// View > Stand-in while moving (default on).
  bool enabled = true;
  /// Meshes of at least minFaces get a stand-in of about `faces` (minFaces 0: none); from the next mesh on.
  void setSize(int minFaces, int faces) { minFaces_ = minFaces, faces_ = faces; }
  void setFrameBudget(double ms) { budgetMs_ = ms; }
  void setLinger(double seconds) { linger_ = seconds; }

  /// A new mesh on the renderer (which dropped its stand-in): this one's is built in the background if it is
  /// large (once the stand-in is enabled). faceMaterial: each face's material (the stand-in keeps the borders
  /// between them); empty for none.
  void meshChanged(const std::shared_ptr<const TriMesh>& mesh, std::vector<int> faceMaterial = {});
  /// Starts the build when it is due and gives the renderer the stand-in once it is built (cheap otherwise).
  void poll(render::Renderer& renderer);
  /// Something moves the view or what it shows.
  void noteMotion() { lastMotion_ = Clock::now(); }
  /// Whether the frame about to be drawn draws the stand-in (never with `exact`: a frame whose depth is read).
  bool choose(const render::Renderer& renderer, bool exact = false);
  /// Whether the mesh's frames are timed (for the choice): only while the stand-in is on and there is one.
  bool timesFrames(const render::Renderer& renderer) const { return enabled && renderer.hasStandIn(); }
  /// How long a frame of the mesh took (ms).
  void fullFrameTook(double ms) { fullFrameMs_ = ms; }

  bool building() const { return building_ || (pending_ != nullptr && enabled); }
  /// Why the last build gave no stand-in ("" when it did or none was built).
  const std::string& failure() const { return failure_; }
  bool drewStandIn() const { return drew_; }
  double fullFrameMs() const { return fullFrameMs_; }
  double buildSeconds() const { return buildSeconds_; }

private:
  using Clock = std::chrono::steady_clock;
  struct Result {
    StandIn standIn;
    Status status;
    double seconds = 0;
  };
  TaskWorker builder_{true}; // background priority: the UI and the solver go first
  std::uint64_t request_ = 0;
  std::shared_ptr<Result> result_;
  std::shared_ptr<const TriMesh> pending_; // a mesh whose build waits for the stand-in to be enabled
  std::vector<int> pendingLabels_;
  std::string failure_;
  bool building_ = false, drew_ = false;
  int minFaces_ = kStandInMinFaces, faces_ = kStandInFaces;
  double budgetMs_ = kFrameBudgetMs, fullFrameMs_ = 0, buildSeconds_ = 0, linger_ = kLinger;
  void start();
  Clock::time_point lastMotion_{};
};

} // namespace spin::app
