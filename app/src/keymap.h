#pragma once
// The keyboard shortcuts: the key handler looks keys up here, and the Help window and the menus show the same
// table. Actions declare their default keys (actions.h); a preset binds more keys to action ids on top of them.
// Two presets: SpinPaint's own (the defaults), and Blender's habits (its mouse navigation in viewport.cpp, Shift+F
// for the brush strength); the numpad views are in both.

#include "actions.h"

#include <optional>
#include <string>
#include <vector>

namespace spin::app {

struct KeyBinding {
  KeyChord chord;
  std::string action; // the action's id
};

enum class KeymapPreset { SpinPaint, Blender };
const char* keymapPresetName(KeymapPreset preset);  // "spinpaint", "blender"
const char* keymapPresetLabel(KeymapPreset preset); // "SpinPaint", "Blender"
bool parseKeymapPreset(const std::string& name, KeymapPreset& out);
/// The preset the key handler, the view's mouse and the Help window follow (the preferences set it).
void setKeymapPreset(KeymapPreset preset);
KeymapPreset keymapPreset();

/// The bindings of the current preset for the actions of `actions`: every action's default keys in the order
/// the actions were declared, then the preset's own bindings (of actions that are declared).
std::vector<KeyBinding> keymap(const ActionTable& actions);
/// The action of a key press (GLFW key and modifier bits), if the key is bound: a binding with the same Ctrl and
/// Shift first, then (without Ctrl) one that ignores Shift.
std::optional<std::string> actionForKey(const ActionTable& actions, int key, int mods);
/// The keys of an action's bindings, joined ("Ctrl+Y, Ctrl+Shift+Z"); "" when unbound.
std::string shortcutOf(const ActionTable& actions, const std::string& id);
/// An ImGui menu item for an action of `actions` (its label, its shortcut from the keymap, greyed out when not
/// enabled); runs it when clicked. @return whether it ran
bool menuItem(const ActionTable& actions, const std::string& id);

/// Mouse and drop rows of the Help window for the current preset: {keys, what}.
struct HelpRow {
  const char* keys;
  const char* what;
};
const std::vector<HelpRow>& mouseHelp();

} // namespace spin::app
