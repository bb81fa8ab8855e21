#include "messages.h"

namespace spin::app {

void Messages::add(MessageLevel level, const std::string& text) {
  if (level == MessageLevel::Error) ++errorCount_;
  if (!messages_.empty() && messages_.back().level == level && messages_.back().text == text) {
    ++messages_.back().count;
    return;
  }
  messages_.push_back({level, text, 1});
  if (messages_.size() > kMaxMessages) messages_.erase(messages_.begin());
}

} // namespace spin::app
