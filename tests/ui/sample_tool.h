#pragma once
// A tool made the way docs/architecture.md ("Adding a tool") says, to prove the recipe: its own files, one line
// to register it (EditorSettings::tools), and the test's build file. It declares one action with a default key
// (K counts up), draws a panel, adds a script command, and saves and reads its own section of a session.

#include "tool.h"

#include <string>

namespace spin::app::testing {

class SampleTool : public Tool {
public:
  explicit SampleTool(EditorParts parts);

  const char* id() const override { return "sample"; }
  const char* title() const override { return "Sample"; }
  void drawPanel() override;
  void addScriptCommands(ScriptTable& table) override;
  void saveSession(nlohmann::json& section) const override;
  SessionRestore restoreSession(SessionIn& in) override;

  int count() const { return count_; }
  const std::string& note() const { return note_; }
  void setNote(std::string note) { note_ = std::move(note); }

private:
  int count_ = 0;
  std::string note_;
};

} // namespace spin::app::testing
