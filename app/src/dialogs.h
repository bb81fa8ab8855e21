#pragma once
// One file dialog at a time, for whoever asks: the caller gives what to do with the chosen file (and, if it
// likes, widgets drawn above the buttons), so no list of purposes has to know every caller.

#include "file_dialog.h"

#include <functional>
#include <string>
#include <vector>

namespace spin::app {

class Dialogs {
public:
  using Chosen = std::function<void(const std::string& path)>;

  /// Shows the dialog unless one is open already (then false). `startPath` as FileDialog::open.
  bool open(const std::string& title, FileDialogMode mode, std::vector<std::string> extensions,
            const std::string& startPath, Chosen chosen, std::function<void()> extraWidgets = nullptr);
  bool isOpen() const { return dialog_.isOpen(); }
  /// Draws the open dialog; runs its `chosen` once a file is chosen.
  void draw();
  FileDialog& dialog() { return dialog_; }
  /// The folder of the last file chosen in any dialog ("" before the first): every dialog starts there.
  const std::string& lastFolder() const { return lastFolder_; }
  /// Notes a chosen file's folder as the one the next dialog starts in (draw() does it for every choice).
  void remember(const std::string& chosenPath);

private:
  /// Where a dialog starts: the last folder used, else `startPath` (for a save, somewhere writable).
  std::string startFor(FileDialogMode mode, const std::string& startPath) const;
  FileDialog dialog_;
  Chosen chosen_;
  std::string lastFolder_;
};

/// File name extensions the editor opens.
extern const std::vector<std::string> kMeshExtensions;   // the mesh formats read (docs/formats.md)
extern const std::vector<std::string> kOpenExtensions;   // those and sessions
extern const std::vector<std::string> kExportExtensions; // the mesh formats written: .obj, .ply, .glb
/// Whether a path is named as a mesh file the editor reads (drop).
bool isMeshPath(const std::string& path);
extern const std::vector<std::string> kImageExtensions; // what stb_image reads
bool isImagePath(const std::string& path);

} // namespace spin::app
