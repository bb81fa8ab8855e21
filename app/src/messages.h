#pragma once
// The editor's messages, in Polyscope's levels: the status line shows the newest, View > Messages all of them.
// A message repeated in a row is counted, not stored again. A failed open is also an alert: a modal that shows
// its text until the user dismisses it.

#include "spin/base/status.h"

#include <string>
#include <vector>

namespace spin::app {

enum class MessageLevel { Info, Warning, Error };

struct Message {
  MessageLevel level = MessageLevel::Info;
  std::string text;
  int count = 1; // how many times in a row
};

class Messages {
public:
  static constexpr std::size_t kMaxMessages = 200;

  void add(MessageLevel level, const std::string& text);
  void info(const std::string& text) { add(MessageLevel::Info, text); }
  void warning(const std::string& text) { add(MessageLevel::Warning, text); }
  void error(const std::string& text) { add(MessageLevel::Error, text); }
  void clear() { messages_.clear(); }

  const std::vector<Message>& all() const { return messages_; }
  /// Errors since the start (a batch run fails when there were any).
  int errorCount() const { return errorCount_; }

  // === The alert modal (a failed open)
  /// A modal with `text` under `title` (a failed open by default: it then says that the previous mesh stays).
  void alert(const std::string& text, const std::string& title = kOpenFailedTitle) {
    alert_ = text, alertTitle_ = title, openAlert_ = true;
  }
  static constexpr const char* kOpenFailedTitle = "Could not open the mesh";
  const std::string& alertText() const { return alert_; }
  const std::string& alertTitle() const { return alertTitle_; }
  bool alertShown() const { return !alert_.empty(); }
  /// True once after alert(): the modal's OpenPopup is due.
  bool takeAlertOpening() {
    const bool open = openAlert_;
    openAlert_ = false;
    return open;
  }
  void dismissAlert() { alert_.clear(); }

private:
  std::vector<Message> messages_;
  int errorCount_ = 0;
  std::string alert_, alertTitle_;
  bool openAlert_ = false;
};

/// A dropped Status, spelled out: the operation has put its failure in the message log itself, and returns it
/// only for scripts (which stop on it). [[nodiscard]] Status makes every other drop a warning.
inline void shownToUser(const Status&) {}

/// A failure that nothing has shown yet, as a warning in the log.
inline void warnOnFailure(Messages& messages, const Status& s) {
  if (!s.ok()) messages.warning(s.message);
}

} // namespace spin::app
