#pragma once
// The solver's settings (variant, placement, tolerance, iteration cap, auto-solve), Solve and Cancel, the running
// solve's progress and the last solve's numbers.

#include "../tool.h"

namespace spin::app {

/// The tolerances the Solver panel, scripts and sessions accept (the eigen solve's relative residual).
inline constexpr double kMinTolerance = 1e-14, kMaxTolerance = 1e-2;

class SolverPanel : public Tool {
public:
  explicit SolverPanel(EditorParts parts);
  const char* id() const override { return "solver"; }
  const char* title() const override { return "Solver"; }
  bool openByDefault() const override { return true; }
  void drawPanel() override;
  void addScriptCommands(ScriptTable& table) override;
  void saveSession(nlohmann::json& section) const override;
  SessionRestore restoreSession(SessionIn& in) override;
};

} // namespace spin::app
