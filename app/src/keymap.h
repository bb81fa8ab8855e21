#pragma once
// The one table of keyboard shortcuts: the key handler looks keys up here, and the Help window and the menus
// show the same table. Keys are GLFW key codes (the platform layer passes them through). Two presets: SpinPaint's
// own, and Blender's habits (its mouse navigation in viewport.cpp, Shift+F for the brush strength); the numpad
// views are in both.

#include "actions.h"

#include <optional>
#include <string>
#include <vector>

namespace spin::app {

struct KeyBinding {
  int key = 0;        // GLFW_KEY_*
  bool ctrl = false;  // Ctrl held
  bool shift = false; // Shift held (with Ctrl; plain keys ignore Shift)
  Action action{};
  const char* keys; // as shown: "Ctrl+Shift+S"
  const char* what; // for Help: "save the session as ..."
};

enum class KeymapPreset { SpinPaint, Blender };
const char* keymapPresetName(KeymapPreset preset);  // "spinpaint", "blender"
const char* keymapPresetLabel(KeymapPreset preset); // "SpinPaint", "Blender"
bool parseKeymapPreset(const std::string& name, KeymapPreset& out);
/// The preset the key handler, the view's mouse and the Help window follow (the preferences set it).
void setKeymapPreset(KeymapPreset preset);
KeymapPreset keymapPreset();

/// The bindings of the current preset.
const std::vector<KeyBinding>& keymap();
/// The action of a key press (GLFW key and modifier bits), if the key is bound: a binding with the same Ctrl and
/// Shift first, then (without Ctrl) one that ignores Shift.
std::optional<Action> actionForKey(int key, int mods);
/// The keys of an action's bindings, joined ("Ctrl+Y, Ctrl+Shift+Z"); "" when unbound.
std::string shortcutOf(Action action);
/// An ImGui menu item for an action of `actions` (its label, its shortcut from the keymap, greyed out when not
/// enabled); runs it when clicked. @return whether it ran
bool menuItem(const ActionTable& actions, Action action);

/// Mouse and drop rows of the Help window for the current preset: {keys, what}.
struct HelpRow {
  const char* keys;
  const char* what;
};
const std::vector<HelpRow>& mouseHelp();

} // namespace spin::app
