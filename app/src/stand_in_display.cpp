#include "stand_in_display.h"

namespace spin::app {

StandInDisplay::StandInDisplay() = default;

void StandInDisplay::meshChanged(const std::shared_ptr<const TriMesh>& mesh, std::vector<int> faceMaterial) {
  builder_.cancelAll();
  request_ = 0;
  result_.reset();
  pending_.reset();
  pendingLabels_.clear();
  failure_.clear();
  building_ = false;
  drew_ = false;
  fullFrameMs_ = 0;
  if (!mesh || minFaces_ <= 0 || mesh->nFaces() < minFaces_ || faces_ >= mesh->nFaces() || !mesh->solvable()) return;
  if (faceMaterial.size() != static_cast<size_t>(mesh->nFaces())) faceMaterial.clear();
  pending_ = mesh;
  pendingLabels_ = std::move(faceMaterial);
  if (enabled) start();
}

void StandInDisplay::start() {
  auto result = std::make_shared<Result>();
  result_ = result;
  building_ = true;
  const int faces = faces_;
  request_ = builder_.submit([mesh = std::move(pending_), result, faces,
                              labels = std::move(pendingLabels_)](const CancelToken& cancel, TaskProgress& progress) {
    progress.set(0.0, "building the stand-in");
    const auto t0 = Clock::now();
    result->status = buildStandIn(*mesh, faces, result->standIn, cancel, labels.empty() ? nullptr : &labels);
    result->seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    return result->status.ok() ? std::string() : result->status.message;
  });
  pending_.reset();
  pendingLabels_.clear();
}

void StandInDisplay::poll(render::Renderer& renderer) {
  if (pending_ && enabled) start(); // switched on after the mesh came
  if (!building_) return;
  const std::optional<TaskWorker::Finished> done = builder_.takeFinished();
  if (!done || done->generation != request_) return;
  building_ = false;
  const std::shared_ptr<Result> result = std::move(result_);
  // A build that failed (or threw: the worker's error) leaves the mesh drawn itself, as without a stand-in.
  if (!done->error.empty() || !result || !result->status.ok()) {
    failure_ = !done->error.empty() ? done->error : result ? result->status.message : "no result";
    return;
  }
  buildSeconds_ = result->seconds;
  renderer.setStandIn(std::make_shared<const StandIn>(std::move(result->standIn)));
}

bool StandInDisplay::choose(const render::Renderer& renderer, bool exact) {
  const double since = std::chrono::duration<double>(Clock::now() - lastMotion_).count();
  drew_ = !exact && enabled && renderer.hasStandIn() && since < linger_ && fullFrameMs_ > budgetMs_;
  return drew_;
}

} // namespace spin::app
