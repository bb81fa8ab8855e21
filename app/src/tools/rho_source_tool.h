#pragma once
// Where rho comes from: a grayscale image through the UVs (SpinXForm's mapping) and its scale, a per-face file,
// the global gain, and Reset. The image in use is watched and reloaded when it changes on disk. Every change
// is one undoable edit.

#include "../tool.h"

namespace spin::app {

class RhoSourceTool : public Tool {
public:
  explicit RhoSourceTool(EditorParts parts);

  const char* id() const override { return "rho"; }

  const char* title() const override { return "ρ source"; }
  bool openByDefault() const override { return true; }
  void drawPanel() override;
  void addScriptCommands(ScriptTable& table) override;
  void update() override;
  SessionRestore restoreSession(SessionIn& in) override;
  void drawMenuItems(const char* menu) override;
  void meshChanged() override;

  /// Loads a grayscale rho image (any stb_image format); rho = (2 g - 1) * scale at the corners' UVs.
  /// On failure the previous rho stays. `edit`: an undoable edit that marks the document changed and solves
  /// (auto-solve); false for the image that comes with an open (the command line's --rho-image, the demo),
  /// which is part of what was opened.
  Status loadImage(const std::string& path, double scale, bool edit = true);
  /// Recomputes rho from the loaded image with another scale.
  Status setScale(double scale);
  /// Forgets the rho image and the paint: rho = 0 (undoable).
  void reset();
  /// The solver, the rho view and the exported rho see gain * the painted rho (undoable).
  Status setGain(double gain);
  /// Reads rho from a per-face text file (one value per face); an undoable edit. On failure rho stays.
  Status importFile(const std::string& path);
  /// Writes gain * rho, one value per face (%.17g), atomically.
  Status exportFile(const std::string& path);
  /// Writes gain * rho as a grayscale PNG through the UVs (gray g = (rho / scale + 1) / 2), 8 or 16 bits, the
  /// size of the loaded rho image or 1024 x 1024.
  Status exportImage(const std::string& path, int bits = 16);

  void openImageDialog();
  void openImportDialog();
  void openExportFileDialog();
  void openExportImageDialog();

private:
  std::string pathField_;
  double gainDragStart_ = 1.0;
  int imageBits_ = 16;
  std::chrono::steady_clock::time_point watchedAt_{};
};

} // namespace spin::app
