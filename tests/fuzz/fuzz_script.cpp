// libFuzzer: the editor's script parser against its whole command table (every tool's commands and their
// checks) on any text: a Status naming FILE:LINE, never a crash (scripts/fuzz.sh). Nothing runs.

#include "editor.h"
#include "script.h"

#include <cstdlib>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static spin::app::Editor* editor = [] {
    spin::app::EditorSettings settings;
    settings.autoSolve = false;
    return new spin::app::Editor(settings);
  }();
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::vector<spin::app::ScriptCommand> commands;
  const spin::Status s = spin::app::parseScriptText(text, "fuzz.txt", editor->scriptTable(), commands);
  if (!s.ok() && s.message.find("fuzz.txt") == std::string::npos) std::abort();
  if (!s.ok() && !commands.empty()) std::abort();
  return 0;
}
