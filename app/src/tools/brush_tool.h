#pragma once
// The brush: with the brush on, the left button paints rho on the surface under the cursor (original or deformed
// view), dabs spaced along the stroke, Ctrl inverting raise/lower and Shift smoothing for a stroke; F sets the
// radius with the mouse; the ring on the surface shows where the next dab lands. A stroke is one undoable edit:
// live previews while it lasts, the converged solve on release.
//
// Sizes are the model's: the tool keeps its settings relative to the mesh's bounding radius R (Document's
// info.radius) — the radius as a fraction of R, the raise/lower strength and the set value as rho x R
// (dimensionless) — so a stroke means the same on a model of any size, and settings carried to another mesh keep
// their meaning. absolute() gives the core's Brush in the mesh's units.

#include "../tool.h"

#include "spin/editing/brush.h"

#include <optional>

namespace spin::app {

class BrushTool : public Tool {
public:
  explicit BrushTool(EditorParts parts);

  const char* id() const override { return "brush"; }

  const char* title() const override { return "Brush (paint ρ)"; }
  bool openByDefault() const override { return true; }
  void drawPanel() override;
  bool handleSceneInput(const SceneInput& input) override;
  bool cancelInteraction() override;
  void decorate(render::DrawOptions& options) const override;
  void drawSceneOverlay() override;
  void addScriptCommands(ScriptTable& table) override;
  void meshChanged() override;
  void saveSession(nlohmann::json& section) const override;
  SessionRestore restoreSession(SessionIn& in) override;

  bool& enabled() { return enabled_; }
  /// The settings in relative units: radius x R, strength (raise/lower) and value as rho x R; the other modes'
  /// strength is a fraction either way.
  Brush& brush() { return brush_; }
  /// The brush in the mesh's units (what the core paints with).
  Brush absolute() const;
  /// The mesh's bounding radius R (1 with no mesh).
  double modelRadius() const;
  double maxStrength() const; // the strength slider's end for the current mode
  /// One dab at window coordinates (the surface under them): updates rho and sends a live preview.
  /// @return false when nothing was hit. Needs a drawn scene.
  bool paintAt(float windowX, float windowY);
  /// A dab at a point on (or near) the original surface (a scripted stroke in surface coordinates).
  bool paintAtSurface(const Eigen::Vector3d& point);
  /// Ends a stroke: the full, converged solve.
  void endStroke();
  bool stroking() const { return stroking_; }
  /// A scripted stroke along the points of a[first...] (3 numbers each on the surface, 2 on screen), one sample
  /// per frame; `mode` overrides the brush's (the mask commands). @return true when finished
  bool scriptStroke(const ScriptArgs& a, std::size_t first, bool surface, std::optional<BrushMode> mode,
                    ScriptContext& ctx);
  /// The closest point of the original surface to p (scripted strokes are snapped with it).
  std::optional<Eigen::Vector3d> snapToSurface(const Eigen::Vector3d& p) const;

private:
  Brush strokeBrush() const; // the brush with the modifier keys applied
  bool strokeTo(const Eigen::Vector3d& point, int seedFace);

  bool enabled_ = false;
  Brush brush_;
  bool stroking_ = false;
  Brush stroke_; // the brush of the stroke in progress (modifiers applied at its start)
  StrokeSpacer spacer_;
  std::optional<Eigen::Vector3d> hover_;  // the original-surface point under the cursor (brush on)
  std::optional<BrushMode> modeOverride_; // of a scripted stroke
  bool adjustingRadius_ = false;          // F: radius follows the mouse
  bool adjustingStrength_ = false;        // Blender's Shift+F: the strength follows the mouse
  float adjustStartX_ = 0;
  double adjustStartRadius_ = 0, adjustStartStrength_ = 0;
  std::uint64_t warnedVersion_ = 0; // the mesh the "waits for a repair" warning was given for
};

} // namespace spin::app
