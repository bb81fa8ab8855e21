#pragma once
// Writing files so that a failure never leaves a partial output: everything is written to a temporary file in
// the destination's folder and renamed into place only when complete.

#include "spin/base/status.h"

#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace spin {

/// Calls write(temporaryPath) (PATH.tmp-spinpaint-PID-N, unique per writer); on success syncs it to disk,
/// renames it to `path` and syncs the folder; on failure removes it and `path` stays as it was. Temporary files
/// of earlier writers of `path` whose process is gone are removed first. Inside an OutputGroup the rename waits
/// for the group's commit(). A file replaced keeps its permission bits (and its owner and group where this process
/// may set them); a file no one may write (no write bit) or this user may not is not replaced (IoError). The
/// rename gives the name a new file: a hard link to the old one keeps the old contents, and a symbolic link at
/// `path` is replaced by the file.
/// @return IoError naming `path` when writing or renaming fails (or its folder when that does not exist).
Status writeAtomically(const std::string& path, const std::function<bool(const std::string& temporaryPath)>& write);

/// Files written together (an OBJ with its MTL and textures, a flow's steps, validate's tables): while a group is
/// alive on this thread, writeAtomically, and every writer built on it, writes and syncs each file under its
/// temporary name but leaves the rename to commit(), which renames them all into place in the order written. A
/// group destroyed without commit() removes its temporary files, so a command that fails part-way leaves every
/// target as it was. A group made while another is alive on the thread joins the outer one (its commit() does
/// nothing; the outer one's decides). Only a rename can fail in commit() (the data is on disk by then); the files
/// renamed before it stay.
class OutputGroup {
public:
  OutputGroup();
  ~OutputGroup();
  OutputGroup(const OutputGroup&) = delete;
  OutputGroup& operator=(const OutputGroup&) = delete;
  /// @return IoError naming the file whose rename failed
  Status commit();
  /// Called by writeAtomically: whether a group is collecting this thread's writes, and adds one.
  static bool collecting();
  static void stage(std::string temporaryPath, std::string path);

private:
  std::vector<std::pair<std::string, std::string>> staged_; // temporary -> target
  OutputGroup* outer_ = nullptr;
  bool done_ = false;
};

/// "" when `path` can be written as far as its folder goes, else IoError naming `path` and saying why: its folder
/// does not exist or is not a folder, or a folder has the file's name. writeAtomically checks it first.
Status checkOutputPath(const std::string& path);

/// Bytes written with every write checked (a full disk is an error naming its cause), synced, renamed into
/// place and the folder synced.
Status writeBytesAtomically(const std::string& path, const std::string& bytes);

/// writeBytesAtomically for a text file.
Status writeTextAtomically(const std::string& path, const std::string& text);

} // namespace spin
