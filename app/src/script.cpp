#include "script.h"

#include "spin/base/file_read.h"

#include <cmath>
#include <filesystem>
#include <sstream>

namespace fs = std::filesystem;

namespace spin::app {

namespace {

/// Splits a line on blanks; "double quotes" group (a backslash escapes a quote or a backslash inside them).
bool tokenize(const std::string& line, std::vector<std::string>& out, std::string& error) {
  out.clear();
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    if (i >= line.size() || line[i] == '#') break;
    std::string token;
    if (line[i] == '"') {
      ++i;
      bool closed = false;
      while (i < line.size()) {
        if (line[i] == '\\' && i + 1 < line.size() && (line[i + 1] == '"' || line[i + 1] == '\\')) {
          token += line[i + 1];
          i += 2;
        } else if (line[i] == '"') {
          closed = true;
          ++i;
          break;
        } else {
          token += line[i++];
        }
      }
      if (!closed) return error = "a quote is not closed", false;
    } else {
      while (i < line.size() && line[i] != ' ' && line[i] != '\t' && line[i] != '\r') token += line[i++];
    }
    out.push_back(std::move(token));
  }
  return true;
}

} // namespace

bool scriptNumber(const std::string& s, double& out) {
  char* end = nullptr;
  out = std::strtod(s.c_str(), &end);
  return !s.empty() && end == s.c_str() + s.size() && std::isfinite(out);
}

bool scriptOnOff(const std::string& s, bool& out) {
  if (s == "on" || s == "true" || s == "1") return out = true, true;
  if (s == "off" || s == "false" || s == "0") return out = false, true;
  return false;
}

std::string expectNumber(const ScriptArgs& args, std::size_t i, const char* what) {
  double x = 0;
  return i < args.size() && scriptNumber(args[i], x)
             ? ""
             : std::string(what) + " is not a number: '" + (i < args.size() ? args[i] : std::string()) + "'";
}

std::string ScriptContext::resolve(const std::string& path) const {
  if (path.empty() || fs::path(path).is_absolute() || folder_.empty()) return path;
  return (fs::path(folder_) / path).lexically_normal().string();
}

const ScriptCommandSpec* ScriptTable::find(const std::string& name) const {
  const auto it = commands_.find(name);
  return it == commands_.end() ? nullptr : &it->second;
}

const ScriptTable::Quantity* ScriptTable::quantity(const std::string& name) const {
  const auto it = quantities_.find(name);
  return it == quantities_.end() ? nullptr : &it->second;
}

std::vector<std::string> ScriptTable::commandNames() const {
  std::vector<std::string> names;
  for (const auto& [name, spec] : commands_) names.push_back(name);
  return names;
}

std::vector<std::string> ScriptTable::quantityNames() const {
  std::vector<std::string> names;
  for (const auto& [name, value] : quantities_) names.push_back(name);
  return names;
}

std::string ScriptTable::check(const ScriptCommand& c) const {
  const ScriptCommandSpec* spec = find(c.name);
  if (!spec) return "unknown command '" + c.name + "'";
  const int n = static_cast<int>(c.args.size()), lo = spec->minArgs, hi = spec->maxArgs;
  if (n < lo || (hi >= 0 && n > hi))
    return "'" + c.name + "' takes " +
           (lo == hi ? std::to_string(lo)
            : hi < 0 ? "at least " + std::to_string(lo)
                     : std::to_string(lo) + " to " + std::to_string(hi)) +
           " argument(s), got " + std::to_string(n);
  return spec->check ? spec->check(c.args) : "";
}

Status parseScriptText(const std::string& text, const std::string& name, const ScriptTable& table,
                       std::vector<ScriptCommand>& out) {
  out.clear();
  std::vector<ScriptCommand> commands;
  std::istringstream in(text);
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    std::vector<std::string> tokens;
    std::string error;
    if (!tokenize(line, tokens, error)) return Status::invalid(name + ":" + std::to_string(number) + ": " + error);
    if (tokens.empty()) continue;
    ScriptCommand c;
    c.line = number;
    c.name = tokens[0];
    c.args.assign(tokens.begin() + 1, tokens.end());
    const std::string problem = table.check(c);
    if (!problem.empty()) return Status::invalid(name + ":" + std::to_string(number) + ": " + problem);
    commands.push_back(std::move(c));
  }
  out = std::move(commands);
  return Status::success();
}

Status parseScript(const std::string& path, const ScriptTable& table, std::vector<ScriptCommand>& out) {
  out.clear();
  std::string text;
  if (Status s = readFileBounded(path, kMaxScriptBytes, text, "script"); !s.ok()) return s;
  return parseScriptText(text, path, table, out);
}

ScriptRunner::ScriptRunner(std::vector<ScriptCommand> commands, std::string name, std::string folder)
    : commands_(std::move(commands)), name_(std::move(name)), context_(std::move(folder)) {}

ScriptRunner::State ScriptRunner::step(const ScriptTable& table) {
  while (state_ == State::Running) {
    if (next_ >= commands_.size()) {
      state_ = State::Done;
      break;
    }
    const ScriptCommand& c = commands_[next_];
    const std::string where = name_ + ":" + std::to_string(c.line) + ": ";
    const ScriptCommandSpec* spec = table.find(c.name);
    if (!spec) { // parsed against another table
      error_ = where + "unknown command '" + c.name + "'";
      state_ = State::Failed;
      break;
    }
    if (!spec->run(c.args, context_)) break; // continues next frame
    if (context_.failed()) {
      error_ = where + c.name + ": " + context_.error();
      state_ = State::Failed;
      break;
    }
    log_.push_back(where + c.name + " ok");
    context_.reset();
    ++next_;
    if (c.name == "quit") state_ = State::Done;
  }
  return state_;
}

} // namespace spin::app
