#pragma once
// `spinpaint --script FILE`: editor actions for automation and tests (issue 4), run in the real window, one
// step per frame, so strokes get live previews exactly as a hand-drawn stroke does.
//
// One command per line; '#' starts a comment; arguments are separated by spaces ("double quotes" keep spaces
// in a path). Relative paths are relative to the script's folder. The whole file is checked before anything
// runs: an unknown command or a bad argument fails with "FILE:LINE: what". See the README for the commands.

#include "spin/status.h"

#include <Eigen/Core>
#include <chrono>
#include <string>
#include <vector>

namespace spin::app {

class Editor;

struct ScriptCommand {
  int line = 0;
  std::string name;
  std::vector<std::string> args;
};

/// Reads and checks a script. On failure `out` is left empty.
Status parseScript(const std::string& path, std::vector<ScriptCommand>& out);
/// The same from text (`name` is used in messages; relative paths resolve against `folder`).
Status parseScriptText(const std::string& text, const std::string& name, std::vector<ScriptCommand>& out);

class ScriptRunner {
public:
  ScriptRunner(std::vector<ScriptCommand> commands, std::string name, std::string folder);

  enum class State { Running, Done, Failed };
  /// Runs commands until one needs more frames (a stroke sample, a wait, a sleep). Call once per frame after
  /// the scene is drawn (screen strokes pick the surface under window coordinates).
  State step(Editor& editor);
  State state() const { return state_; }
  /// "FILE:LINE: what" of the failure.
  const std::string& error() const { return error_; }
  /// Lines of what ran ("FILE:LINE: command ok"), for a log.
  const std::vector<std::string>& log() const { return log_; }

private:
  bool fail(const ScriptCommand& c, const std::string& what);
  /// @return true when the command finished (false: call again next frame)
  bool run(const ScriptCommand& c, Editor& editor);
  std::string resolve(const std::string& path) const;

  std::vector<ScriptCommand> commands_;
  std::string name_, folder_;
  std::size_t next_ = 0;
  State state_ = State::Running;
  std::string error_;
  std::vector<std::string> log_;
  // A command that spans frames.
  bool started_ = false;
  std::chrono::steady_clock::time_point startedAt_{};
  std::vector<Eigen::Vector3d> samples_; // of a stroke (surface: 3-D; screen: x, y, 0)
  std::size_t sample_ = 0;
};

} // namespace spin::app
