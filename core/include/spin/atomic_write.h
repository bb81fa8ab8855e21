#pragma once
// Writing files so that a failure never leaves a partial output: everything is written to a temporary file in
// the destination's folder and renamed into place only when complete.

#include "spin/status.h"

#include <functional>
#include <string>

namespace spin {

/// Calls write(temporaryPath) (PATH.tmp-spinpaint-PID-N, unique per writer); on success syncs it to disk,
/// renames it to `path` and syncs the folder; on failure removes it and `path` stays as it was. Temporary files
/// of earlier writers of `path` whose process is gone are removed first.
/// @return IoError naming `path` when writing or renaming fails.
Status writeAtomically(const std::string& path, const std::function<bool(const std::string& temporaryPath)>& write);

/// Bytes written with every write checked (a full disk is an error naming its cause), synced, renamed into
/// place and the folder synced.
Status writeBytesAtomically(const std::string& path, const std::string& bytes);

/// writeBytesAtomically for a text file.
Status writeTextAtomically(const std::string& path, const std::string& text);

} // namespace spin
