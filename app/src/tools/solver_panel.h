#pragma once
// The solver's settings (variant, placement, tolerance, iteration cap, auto-solve), Solve and Cancel, the running
// solve's progress and the last solve's numbers.

#include "../tool.h"

namespace spin::app {

class SolverPanel : public Tool {
public:
  explicit SolverPanel(EditorParts parts);
  const char* title() const override { return "Solver"; }
  bool openByDefault() const override { return true; }
  void drawPanel() override;
  void addScriptCommands(ScriptTable& table) override;
  void saveSession(SessionData& session) const override;
  void restoreSession(const SessionData& session) override;
};

} // namespace spin::app
