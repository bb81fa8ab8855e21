#include "actions.h"

#include "keymap.h"

#include <imgui.h>

namespace spin::app {

bool ActionTable::enabled(Action action) const {
  const auto it = specs_.find(action);
  return it != specs_.end() && (!it->second.enabled || it->second.enabled());
}

bool ActionTable::run(Action action) const {
  if (!enabled(action)) return false;
  specs_.at(action).run();
  return true;
}

const std::string& ActionTable::label(Action action) const {
  static const std::string unknown = "?";
  const auto it = specs_.find(action);
  return it == specs_.end() ? unknown : it->second.label;
}

const std::string& ActionTable::unavailable(Action action) const {
  static const std::string none;
  const auto it = specs_.find(action);
  return it == specs_.end() ? none : it->second.unavailable;
}

bool ActionTable::menuItem(Action action) const {
  const std::string shortcut = shortcutOf(action);
  if (!ImGui::MenuItem(label(action).c_str(), shortcut.empty() ? nullptr : shortcut.c_str(), false, enabled(action)))
    return false;
  return run(action);
}

} // namespace spin::app
