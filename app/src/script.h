#pragma once
// `spinpaint --script FILE`: editor actions for automation and tests, run in the real window, one step per frame,
// so strokes get live previews exactly as a hand-drawn stroke does.
//
// One command per line; '#' starts a comment; arguments are separated by spaces ("double quotes" keep spaces
// in a path). Relative paths are relative to the script's folder. The whole file is checked against the
// command table before anything runs: an unknown command or a bad argument fails with "FILE:LINE: what".
// The table is filled by the editor and by each tool (Tool::addScriptCommands); `expect` reads quantities that
// they register. docs/scripting.md lists the commands.

#include "spin/base/status.h"

#include <Eigen/Core>
#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace spin::app {

struct ScriptCommand {
  int line = 0;
  std::string name;
  std::vector<std::string> args;
};

using ScriptArgs = std::vector<std::string>;

/// What a running command gets: paths resolved against the script's folder, a failure channel and scratch state
/// for a command that spans frames.
class ScriptContext {
public:
  ScriptContext(std::string folder) : folder_(std::move(folder)) {}
  std::string resolve(const std::string& path) const;
  /// Marks the command failed with `what`. @return true (the command is finished)
  bool fail(const std::string& what) {
    error_ = what;
    return true;
  }
  /// @return true when ok, else fails with its message
  bool check(const Status& s) { return s.ok() ? true : fail(s.message); }
  bool failed() const { return !error_.empty(); }
  const std::string& error() const { return error_; }

  // === Multi-frame commands: false from run() means "again next frame"; this state lives until the next command
  bool started = false;
  std::chrono::steady_clock::time_point startedAt{};
  double seconds() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - startedAt).count(); }
  /// Starts the clock on the first frame of a command. @return true on that first frame
  bool start() {
    if (started) return false;
    started = true, startedAt = std::chrono::steady_clock::now();
    return true;
  }
  std::vector<Eigen::Vector3d> samples; // a stroke's path
  std::size_t sample = 0;

  void reset() { started = false, samples.clear(), sample = 0, error_.clear(); }

private:
  std::string folder_;
  std::string error_;
};

struct ScriptCommandSpec {
  int minArgs = 0, maxArgs = 0; // maxArgs < 0: any number
  /// Everything that can be checked before the script runs: "" when fine, else what is wrong.
  std::function<std::string(const ScriptArgs&)> check;
  /// Runs (a part of) the command. @return true when finished (ctx.fail() for a failure), false: next frame
  std::function<bool(const ScriptArgs&, ScriptContext&)> run;
};

/// The commands a script may use and the quantities `expect` may read.
class ScriptTable {
public:
  void add(const std::string& name, ScriptCommandSpec spec) { commands_[name] = std::move(spec); }
  const ScriptCommandSpec* find(const std::string& name) const;
  /// A quantity for `expect NAME OP NUMBER`: its value now, or nothing with `why` set ("nothing solved yet").
  using Quantity = std::function<std::optional<double>(std::string& why)>;
  void addQuantity(const std::string& name, Quantity value) { quantities_[name] = std::move(value); }
  const Quantity* quantity(const std::string& name) const;
  /// Checks one command (arity, then its own check). "" when fine.
  std::string check(const ScriptCommand& c) const;
  /// Every command's and every quantity's name, sorted (docs/scripting.md documents each; a test checks it).
  std::vector<std::string> commandNames() const;
  std::vector<std::string> quantityNames() const;

private:
  std::map<std::string, ScriptCommandSpec> commands_;
  std::map<std::string, Quantity> quantities_;
};

// === Argument helpers for checks and commands
bool scriptNumber(const std::string& s, double& out);
bool scriptOnOff(const std::string& s, bool& out);
/// "" when args[i] is a number, else "WHAT is not a number: 'x'".
std::string expectNumber(const ScriptArgs& args, std::size_t i, const char* what);

/// The largest script read (readFileBounded's checks: a regular file, never a FIFO or a device).
constexpr std::uint64_t kMaxScriptBytes = std::uint64_t(64) << 20;

/// Reads and checks a script (a missing or unreadable path, a FIFO, a device or a file over kMaxScriptBytes is an
/// error naming the path). On failure `out` is left empty.
Status parseScript(const std::string& path, const ScriptTable& table, std::vector<ScriptCommand>& out);
/// The same from text (`name` is used in messages).
Status parseScriptText(const std::string& text, const std::string& name, const ScriptTable& table,
                       std::vector<ScriptCommand>& out);

class ScriptRunner {
public:
  ScriptRunner(std::vector<ScriptCommand> commands, std::string name, std::string folder);

  enum class State { Running, Done, Failed };
  /// Runs commands until one needs more frames (a stroke sample, a wait, a sleep). Call once per frame after
  /// the scene is drawn (screen strokes pick the surface under window coordinates).
  State step(const ScriptTable& table);
  State state() const { return state_; }
  /// The next command is a `wait` or a `sleep`, which need no drawn frames (while a solve runs the frame loop
  /// steps them without drawing; a stroke or a drag takes one sample a drawn frame).
  bool waitingWithoutFrames() const {
    return state_ == State::Running && next_ < commands_.size() &&
           (commands_[next_].name == "wait" || commands_[next_].name == "sleep");
  }
  /// "FILE:LINE: what" of the failure.
  const std::string& error() const { return error_; }
  /// Lines of what ran ("FILE:LINE: command ok"), for a log.
  const std::vector<std::string>& log() const { return log_; }

private:
  std::vector<ScriptCommand> commands_;
  std::string name_;
  std::size_t next_ = 0;
  State state_ = State::Running;
  std::string error_;
  std::vector<std::string> log_;
  ScriptContext context_;
};

} // namespace spin::app
