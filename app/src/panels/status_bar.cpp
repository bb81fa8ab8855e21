#include "panels.h"

#include "../ui_widgets.h"

#include <algorithm>
#include <cstdio>

namespace spin::app {

void drawStatusBar(const Document& doc, const SolveController& solve, const Viewport& viewport,
                   const Messages& messages, const std::string& job, bool& showMessages) {
  const ImGuiViewport* main = ImGui::GetMainViewport();
  const float h = ImGui::GetFrameHeight();
  ImGui::SetNextWindowPos(ImVec2(main->Pos.x, main->Pos.y + main->Size.y - h), ImGuiCond_Always);
  ImGui::SetNextWindowSize(ImVec2(main->Size.x, h), ImGuiCond_Always);
  ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(8, 2));
  ImGui::PushStyleVar(ImGuiStyleVar_WindowRounding, 0);
  const ImGuiWindowFlags flags = ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove |
                                 ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoBringToFrontOnFocus |
                                 ImGuiWindowFlags_NoFocusOnAppearing;
  if (ImGui::Begin("##status", nullptr, flags)) {
    if (!job.empty()) {
      ImGui::TextUnformatted(job.c_str());
    } else if (solve.solving()) {
      ImGui::TextUnformatted(progressText(solve.progress()).c_str());
    } else if (!messages.all().empty()) {
      const Message& m = messages.all().back();
      const ImVec4 color = m.level == MessageLevel::Error     ? kErrorColor
                           : m.level == MessageLevel::Warning ? kWarningColor
                                                              : ImGui::GetStyleColorVec4(ImGuiCol_Text);
      if (m.count > 1)
        ImGui::TextColored(color, "%s (x%d)", m.text.c_str(), m.count);
      else
        ImGui::TextColored(color, "%s", m.text.c_str());
      tooltip("View > Messages shows them all");
      if (ImGui::IsItemClicked()) showMessages = true;
    } else {
      ImGui::TextDisabled("ready");
    }
    if (doc.loaded()) {
      char text[96];
      std::snprintf(text, sizeof text, "%d vertices  %d faces  %s%s", doc.info.nVertices, doc.info.nFaces,
                    surfaceModeName(viewport.surfaceMode), viewport.camera.orthographic ? "  ortho" : "");
      ImGui::SameLine(std::max(ImGui::GetCursorPosX() + 20, main->Size.x - ImGui::CalcTextSize(text).x - 12));
      ImGui::TextDisabled("%s", text);
    }
  }
  ImGui::End();
  ImGui::PopStyleVar(2);
}

} // namespace spin::app
