#include "sample_tool.h"

#include "actions.h"
#include "keys.h"

#include <imgui.h>

namespace spin::app::testing {

SampleTool::SampleTool(EditorParts parts) : Tool(parts) {
  parts_.actions.define("sample.count", {"Count",
                                         nullptr,
                                         [this] { ++count_; },
                                         "",
                                         {{GLFW_KEY_K, false, false, "K"}},
                                         "count one up (the sample tool)"});
}

void SampleTool::drawPanel() {
  ImGui::Text("count %d", count_);
}

void SampleTool::addScriptCommands(ScriptTable& table) {
  table.add("sample-note", {1, 1, nullptr, [this](const ScriptArgs& a, ScriptContext&) {
                              note_ = a[0];
                              return true;
                            }});
  table.addQuantity("sample-count", [this](std::string&) -> std::optional<double> { return count_; });
}

void SampleTool::saveSession(nlohmann::json& section) const {
  section = {{"count", count_}, {"note", note_}};
}

SessionRestore SampleTool::restoreSession(SessionIn& in) {
  int count = 0;
  std::string note;
  in.integer("count", count, 0, 1000000);
  in.string("note", note);
  return [this, count, note] {
    count_ = count;
    note_ = note;
  };
}

} // namespace spin::app::testing
