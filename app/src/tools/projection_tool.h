#pragma once
// Projection of an arbitrary deformation onto a nearby spin transformation (paper Sec. 7.2, Figures 4, 14, 21,
// 22): a target mesh with the same vertices and faces, shown as a ghost over the surface or beside it; the
// projection on the solver thread (the similarities fitted per face, the rho that explains them, the solve);
// then a blend T in [0, 1] between the spin transformation (0) and the least-squares surface of the similarities
// (1) that moves live (a reconstruction per value, no factorisation). Apply sets rho to the fitted one
// (undoable), so painting goes on from the projection.

#include "../tool.h"

#include <memory>

namespace spin::app {

class ProjectionTool : public Tool {
public:
  explicit ProjectionTool(EditorParts parts);
  const char* id() const override { return "projection"; }
  const char* title() const override { return "Projection"; }
  void drawPanel() override;
  void drawMenuItems(const char* menu) override;
  void decorate(render::DrawOptions& options) const override;
  void addScriptCommands(ScriptTable& table) override;
  void update() override;
  void meshChanged() override;
  bool busy() const override { return waiting_ != 0; }

  /// Reads the target; a mesh whose vertices or faces differ is refused with a message naming both.
  Status loadTarget(const std::string& path);
  /// Projects onto the target (on the solver thread), showing the blend's surface when done.
  Status project(double blend);
  /// A new blend for the last projection: one reconstruction.
  void setBlend(double blend, bool live = true);
  /// Sets rho to the fitted rho (gain 1), an undoable edit, and solves.
  Status applyRho();
  bool hasTarget() const { return parts_.document.target != nullptr; }
  bool projected() const { return fit_ != nullptr; }
  double targetQMean() const { return targetQMean_; }
  /// rms distance of the shown surface to the target / the target's radius (after a projection).
  double distance() const { return distance_; }
  double resultQMean() const { return resultQMean_; }

private:
  enum class Ghost { Off, Over, Beside };
  void openTargetDialog();

  std::string path_;
  double targetQMean_ = 1, targetQMax_ = 1;
  std::shared_ptr<const ProjectionFit> fit_;
  std::uint64_t waiting_ = 0;    // generation of the projection or blend in flight
  std::uint64_t projection_ = 0; // of the projection whose fit is shown
  double blend_ = 0;
  double distance_ = 0, resultQMean_ = 1;
  Ghost ghost_ = Ghost::Over;
  std::uint64_t seenDeformed_ = 0;
};

} // namespace spin::app
