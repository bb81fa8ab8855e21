#include "stand_in_display.h"

namespace spin::app {

StandInDisplay::StandInDisplay() = default;

void StandInDisplay::meshChanged(const std::shared_ptr<const TriMesh>& mesh, std::vector<int> faceMaterial) {
  builder_.cancelAll();
  request_ = 0;
  result_.reset();
  building_ = false;
  drew_ = false;
  fullFrameMs_ = 0;
  if (!mesh || minFaces_ <= 0 || mesh->nFaces() < minFaces_ || faces_ >= mesh->nFaces() || !mesh->solvable()) return;
  auto result = std::make_shared<Result>();
  result_ = result;
  building_ = true;
  const int faces = faces_;
  if (faceMaterial.size() != static_cast<size_t>(mesh->nFaces())) faceMaterial.clear();
  request_ = builder_.submit(
      [mesh, result, faces, labels = std::move(faceMaterial)](const CancelToken& cancel, TaskProgress& progress) {
        progress.set(0.0, "building the stand-in");
        const auto t0 = Clock::now();
        result->status = buildStandIn(*mesh, faces, result->standIn, cancel, labels.empty() ? nullptr : &labels);
        result->seconds = std::chrono::duration<double>(Clock::now() - t0).count();
        return result->status.ok() ? std::string() : result->status.message;
      });
}

void StandInDisplay::poll(render::Renderer& renderer) {
  if (!building_) return;
  const std::optional<TaskWorker::Finished> done = builder_.takeFinished();
  if (!done || done->generation != request_) return;
  building_ = false;
  const std::shared_ptr<Result> result = std::move(result_);
  if (!result || !result->status.ok()) return; // the mesh is drawn itself, as without a stand-in
  buildSeconds_ = result->seconds;
  renderer.setStandIn(std::make_shared<const StandIn>(std::move(result->standIn)));
}

bool StandInDisplay::choose(const render::Renderer& renderer) {
  const double since = std::chrono::duration<double>(Clock::now() - lastMotion_).count();
  drew_ = enabled && renderer.hasStandIn() && since < kLinger && fullFrameMs_ > budgetMs_;
  return drew_;
}

} // namespace spin::app
