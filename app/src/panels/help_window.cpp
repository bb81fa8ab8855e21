#include "panels.h"

#include "../keymap.h"
#include "../ui_widgets.h"

#include <algorithm>
#include <set>
#include <string>
#include <vector>

namespace spin::app {

void drawHelpWindow(const ActionTable& actions, bool& open) {
  ImGui::SetNextWindowSize(ImVec2(ImGui::GetFontSize() * 42.0f, 0), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowPos(ImGui::GetMainViewport()->GetCenter(), ImGuiCond_FirstUseEver, ImVec2(0.5f, 0.5f));
  // Never taller than the window: the table scrolls instead of running off the screen.
  const ImGuiViewport* viewport = ImGui::GetMainViewport();
  ImGui::SetNextWindowSizeConstraints(ImVec2(0, 0), ImVec2(viewport->WorkSize.x * 0.95f, viewport->WorkSize.y * 0.85f));
  if (ImGui::Begin("Keys and mouse", &open, ImGuiWindowFlags_NoSavedSettings)) {
    if (ImGui::IsWindowFocused(ImGuiFocusedFlags_RootAndChildWindows) &&
        ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Escape)))
      open = false; // Esc closes it, like the other windows
    // The key column as wide as its longest entry, so that no key is cut off.
    float keysWidth = 0;
    for (const HelpRow& r : mouseHelp()) keysWidth = std::max(keysWidth, ImGui::CalcTextSize(r.keys).x);
    const std::vector<KeyBinding> bindings = keymap(actions);
    for (const KeyBinding& b : bindings)
      keysWidth = std::max(keysWidth, ImGui::CalcTextSize(shortcutOf(actions, b.action).c_str()).x);
    if (beginTable("##keys", keysWidth + ImGui::GetFontSize())) {
      for (const HelpRow& r : mouseHelp()) row(r.keys, r.what);
      // The actions with keys, one row per action (its keys joined), in the order they were declared.
      std::set<std::string> shown;
      for (const KeyBinding& b : bindings) {
        if (!shown.insert(b.action).second) continue;
        const ActionSpec* spec = actions.find(b.action);
        row(shortcutOf(actions, b.action).c_str(), (spec->help.empty() ? spec->label : spec->help).c_str());
      }
      ImGui::EndTable();
    }
    ImGui::Separator();
    ImGui::TextDisabled("SpinPaint: spin transformations (Crane, Pinkall, Schröder 2011)");
  }
  ImGui::End();
}

} // namespace spin::app
