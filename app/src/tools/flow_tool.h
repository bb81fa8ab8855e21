#pragma once
// The conformal Willmore flow (paper Sec. 7.3, Figures 16 top and 17): on a disk its closed form is
// rho(t) = -t H with H the initial mean curvature, and rho = -H (t = 1) removes all mean curvature in one step
// (a minimal surface). Started from a painted rho0 the flow here is rho(t) = (1 - t) rho0 - t H: the mean
// curvature half-density H + rho of the current surface shrinks linearly to 0 at t = 1. Each step is one solve
// and one undoable edit; Play steps after each solve without blocking the window; the Willmore energy of every
// step is plotted, and the steps can be exported as numbered OBJs.

#include "../tool.h"

#include <vector>

namespace spin::app {

class FlowTool : public Tool {
public:
  explicit FlowTool(EditorParts parts);
  const char* id() const override { return "flow"; }
  const char* title() const override { return "Willmore flow"; }
  void drawPanel() override;
  void addScriptCommands(ScriptTable& table) override;
  void update() override;
  void meshChanged() override;
  bool busy() const override { return waiting_ != 0 || playing_; }
  bool cancelInteraction() override;

  /// One step of size dt (the first starts the flow from the current rho).
  void step();
  void play() { playing_ = true, step(); }
  void pause() { playing_ = false; }
  /// Ends the flow (the next step starts a new one from the rho then).
  void stop();
  /// rho = -H: all mean curvature removed in one solve (one undoable edit).
  void minimalSurface();
  /// Writes every step's surface as PREFIX_001.obj, PREFIX_002.obj, ... (atomically each).
  Status exportSequence(const std::string& prefix);

  double dt = 0.1;
  double time() const { return t_; }
  const std::vector<double>& energies() const { return energies_; }
  /// The Willmore energy of the surface shown now (the deformed one when solved).
  double currentEnergy() const;

private:
  void begin();
  void submit(const Eigen::VectorXd& rho);
  const Eigen::VectorXd& meanCurvature();

  Eigen::VectorXd H_;    // #F mean curvature of the original surface (per face, 0 on boundary-only faces)
  Eigen::VectorXd rho0_; // what the solver saw when the flow started
  bool flowing_ = false, playing_ = false;
  double t_ = 0;
  std::uint64_t waiting_ = 0;
  std::vector<double> energies_;           // at t = 0, dt, 2 dt, ...
  std::vector<Eigen::MatrixX3d> surfaces_; // of the steps (t = dt, 2 dt, ...), bounded in memory
  std::string exportPrefix_;
};

} // namespace spin::app
