#include "ui_widgets.h"

#include <cstdio>

namespace spin::app {

std::string format(const char* fmt, double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, fmt, value);
  return buffer;
}

std::string progressText(const SolveProgress& p) {
  char text[128];
  int n = std::snprintf(text, sizeof text, "%s... %.1f s", solveStageName(p.stage), p.elapsedSeconds);
  if (p.solves > 0 && n > 0 && n < static_cast<int>(sizeof text))
    n += std::snprintf(text + n, sizeof text - n, ", %d solve%s", p.solves, p.solves == 1 ? "" : "s");
  if (p.residual >= 0 && n > 0 && n < static_cast<int>(sizeof text))
    std::snprintf(text + n, sizeof text - n, ", residual %.2g", p.residual);
  return text;
}

bool beginTable(const char* id, float labelWidth) {
  if (!ImGui::BeginTable(id, 2, ImGuiTableFlags_RowBg)) return false;
  ImGui::TableSetupColumn("label", ImGuiTableColumnFlags_WidthFixed,
                          labelWidth > 0 ? labelWidth : ImGui::GetFontSize() * 8.5f);
  ImGui::TableSetupColumn("value", ImGuiTableColumnFlags_WidthStretch);
  return true;
}

void row(const char* label, const std::string& value) {
  ImGui::TableNextRow();
  ImGui::TableSetColumnIndex(0);
  ImGui::TextDisabled("%s", label);
  ImGui::TableSetColumnIndex(1);
  ImGui::TextWrapped("%s", value.c_str()); // a long value wraps in its column instead of being clipped
}

void row(const char* label, int value) {
  row(label, std::to_string(value));
}

void tooltip(const char* text) {
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", text);
}

} // namespace spin::app
