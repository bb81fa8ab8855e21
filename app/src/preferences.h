#pragma once
// The editor's preferences: what a user sets once and keeps across sessions of any mesh (today the keymap
// preset), in a small JSON file in the configuration folder, read at start and written when changed.

#include "keymap.h"

#include "spin/base/status.h"

#include <string>

namespace spin::app {

struct Preferences {
  KeymapPreset keymap = KeymapPreset::SpinPaint;

  bool operator==(const Preferences& o) const { return keymap == o.keymap; }
};

/// Reads the preferences; a missing file gives the defaults (success). A file that is not a regular file, is
/// over 64 KB, is not JSON or names an unknown preset is an error saying which, and `out` keeps the defaults.
Status loadPreferences(const std::string& path, Preferences& out);
/// Writes them atomically (a temporary file, then a rename).
Status savePreferences(const std::string& path, const Preferences& preferences);

} // namespace spin::app
