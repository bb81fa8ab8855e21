#include "panels.h"

#include "../ui_widgets.h"

namespace spin::app {

void drawMessagesWindow(Messages& messages, bool& open) {
  ImGui::SetNextWindowSize(ImVec2(560, 300), ImGuiCond_FirstUseEver);
  if (ImGui::Begin("Messages", &open, ImGuiWindowFlags_NoSavedSettings)) {
    if (ImGui::Button("Clear")) messages.clear();
    ImGui::Separator();
    ImGui::BeginChild("##log");
    for (const Message& m : messages.all()) {
      const ImVec4 color = m.level == MessageLevel::Error     ? kErrorColor
                           : m.level == MessageLevel::Warning ? kWarningColor
                                                              : ImGui::GetStyleColorVec4(ImGuiCol_Text);
      ImGui::PushStyleColor(ImGuiCol_Text, color);
      if (m.count > 1)
        ImGui::TextWrapped("%s (x%d)", m.text.c_str(), m.count);
      else
        ImGui::TextWrapped("%s", m.text.c_str());
      ImGui::PopStyleColor();
    }
    if (ImGui::GetScrollY() >= ImGui::GetScrollMaxY()) ImGui::SetScrollHereY(1.0f);
    ImGui::EndChild();
  }
  ImGui::End();
}

} // namespace spin::app
