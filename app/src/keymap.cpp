#include "keymap.h"

#include <imgui.h>
#include <string>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h> // the key codes only (the editor library does not link GLFW)

namespace spin::app {

namespace {

KeymapPreset current = KeymapPreset::SpinPaint;

std::vector<KeyBinding> commonBindings() {
  return {
      {GLFW_KEY_SPACE, false, false, Action::Solve, "Space", "solve"},
      {GLFW_KEY_ESCAPE, false, false, Action::CancelSolve, "Esc", "cancel the solve (or the radius drag)"},
      {GLFW_KEY_HOME, false, false, Action::FrameAll, "Home", "frame all"},
      {GLFW_KEY_KP_DECIMAL, false, false, Action::FrameAll, "Num .", "frame all"},
      {GLFW_KEY_5, false, false, Action::ToggleOrthographic, "5", "perspective / orthographic"},
      {GLFW_KEY_KP_5, false, false, Action::ToggleOrthographic, "Num 5", "perspective / orthographic"},
      {GLFW_KEY_KP_1, false, false, Action::ViewFront, "Num 1", "front view (from +Z)"},
      {GLFW_KEY_KP_1, true, false, Action::ViewBack, "Ctrl+Num 1", "back view (from -Z)"},
      {GLFW_KEY_KP_3, false, false, Action::ViewRight, "Num 3", "right view (from +X)"},
      {GLFW_KEY_KP_3, true, false, Action::ViewLeft, "Ctrl+Num 3", "left view (from -X)"},
      {GLFW_KEY_KP_7, false, false, Action::ViewTop, "Num 7", "top view (from +Y)"},
      {GLFW_KEY_KP_7, true, false, Action::ViewBottom, "Ctrl+Num 7", "bottom view (from -Y)"},
      {GLFW_KEY_W, false, false, Action::ToggleWireframe, "W", "wireframe"},
      {GLFW_KEY_TAB, false, false, Action::CycleSurface, "Tab", "original / deformed / side by side"},
      {GLFW_KEY_B, false, false, Action::ToggleBrush, "B", "brush on / off (left-drag paints rho)"},
      {GLFW_KEY_LEFT_BRACKET, false, false, Action::BrushSmaller, "[", "brush radius smaller"},
      {GLFW_KEY_RIGHT_BRACKET, false, false, Action::BrushLarger, "]", "brush radius larger"},
      {GLFW_KEY_F, false, false, Action::AdjustBrushRadius, "F",
       "brush radius follows the mouse; click sets it, Esc restores it"},
      {GLFW_KEY_H, false, false, Action::ToggleBoundaryHandles, "H",
       "boundary handles on / off (click the boundary to add one, drag it to turn the tangent there)"},
      {GLFW_KEY_DELETE, false, false, Action::DeleteBoundaryHandle, "Delete", "delete the selected boundary handle"},
      {GLFW_KEY_Z, true, false, Action::Undo, "Ctrl+Z", "undo the last edit"},
      {GLFW_KEY_Y, true, false, Action::Redo, "Ctrl+Y", "redo"},
      {GLFW_KEY_Z, true, true, Action::Redo, "Ctrl+Shift+Z", "redo"},
      {GLFW_KEY_O, true, false, Action::OpenMeshDialog, "Ctrl+O", "open a mesh or a session"},
      {GLFW_KEY_I, true, false, Action::OpenRhoDialog, "Ctrl+I", "open a ρ image"},
      {GLFW_KEY_S, true, false, Action::SaveSession, "Ctrl+S", "save the session"},
      {GLFW_KEY_S, true, true, Action::SaveSessionAs, "Ctrl+Shift+S", "save the session as ..."},
      {GLFW_KEY_E, true, false, Action::ExportDialog, "Ctrl+E", "export the deformed OBJ"},
      {GLFW_KEY_P, true, false, Action::ScreenshotDialog, "Ctrl+P", "screenshot"},
      {GLFW_KEY_F12, false, false, Action::ScreenshotDialog, "F12", "screenshot"},
      {GLFW_KEY_F1, false, false, Action::ToggleHelp, "F1", "this window"},
      {GLFW_KEY_Q, true, false, Action::Quit, "Ctrl+Q", "quit"},
  };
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

const std::vector<KeyBinding>& keymap() {
  static const std::vector<KeyBinding> spinpaint = commonBindings();
  static const std::vector<KeyBinding> blender = [] {
    std::vector<KeyBinding> t = commonBindings();
    t.push_back({GLFW_KEY_F, false, true, Action::AdjustBrushStrength, "Shift+F",
                 "brush strength follows the mouse; click sets it, Esc restores it"});
    return t;
  }();
  return current == KeymapPreset::Blender ? blender : spinpaint;
}

std::optional<Action> actionForKey(int key, int mods) {
  const bool ctrl = (mods & GLFW_MOD_CONTROL) != 0, shift = (mods & GLFW_MOD_SHIFT) != 0;
  // An exact match on Shift first (Ctrl+Shift+Z redoes, Blender's Shift+F), then with Ctrl the binding without
  // Shift, and without Ctrl any binding of the key (plain keys ignore Shift).
  for (const KeyBinding& b : keymap())
    if (b.key == key && b.ctrl == ctrl && b.shift == shift) return b.action;
  for (const KeyBinding& b : keymap())
    if (b.key == key && b.ctrl == ctrl && (!ctrl || !b.shift)) return b.action;
  return std::nullopt;
}

std::string shortcutOf(Action action) {
  std::string keys;
  for (const KeyBinding& b : keymap())
    if (b.action == action) keys += (keys.empty() ? "" : ", ") + std::string(b.keys);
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

bool menuItem(const ActionTable& actions, Action action) {
  const std::string shortcut = shortcutOf(action);
  if (!ImGui::MenuItem(actions.label(action).c_str(), shortcut.empty() ? nullptr : shortcut.c_str(), false,
                       actions.enabled(action)))
    return false;
  return actions.run(action);
}

} // namespace spin::app
