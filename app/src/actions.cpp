#include "actions.h"

#include "spin/base/status.h"

namespace spin::app {

void ActionTable::define(const std::string& id, ActionSpec spec) {
  SPIN_ASSERT(!specs_.count(id), "an action id is declared once");
  order_.push_back(id);
  specs_[id] = std::move(spec);
}

const ActionSpec* ActionTable::find(const std::string& id) const {
  const auto it = specs_.find(id);
  return it == specs_.end() ? nullptr : &it->second;
}

bool ActionTable::enabled(const std::string& id) const {
  const ActionSpec* spec = find(id);
  return spec && (!spec->enabled || spec->enabled());
}

bool ActionTable::run(const std::string& id) const {
  if (!enabled(id)) return false;
  specs_.at(id).run();
  return true;
}

const std::string& ActionTable::label(const std::string& id) const {
  static const std::string unknown = "?";
  const ActionSpec* spec = find(id);
  return spec ? spec->label : unknown;
}

const std::string& ActionTable::unavailable(const std::string& id) const {
  static const std::string none;
  const ActionSpec* spec = find(id);
  return spec ? spec->unavailable : none;
}

} // namespace spin::app
