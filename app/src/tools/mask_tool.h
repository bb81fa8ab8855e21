#pragma once
// The mask (as in Blender's mesh filters): a per-face weight in [0, 1] where filters and Reset act, blended by
// it. The brush paints it (mode "mask", Ctrl removes, with the brush's soft falloff); here it is filled, cleared
// and inverted, each an undoable edit. It is drawn as a blue tint in every view and saved in sessions.

#include "../tool.h"

namespace spin::app {

class BrushTool;

class MaskTool : public Tool {
public:
  MaskTool(EditorParts parts, BrushTool& brush);
  const char* id() const override { return "mask"; }
  const char* title() const override { return "Mask"; }
  void drawPanel() override;
  /// The blue tint of the masked faces (the viewport gives the renderer the mask as the tint's weights).
  void decorate(render::DrawOptions& options) const override;
  void addScriptCommands(ScriptTable& table) override;

  void clear();  // no mask: everything is acted on
  void fill();   // the whole surface masked (1 everywhere)
  void invert(); // m -> 1 - m (no mask counts as 1 everywhere)
  /// A given mask (#F in [0, 1]; values are clamped), one undoable edit.
  void set(const Eigen::VectorXd& mask);
  /// Faces with a mask weight above 0.
  int maskedFaces() const;

private:
  BrushTool& brush_;
  bool show_ = true; // the tint
};

} // namespace spin::app
