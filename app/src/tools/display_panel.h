#pragma once
// How the scene is drawn: the view (texture, checker, grid, rho, quasi-conformal error, shading), which surface
// (original, deformed, side by side), wireframe, projection, UV scale, framing; the camera in scripts.

#include "../tool.h"

namespace spin::app {

class DisplayPanel : public Tool {
public:
  explicit DisplayPanel(EditorParts parts);
  const char* id() const override { return "display"; }
  const char* title() const override { return "Display"; }
  bool openByDefault() const override { return true; }
  void drawPanel() override;
  void addScriptCommands(ScriptTable& table) override;
  void saveSession(nlohmann::json& section) const override;
  SessionRestore restoreSession(SessionIn& in) override;
};

/// The views in menu order, with their labels.
extern const char* const kViewLabels[7];
extern const render::View kViews[7];

} // namespace spin::app
