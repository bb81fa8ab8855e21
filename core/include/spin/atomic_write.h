#pragma once
// Writing files so that a failure never leaves a partial output: everything is written to a temporary file in
// the destination's folder and renamed into place only when complete.

#include "spin/status.h"

#include <functional>
#include <string>

namespace spin {

/// Calls write(temporaryPath); on success renames the temporary file to `path`, on failure removes it.
/// @return IoError naming `path` when writing or renaming fails.
Status writeAtomically(const std::string& path, const std::function<bool(const std::string& temporaryPath)>& write);

/// writeAtomically for a text file.
Status writeTextAtomically(const std::string& path, const std::string& text);

} // namespace spin
