#include "script.h"

#include "editor.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

namespace fs = std::filesystem;

namespace spin::app {

namespace {

bool number(const std::string& s, double& out) {
  char* end = nullptr;
  out = std::strtod(s.c_str(), &end);
  return !s.empty() && end == s.c_str() + s.size() && std::isfinite(out);
}

bool onOff(const std::string& s, bool& out) {
  if (s == "on" || s == "true" || s == "1") return out = true, true;
  if (s == "off" || s == "false" || s == "0") return out = false, true;
  return false;
}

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

// Commands: name -> (least, most) arguments; most < 0 = any number.
const std::map<std::string, std::pair<int, int>> kArity = {{"open", {1, 1}},
                                                           {"rho-image", {1, 2}},
                                                           {"import-rho", {1, 1}},
                                                           {"export-rho", {1, 1}},
                                                           {"export-rho-image", {1, 2}},
                                                           {"brush", {2, -1}},
                                                           {"gain", {1, 1}},
                                                           {"stroke", {3, -1}},
                                                           {"solve", {0, 0}},
                                                           {"cancel", {0, 0}},
                                                           {"wait", {0, 1}},
                                                           {"sleep", {1, 1}},
                                                           {"undo", {0, 0}},
                                                           {"redo", {0, 0}},
                                                           {"reset", {0, 0}},
                                                           {"view", {1, 1}},
                                                           {"surface", {1, 1}},
                                                           {"camera", {2, -1}},
                                                           {"frame", {0, 0}},
                                                           {"variant", {1, 1}},
                                                           {"tolerance", {1, 1}},
                                                           {"auto-solve", {1, 1}},
                                                           {"export", {1, 2}},
                                                           {"save-session", {1, 1}},
                                                           {"screenshot", {1, 2}},
                                                           {"autosave", {0, 0}},
                                                           {"expect", {3, 3}},
                                                           {"quit", {0, 0}}};

const char* const kExpectKeys[] = {"qmean",   "qmax",        "residual", "iterations", "rho-min",
                                   "rho-max", "rho-nonzero", "gain",     "undo-depth", "redo-depth",
                                   "solved",  "converged",   "unsaved",  "faces",      "vertices"};

/// Checks the arguments of one command (everything that can be checked before it runs).
std::string check(const ScriptCommand& c) {
  const auto it = kArity.find(c.name);
  if (it == kArity.end()) return "unknown command '" + c.name + "'";
  const int n = static_cast<int>(c.args.size());
  if (n < it->second.first || (it->second.second >= 0 && n > it->second.second))
    return "'" + c.name + "' takes " +
           (it->second.first == it->second.second ? std::to_string(it->second.first)
            : it->second.second < 0               ? "at least " + std::to_string(it->second.first)
                                    : std::to_string(it->second.first) + " to " + std::to_string(it->second.second)) +
           " argument(s), got " + std::to_string(n);
  double x = 0;
  const auto numberAt = [&](int i, const char* what) -> std::string {
    return number(c.args[static_cast<std::size_t>(i)], x)
               ? ""
               : std::string(what) + " is not a number: '" + c.args[static_cast<std::size_t>(i)] + "'";
  };
  if (c.name == "rho-image" && n == 2) return numberAt(1, "the scale");
  if (c.name == "gain") return numberAt(0, "the gain");
  if (c.name == "tolerance") {
    if (!number(c.args[0], x) || !(x > 0)) return "the tolerance must be a number > 0";
  }
  if (c.name == "wait" && n == 1) {
    if (!number(c.args[0], x) || !(x > 0)) return "the timeout must be seconds > 0";
  }
  if (c.name == "sleep") {
    if (!number(c.args[0], x) || x < 0 || x > 3600) return "sleep takes seconds in [0, 3600]";
  }
  bool flag = false;
  if (c.name == "auto-solve" && !onOff(c.args[0], flag)) return "auto-solve takes on or off";
  if (c.name == "export-rho-image" && n == 2 && c.args[1] != "8" && c.args[1] != "16")
    return "the bit depth is 8 or 16";
  if (c.name == "export" && n == 2 && c.args[1] != "normalised" && c.args[1] != "normalized" && c.args[1] != "original")
    return "export takes PATH [original|normalised]";
  if (c.name == "screenshot" && n == 2) {
    int w = 0, h = 0;
    if (std::sscanf(c.args[1].c_str(), "%dx%d", &w, &h) != 2 || w < 16 || h < 16 || w > 16384 || h > 16384)
      return "the screenshot size is WIDTHxHEIGHT";
  }
  if (c.name == "surface" && c.args[0] != "original" && c.args[0] != "deformed" && c.args[0] != "side-by-side")
    return "surface is original, deformed or side-by-side";
  if (c.name == "brush" || c.name == "camera") {
    if (n % 2 != 0) return "'" + c.name + "' takes KEY VALUE pairs";
    for (int i = 0; i < n; i += 2) {
      const std::string& key = c.args[static_cast<std::size_t>(i)];
      const std::string& value = c.args[static_cast<std::size_t>(i) + 1];
      const bool numeric = key == "radius" || key == "strength" || key == "value" || key == "spacing" ||
                           key == "azimuth" || key == "elevation" || key == "distance";
      if (c.name == "brush" && key != "mode" && key != "falloff" && key != "mirror" && key != "enabled" &&
          key != "radius" && key != "strength" && key != "value" && key != "spacing")
        return "unknown brush setting '" + key + "'";
      if (c.name == "camera" && key != "azimuth" && key != "elevation" && key != "distance" && key != "orthographic")
        return "unknown camera setting '" + key + "'";
      if (numeric && !number(value, x)) return key + " is not a number: '" + value + "'";
      if ((key == "radius" || key == "spacing" || key == "distance") && !(x > 0)) return key + " must be > 0";
      if ((key == "enabled" || key == "orthographic") && !onOff(value, flag)) return key + " takes on or off";
      if (key == "mode" && value != "raise" && value != "lower" && value != "smooth" && value != "erase" &&
          value != "set")
        return "the brush mode is raise, lower, smooth, erase or set";
      if (key == "falloff" && value != "smooth" && value != "linear" && value != "constant" && value != "sharp")
        return "the falloff is smooth, linear, constant or sharp";
      if (key == "mirror" && value != "none" && value.find_first_not_of("xyz") != std::string::npos)
        return "mirror takes none or some of x, y, z (e.g. xz)";
    }
  }
  if (c.name == "stroke") {
    const std::string& space = c.args[0];
    const int per = space == "surface" ? 3 : space == "screen" ? 2 : 0;
    if (per == 0) return "a stroke is 'stroke surface X Y Z ...' or 'stroke screen X Y ...'";
    if ((n - 1) % per != 0) return "the points of a " + space + " stroke have " + std::to_string(per) + " numbers";
    for (int i = 1; i < n; ++i)
      if (!number(c.args[static_cast<std::size_t>(i)], x)) return "a coordinate is not a number: '" + c.args[i] + "'";
  }
  if (c.name == "expect") {
    if (std::find(std::begin(kExpectKeys), std::end(kExpectKeys), c.args[0]) == std::end(kExpectKeys))
      return "unknown quantity '" + c.args[0] + "' to expect";
    const std::string& op = c.args[1];
    if (op != "<" && op != "<=" && op != ">" && op != ">=" && op != "==" && op != "!=")
      return "the comparison is one of < <= > >= == !=";
    if (!number(c.args[2], x)) return "the expected value is not a number";
  }
  return "";
}

} // namespace

Status parseScriptText(const std::string& text, const std::string& name, std::vector<ScriptCommand>& out) {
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
    const std::string problem = check(c);
    if (!problem.empty()) return Status::invalid(name + ":" + std::to_string(number) + ": " + problem);
    commands.push_back(std::move(c));
  }
  out = std::move(commands);
  return Status::success();
}

Status parseScript(const std::string& path, std::vector<ScriptCommand>& out) {
  out.clear();
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::invalid(path + ": cannot read the script");
  std::ostringstream text;
  text << in.rdbuf();
  if (text.str().size() > (64u << 20)) return Status::invalid(path + ": the script is larger than 64 MB");
  return parseScriptText(text.str(), path, out);
}

ScriptRunner::ScriptRunner(std::vector<ScriptCommand> commands, std::string name, std::string folder)
    : commands_(std::move(commands)), name_(std::move(name)), folder_(std::move(folder)) {}

std::string ScriptRunner::resolve(const std::string& path) const {
  if (path.empty() || fs::path(path).is_absolute() || folder_.empty()) return path;
  return (fs::path(folder_) / path).lexically_normal().string();
}

bool ScriptRunner::fail(const ScriptCommand& c, const std::string& what) {
  error_ = name_ + ":" + std::to_string(c.line) + ": " + c.name + ": " + what;
  state_ = State::Failed;
  return true;
}

ScriptRunner::State ScriptRunner::step(Editor& editor) {
  while (state_ == State::Running) {
    if (next_ >= commands_.size()) {
      state_ = State::Done;
      break;
    }
    const ScriptCommand& c = commands_[next_];
    if (!run(c, editor)) break; // continues next frame
    if (state_ == State::Failed) break;
    log_.push_back(name_ + ":" + std::to_string(c.line) + ": " + c.name + " ok");
    started_ = false;
    ++next_;
    if (c.name == "quit") state_ = State::Done;
  }
  return state_;
}

bool ScriptRunner::run(const ScriptCommand& c, Editor& editor) {
  const auto& a = c.args;
  const auto seconds = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - startedAt_).count();
  };
  const auto checked = [&](const Status& s) { return s.ok() ? true : fail(c, s.message); };
  double x = 0;
  if (c.name == "open") return checked(editor.open(resolve(a[0])));
  if (c.name == "rho-image") {
    double scale = editor.rhoScale();
    if (a.size() == 2) number(a[1], scale);
    return checked(editor.loadRhoImage(resolve(a[0]), scale));
  }
  if (c.name == "import-rho") return checked(editor.importRhoFile(resolve(a[0])));
  if (c.name == "export-rho") return checked(editor.exportRhoFile(resolve(a[0])));
  if (c.name == "export-rho-image")
    return checked(editor.exportRhoImage(resolve(a[0]), a.size() == 2 && a[1] == "8" ? 8 : 16));
  if (c.name == "gain") return number(a[0], x), checked(editor.setRhoGain(x));
  if (c.name == "brush") {
    Brush& b = editor.brush();
    for (std::size_t i = 0; i + 1 < a.size(); i += 2) {
      const std::string &key = a[i], &value = a[i + 1];
      number(value, x);
      if (key == "radius") b.radius = x;
      if (key == "strength") b.strength = x;
      if (key == "value") b.value = x;
      if (key == "spacing") b.spacing = x;
      if (key == "enabled") onOff(value, editor.brushEnabled());
      if (key == "mode")
        b.mode = value == "raise"    ? BrushMode::Raise
                 : value == "lower"  ? BrushMode::Lower
                 : value == "smooth" ? BrushMode::Smooth
                 : value == "erase"  ? BrushMode::Erase
                                     : BrushMode::Set;
      if (key == "falloff")
        b.falloff = value == "smooth"     ? Falloff::Smooth
                    : value == "linear"   ? Falloff::Linear
                    : value == "constant" ? Falloff::Constant
                                          : Falloff::Sharp;
      if (key == "mirror")
        for (int axis = 0; axis < 3; ++axis)
          b.mirror[axis] = value.find(static_cast<char>('x' + axis)) != std::string::npos;
    }
    return true;
  }
  if (c.name == "stroke") {
    if (!editor.document().loaded()) return fail(c, "open a mesh first");
    const bool surface = a[0] == "surface";
    if (!started_) {
      // The path, resampled: on the surface every quarter of the dab spacing (each sample snapped to the
      // surface, so a chord between far-apart points does not cut through the mesh); on screen every 3 points.
      started_ = true;
      samples_.clear();
      sample_ = 0;
      const int per = surface ? 3 : 2;
      std::vector<Eigen::Vector3d> points;
      for (std::size_t i = 1; i + per - 1 < a.size(); i += static_cast<std::size_t>(per)) {
        Eigen::Vector3d p = Eigen::Vector3d::Zero();
        for (int k = 0; k < per; ++k) number(a[i + static_cast<std::size_t>(k)], p[k]);
        points.push_back(p);
      }
      const Brush& b = editor.brush();
      const double step = surface ? std::max(b.spacing * b.radius / 4, 1e-9) : 3.0;
      samples_.push_back(points[0]);
      for (std::size_t i = 1; i < points.size(); ++i) {
        const Eigen::Vector3d d = points[i] - points[i - 1];
        const int n = std::min(100000, std::max(1, static_cast<int>(std::ceil(d.norm() / step))));
        for (int k = 1; k <= n; ++k) samples_.push_back(points[i - 1] + (static_cast<double>(k) / n) * d);
      }
      if (samples_.size() > 200000) return fail(c, "the stroke is too long (more than 200000 samples)");
    }
    // One sample per frame, as a dragged cursor: the live previews run in between.
    if (sample_ < samples_.size()) {
      const Eigen::Vector3d& p = samples_[sample_++];
      if (surface) {
        const std::optional<Eigen::Vector3d> q = editor.snapToSurface(p);
        if (q) editor.paintAtSurface(*q);
      } else {
        editor.paintAt(static_cast<float>(p.x()), static_cast<float>(p.y()));
      }
      if (sample_ < samples_.size()) return false;
    }
    const bool painted = editor.stroking();
    editor.endStroke();
    return painted ? true : fail(c, "the stroke did not touch the surface");
  }
  if (c.name == "solve") return editor.requestSolve() != 0 ? true : fail(c, "nothing to solve: open a mesh first");
  if (c.name == "cancel") return editor.cancelSolve(), true;
  if (c.name == "wait") {
    if (!started_) started_ = true, startedAt_ = std::chrono::steady_clock::now();
    double timeout = 300;
    if (!a.empty()) number(a[0], timeout);
    if (editor.solving()) {
      if (seconds() > timeout) return fail(c, "the solve did not finish within " + std::to_string(timeout) + " s");
      return false;
    }
    if (!editor.lastSolveError().empty()) return fail(c, "the solve failed: " + editor.lastSolveError());
    return true;
  }
  if (c.name == "sleep") {
    if (!started_) started_ = true, startedAt_ = std::chrono::steady_clock::now();
    number(a[0], x);
    return seconds() >= x;
  }
  if (c.name == "undo") return editor.undo() ? true : fail(c, "nothing to undo");
  if (c.name == "redo") return editor.redo() ? true : fail(c, "nothing to redo");
  if (c.name == "reset") return editor.clearRho(), true;
  if (c.name == "view") {
    render::View view;
    if (!render::parseView(a[0], view)) return fail(c, "unknown view '" + a[0] + "'");
    editor.drawOptions().view = view;
    return true;
  }
  if (c.name == "surface") {
    editor.setSurfaceMode(a[0] == "original"   ? SurfaceMode::Original
                          : a[0] == "deformed" ? SurfaceMode::Deformed
                                               : SurfaceMode::SideBySide);
    return true;
  }
  if (c.name == "camera") {
    render::OrbitCamera& cam = editor.camera();
    for (std::size_t i = 0; i + 1 < a.size(); i += 2) {
      number(a[i + 1], x);
      if (a[i] == "azimuth") cam.azimuth = static_cast<float>(x);
      if (a[i] == "elevation") cam.elevation = static_cast<float>(std::clamp(x, -89.9, 89.9));
      if (a[i] == "distance") cam.distance = static_cast<float>(x);
      if (a[i] == "orthographic") onOff(a[i + 1], cam.orthographic);
    }
    return true;
  }
  if (c.name == "frame") return editor.frameAll(), true;
  if (c.name == "variant") {
    EigenVariant v;
    if (!parseVariant(a[0], v)) return fail(c, "the variant is standard, generalized or spinxform");
    editor.solveOptions().variant = v;
    return true;
  }
  if (c.name == "tolerance") return number(a[0], x), editor.solveOptions().tolerance = x, true;
  if (c.name == "auto-solve") return onOff(a[0], editor.autoSolve()), true;
  if (c.name == "export") {
    const ExportFrame frame = a.size() == 2 && a[1] != "original" ? ExportFrame::Normalised : ExportFrame::Original;
    return checked(editor.exportDeformed(resolve(a[0]), frame));
  }
  if (c.name == "save-session") return checked(editor.saveSession(resolve(a[0])));
  if (c.name == "screenshot") {
    ScreenshotOptions o;
    if (a.size() == 2) std::sscanf(a[1].c_str(), "%dx%d", &o.width, &o.height);
    return checked(editor.screenshot(resolve(a[0]), o));
  }
  if (c.name == "autosave") return checked(editor.autosaveNow());
  if (c.name == "expect") {
    const SpinResult& r = editor.lastSolve().result;
    const Eigen::VectorXd rho = editor.effectiveRho();
    const std::string& key = a[0];
    double value = 0;
    if (key == "qmean") value = r.qMean;
    if (key == "qmax") value = r.qMax;
    if (key == "residual") value = r.eigenResidual;
    if (key == "iterations") value = r.iterations;
    if (key == "rho-min") value = rho.size() ? rho.minCoeff() : 0;
    if (key == "rho-max") value = rho.size() ? rho.maxCoeff() : 0;
    if (key == "rho-nonzero") value = static_cast<double>((rho.array() != 0.0).count());
    if (key == "gain") value = editor.rhoGain();
    if (key == "undo-depth") value = static_cast<double>(editor.undoDepth());
    if (key == "redo-depth") value = static_cast<double>(editor.redoDepth());
    if (key == "solved") value = editor.document().hasDeformed ? 1 : 0;
    if (key == "converged") value = editor.lastSolve().valid && r.converged ? 1 : 0;
    if (key == "unsaved") value = editor.unsavedChanges() ? 1 : 0;
    if (key == "faces") value = editor.document().info.nFaces;
    if (key == "vertices") value = editor.document().info.nVertices;
    if ((key == "qmean" || key == "qmax" || key == "residual" || key == "iterations") && !editor.lastSolve().valid)
      return fail(c, "nothing solved yet to expect " + key + " of");
    double want = 0;
    number(a[2], want);
    const std::string& op = a[1];
    const bool holds = op == "<"    ? value < want
                       : op == "<=" ? value <= want
                       : op == ">"  ? value > want
                       : op == ">=" ? value >= want
                       : op == "==" ? value == want
                                    : value != want;
    if (!holds) {
      std::ostringstream s;
      s.precision(10);
      s << key << " is " << value << ", expected " << op << " " << want;
      return fail(c, s.str());
    }
    return true;
  }
  if (c.name == "quit") return true;
  return fail(c, "not implemented");
}

} // namespace spin::app
