#include "panels.h"

#include "../keymap.h"
#include "../ui_widgets.h"

#include <map>

namespace spin::app {

void drawHelpWindow(bool& open) {
  ImGui::SetNextWindowSize(ImVec2(ImGui::GetFontSize() * 36.0f, 0), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowPos(ImGui::GetMainViewport()->GetCenter(), ImGuiCond_FirstUseEver, ImVec2(0.5f, 0.5f));
  if (ImGui::Begin("Keys and mouse", &open, ImGuiWindowFlags_NoSavedSettings)) {
    if (beginTable("##keys", ImGui::GetFontSize() * 13.0f)) {
      for (const HelpRow& r : mouseHelp()) row(r.keys, r.what);
      // The keymap, one row per action (its keys joined), in the table's order.
      std::map<Action, bool> shown;
      for (const KeyBinding& b : keymap()) {
        if (shown[b.action]) continue;
        shown[b.action] = true;
        row(shortcutOf(b.action).c_str(), b.what);
      }
      ImGui::EndTable();
    }
    ImGui::Separator();
    ImGui::TextDisabled("SpinPaint: spin transformations (Crane, Pinkall, Schröder 2011)");
  }
  ImGui::End();
}

} // namespace spin::app
