#pragma once
// Files for the editor: an ImGui file browser (open and save), the recent-files list, and small path helpers.
// The browser's state and its directory listing work without ImGui, so they can be tested headless; only
// FileDialog::draw() issues ImGui calls.

#include "spin/base/status.h"

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace spin::app {

// === Paths

/// The folder for SpinPaint's settings: $XDG_CONFIG_HOME/spinpaint, else ~/.config/spinpaint ("" without $HOME).
std::string configDirectory();
/// Lower-case extension with its dot (".obj"), "" when the name has none.
std::string lowerExtension(const std::string& path);
/// The last path component ("sphere.obj" of "/a/b/sphere.obj").
std::string fileName(const std::string& path);
/// Writes `text` to `path` through a temporary file in the same folder and a rename (never a partial file).
Status writeTextAtomically(const std::string& path, const std::string& text);

// === Recent files

/// The last files opened, newest first, at most kMaxRecent, kept in one text file (one absolute path a line).
class RecentFiles {
public:
  static constexpr int kMaxRecent = 8;

  /// `storePath` "" keeps the list in memory only.
  explicit RecentFiles(std::string storePath);

  /// Reads the store (a missing file is an empty list, not an error).
  Status load();
  /// Moves `path` (made absolute) to the front, drops the oldest beyond kMaxRecent, saves.
  Status add(const std::string& path);
  /// Forgets `path` and saves.
  Status remove(const std::string& path);
  /// Forgets everything and saves.
  Status clear();

  const std::vector<std::string>& paths() const { return paths_; }
  const std::string& storePath() const { return storePath_; }

private:
  Status save() const;

  std::string storePath_;
  std::vector<std::string> paths_;
};

// === Directory listing

struct DirEntry {
  std::string name; // file or folder name, no path
  bool isDirectory = false;
  std::uintmax_t size = 0; // bytes, files only
};

/// Folders first, then files, each sorted by name (case-insensitive). Files are kept only when their extension
/// is in `extensions` (lower case with the dot, e.g. ".obj"; empty = every file). Hidden entries (a leading '.')
/// only with `showHidden`.
Status listDirectory(const std::string& directory, const std::vector<std::string>& extensions, bool showHidden,
                     std::vector<DirEntry>& out);

// === The browser

enum class FileDialogMode { Open, Save };

class FileDialog {
public:
  /// Shows the dialog from the next draw() on. `startPath` may be a folder or a file (its folder is used, and in
  /// Save mode its name is proposed); "" = the current working directory.
  void open(const std::string& title, FileDialogMode mode, std::vector<std::string> extensions,
            const std::string& startPath);
  void close() { open_ = false; }
  bool isOpen() const { return open_; }

  /// Widgets drawn above the buttons (e.g. a screenshot's "transparent background" checkbox).
  void setExtraWidgets(std::function<void()> widgets) { extra_ = std::move(widgets); }

  /// Draws the dialog (a modal) while it is open. @return true once, when the user chose a file: then path().
  bool draw();
  /// The chosen file (absolute).
  const std::string& path() const { return chosen_; }

  // === State changes without ImGui (what the widgets call)

  /// Lists `directory` (made absolute); on failure keeps the current folder and sets error().
  bool changeDirectory(const std::string& directory);
  bool goToParent();
  /// Interprets what the user typed in the path field: a folder navigates, a file (Open) or a name (Save)
  /// chooses. Relative paths are taken from the current folder. @return true when a file was chosen.
  bool submitPath(const std::string& typed);
  /// Chooses the selected or typed file name in the current folder. @return true when a file was chosen.
  bool accept();

  const std::string& directory() const { return directory_; }
  const std::vector<DirEntry>& entries() const { return entries_; }
  const std::string& error() const { return error_; }
  std::string& fileNameField() { return name_; }

private:
  bool choose(const std::string& fullPath);
  bool matchesFilter(const std::string& name) const;

  bool open_ = false;
  bool justOpened_ = false;
  bool confirmOverwrite_ = false;
  std::string title_;
  FileDialogMode mode_ = FileDialogMode::Open;
  std::vector<std::string> extensions_;
  std::string directory_;
  std::string pathField_; // the editable folder path shown at the top
  std::string name_;      // the file name field
  std::vector<DirEntry> entries_;
  bool showHidden_ = false;
  bool allFiles_ = false; // ignore the extension filter
  std::string error_;
  std::string chosen_;
  std::function<void()> extra_;
};

} // namespace spin::app
