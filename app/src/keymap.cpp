#include "keymap.h"
#include "keys.h"

#include <imgui.h>
#include <string>

namespace spin::app {

namespace {

KeymapPreset current = KeymapPreset::SpinPaint;

/// What a preset binds besides the actions' own keys.
struct PresetBinding {
  const char* action;
  KeyChord chord;
};

const std::vector<PresetBinding>& presetBindings(KeymapPreset preset) {
  static const std::vector<PresetBinding> spinpaint; // the defaults alone
  static const std::vector<PresetBinding> blender = {
      {"brush.adjust_strength", {GLFW_KEY_F, false, true, "Shift+F"}},
  };
  return preset == KeymapPreset::Blender ? blender : spinpaint;
}

} // namespace

const char* keymapPresetName(KeymapPreset preset) {
  return preset == KeymapPreset::Blender ? "blender" : "spinpaint";
}

const char* keymapPresetLabel(KeymapPreset preset) {
  return preset == KeymapPreset::Blender ? "Blender" : "SpinPaint";
}

bool parseKeymapPreset(const std::string& name, KeymapPreset& out) {
  for (KeymapPreset p : {KeymapPreset::SpinPaint, KeymapPreset::Blender})
    if (name == keymapPresetName(p)) {
      out = p;
      return true;
    }
  return false;
}

void setKeymapPreset(KeymapPreset preset) {
  current = preset;
}

KeymapPreset keymapPreset() {
  return current;
}

std::vector<KeyBinding> keymap(const ActionTable& actions) {
  std::vector<KeyBinding> bindings;
  for (const std::string& id : actions.ids())
    for (const KeyChord& chord : actions.find(id)->keys) bindings.push_back({chord, id});
  for (const PresetBinding& b : presetBindings(current))
    if (actions.defined(b.action)) bindings.push_back({b.chord, b.action});
  return bindings;
}

std::optional<std::string> actionForKey(const ActionTable& actions, int key, int mods) {
  const bool ctrl = (mods & GLFW_MOD_CONTROL) != 0, shift = (mods & GLFW_MOD_SHIFT) != 0;
  // An exact match on Shift first (Ctrl+Shift+Z redoes, Blender's Shift+F), then with Ctrl the binding without
  // Shift, and without Ctrl any binding of the key (plain keys ignore Shift).
  const std::vector<KeyBinding> bindings = keymap(actions);
  for (const KeyBinding& b : bindings)
    if (b.chord.key == key && b.chord.ctrl == ctrl && b.chord.shift == shift) return b.action;
  for (const KeyBinding& b : bindings)
    if (b.chord.key == key && b.chord.ctrl == ctrl && (!ctrl || !b.chord.shift)) return b.action;
  return std::nullopt;
}

std::string shortcutOf(const ActionTable& actions, const std::string& id) {
  std::string keys;
  for (const KeyBinding& b : keymap(actions))
    if (b.action == id) keys += (keys.empty() ? "" : ", ") + std::string(b.chord.text);
  return keys;
}

const std::vector<HelpRow>& mouseHelp() {
  // The presets differ in the camera's buttons; the rest is shared.
  const auto withCommonRows = [](std::vector<HelpRow> rows) {
    rows.insert(rows.end(),
                {{"Ctrl / Shift + left drag", "brush: inverted (raise <-> lower) / smooth"},
                 {"Alt + left drag", "orbit with the brush on"},
                 {"Left drag on a boundary handle", "turn its target tangent (Shift: twist only, Ctrl: tilt only)"},
                 {"Wheel", "zoom"},
                 {"Double-click", "orbit about the surface point under the cursor"},
                 {"Drop files", "a mesh (OBJ, PLY, STL, OFF, glTF) or a session opens it, an image as ρ"}});
    return rows;
  };
  static const std::vector<HelpRow> spinpaint =
      withCommonRows({{"Left drag", "orbit (with the brush on: paint)"},
                      {"Middle drag, Shift + left drag", "pan (with the brush on: middle only)"}});
  static const std::vector<HelpRow> blender = withCommonRows({{"Middle drag", "orbit"},
                                                              {"Shift + middle drag, Shift + left drag", "pan"},
                                                              {"Ctrl + middle drag", "zoom (up: closer)"},
                                                              {"Left drag", "orbit (with the brush on: paint)"}});
  return current == KeymapPreset::Blender ? blender : spinpaint;
}

bool menuItem(const ActionTable& actions, const std::string& id) {
  const std::string shortcut = shortcutOf(actions, id);
  if (!ImGui::MenuItem(actions.label(id).c_str(), shortcut.empty() ? nullptr : shortcut.c_str(), false,
                       actions.enabled(id)))
    return false;
  return actions.run(id);
}

} // namespace spin::app
