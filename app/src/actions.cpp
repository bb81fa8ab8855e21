#include "actions.h"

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

} // namespace spin::app
