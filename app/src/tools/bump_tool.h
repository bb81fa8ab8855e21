#pragma once
// Conformal bumps (paper Sec. 7.1, Figure 20): a displacement image through the UVs, g = amplitude x gray per
// vertex, turned into the rho of the same bump made conformally (the core's (1/2) L g / M per face), previewed
// live while the amplitude moves and applied as one undoable edit, added to the painted rho or replacing it
// (inside the mask when there is one).

#include "../tool.h"

#include "spin/io/image.h"

namespace spin::app {

class BumpTool : public Tool {
public:
  explicit BumpTool(EditorParts parts);
  const char* id() const override { return "bump"; }
  const char* title() const override { return "Bumps (conformal)"; }
  void drawPanel() override;
  void drawMenuItems(const char* menu) override;
  void addScriptCommands(ScriptTable& table) override;
  void meshChanged() override;
  bool cancelInteraction() override;

  /// Reads a grayscale displacement image (any stb_image format) and its rho per unit amplitude.
  Status loadImage(const std::string& path);
  /// Shows rho with the bump (opening a preview). `add`: painted rho + bump; else the bump alone.
  void preview(double amplitude, bool add, bool live);
  void apply();
  void cancel();
  bool previewing() const { return parts_.document.previewOpen(this); }
  bool hasImage() const { return unitRho_.size() > 0; }
  void openImageDialog();

private:
  std::string path_;
  GrayImage image_;
  Eigen::VectorXd unitRho_; // #F: the bump's rho for amplitude 1 (rho is linear in g)
  double amplitude_ = 0;    // mesh length units
  bool add_ = true;
  bool live_ = false;
};

} // namespace spin::app
