// The editor's own script commands (the tools add theirs): opening, waiting, history, outputs, `expect`, `quit`.

#include "editor.h"
#include "keymap.h"
#include "keys.h"

#include <cstdio>
#include <sstream>

namespace spin::app {

namespace {

std::string checkPositive(const ScriptArgs& a, const char* what) {
  double x = 0;
  return a.empty() || (scriptNumber(a[0], x) && x > 0) ? "" : what;
}

bool compare(double value, const std::string& op, double want) {
  return op == "<"    ? value < want
         : op == "<=" ? value <= want
         : op == ">"  ? value > want
         : op == ">=" ? value >= want
         : op == "==" ? value == want
                      : value != want;
}

} // namespace

void Editor::addScriptCommands() {
  ScriptTable& t = script_;
  t.add("open", {1, 1, nullptr,
                 [this](const ScriptArgs& a, ScriptContext& ctx) { return ctx.check(open(ctx.resolve(a[0]))); }});
  t.add("wait", {0, 1, [](const ScriptArgs& a) { return checkPositive(a, "the timeout must be seconds > 0"); },
                 [this](const ScriptArgs& a, ScriptContext& ctx) {
                   ctx.start();
                   double timeout = 300;
                   if (!a.empty()) scriptNumber(a[0], timeout);
                   if (busy()) {
                     if (ctx.seconds() > timeout)
                       return ctx.fail("the solve did not finish within " + std::to_string(timeout) + " s");
                     return false;
                   }
                   if (!solve_.lastError().empty()) return ctx.fail("the solve failed: " + solve_.lastError());
                   return true;
                 }});
  t.add("sleep", {1, 1,
                  [](const ScriptArgs& a) {
                    double x = 0;
                    return scriptNumber(a[0], x) && x >= 0 && x <= 3600 ? "" : "sleep takes seconds in [0, 3600]";
                  },
                  [](const ScriptArgs& a, ScriptContext& ctx) {
                    ctx.start();
                    double x = 0;
                    scriptNumber(a[0], x);
                    return ctx.seconds() >= x;
                  }});
  t.add("export", {1, 2,
                   [](const ScriptArgs& a) {
                     return a.size() == 2 && a[1] != "normalised" && a[1] != "normalized" && a[1] != "original"
                                ? "export takes PATH [original|normalised]"
                                : "";
                   },
                   [this](const ScriptArgs& a, ScriptContext& ctx) {
                     const ExportFrame frame =
                         a.size() == 2 && a[1] != "original" ? ExportFrame::Normalised : ExportFrame::Original;
                     return ctx.check(exportDeformed(ctx.resolve(a[0]), frame));
                   }});
  t.add("save-session", {1, 1, nullptr, [this](const ScriptArgs& a, ScriptContext& ctx) {
                           return ctx.check(session_.save(ctx.resolve(a[0])));
                         }});
  t.add("screenshot", {1, 2,
                       [](const ScriptArgs& a) -> std::string {
                         int w = 0, h = 0;
                         if (a.size() == 2 && (std::sscanf(a[1].c_str(), "%dx%d", &w, &h) != 2 || w < 16 || h < 16 ||
                                               w > 16384 || h > 16384))
                           return "the screenshot size is WIDTHxHEIGHT";
                         return "";
                       },
                       [this](const ScriptArgs& a, ScriptContext& ctx) {
                         ScreenshotOptions o;
                         if (a.size() == 2) std::sscanf(a[1].c_str(), "%dx%d", &o.width, &o.height);
                         return ctx.check(screenshot(ctx.resolve(a[0]), o));
                       }});
  t.add("window-screenshot", {1, 1, nullptr, [this](const ScriptArgs& a, ScriptContext& ctx) {
                                if (!viewport_.hasRenderer()) return ctx.fail("a window screenshot needs a window");
                                if (ctx.start()) {
                                  windowShot_ = ctx.resolve(a[0]);
                                  windowShotResult_.reset();
                                  return false;
                                }
                                if (!windowShotResult_) return false; // the next frame saves it
                                return ctx.check(*windowShotResult_);
                              }});
  t.add("panel", {2, 2,
                  [](const ScriptArgs& a) {
                    bool flag = false;
                    return scriptOnOff(a[1], flag) ? "" : "panel takes a title and on or off";
                  },
                  [this](const ScriptArgs& a, ScriptContext& ctx) {
                    for (const std::unique_ptr<Tool>& tool : tools_)
                      if (a[0] == tool->title()) {
                        bool open = false;
                        scriptOnOff(a[1], open);
                        panelOpening_[a[0]] = open;
                        return true;
                      }
                    return ctx.fail("no panel is titled '" + a[0] + "'");
                  }});
  t.add("autosave",
        {0, 0, nullptr, [this](const ScriptArgs&, ScriptContext& ctx) { return ctx.check(session_.autosaveNow()); }});
  t.add("expect", {3, 3,
                   [this](const ScriptArgs& a) -> std::string {
                     if (!script_.quantity(a[0])) return "unknown quantity '" + a[0] + "' to expect";
                     const std::string& op = a[1];
                     if (op != "<" && op != "<=" && op != ">" && op != ">=" && op != "==" && op != "!=")
                       return "the comparison is one of < <= > >= == !=";
                     double x = 0;
                     if (!scriptNumber(a[2], x)) return "the expected value is not a number";
                     return "";
                   },
                   [this](const ScriptArgs& a, ScriptContext& ctx) {
                     std::string why;
                     const std::optional<double> value = (*script_.quantity(a[0]))(why);
                     if (!value) return ctx.fail(why);
                     double want = 0;
                     scriptNumber(a[2], want);
                     if (compare(*value, a[1], want)) return true;
                     std::ostringstream s;
                     s.precision(10);
                     s << a[0] << " is " << *value << ", expected " << a[1] << " " << want;
                     return ctx.fail(s.str());
                   }});
  t.add("quit", {0, 0, nullptr, [](const ScriptArgs&, ScriptContext&) { return true; }});
  t.add("keymap", {1, 1,
                   [](const ScriptArgs& a) -> std::string {
                     KeymapPreset p;
                     return parseKeymapPreset(a[0], p) ? "" : "the keymap is spinpaint or blender";
                   },
                   [this](const ScriptArgs& a, ScriptContext& ctx) {
                     KeymapPreset p = KeymapPreset::SpinPaint;
                     parseKeymapPreset(a[0], p);
                     return ctx.check(setKeymap(p));
                   }});

  // Actions that scripts share with menus and keys: the same run, and an action that is not available fails
  // with what a key press would say ("nothing to undo").
  const std::pair<const char*, const char*> shared[] = {
      {"solve", "solve.run"}, {"cancel", "edit.cancel"},   {"undo", "edit.undo"},  {"redo", "edit.redo"},
      {"reset", "rho.reset"}, {"frame", "view.frame_all"}, {"help", "help.toggle"}};
  for (const auto& [name, action] : shared)
    t.add(name, {0, 0, nullptr, [this, action = std::string(action)](const ScriptArgs&, ScriptContext& ctx) {
                   if (actions_.run(action)) return true;
                   const std::string& why = actions_.unavailable(action);
                   return ctx.fail(why.empty() ? actions_.label(action) + " is not available now" : why);
                 }});

  // Any action by its id, and a key press by its text as the Help window shows it ("B", "Ctrl+Shift+S", "Num 1"),
  // looked up in the current preset: what the key would do in the window.
  t.add("action", {1, 1, nullptr, [this](const ScriptArgs& a, ScriptContext& ctx) {
                     if (!actions_.defined(a[0])) return ctx.fail("no action " + a[0]);
                     if (actions_.run(a[0])) return true;
                     const std::string& why = actions_.unavailable(a[0]);
                     return ctx.fail(why.empty() ? actions_.label(a[0]) + " is not available now" : why);
                   }});
  t.add("key", {1, 1, nullptr, [this](const ScriptArgs& a, ScriptContext& ctx) {
                  for (const KeyBinding& b : keymap(actions_))
                    if (a[0] == b.chord.text) {
                      handleKey(b.chord.key,
                                (b.chord.ctrl ? GLFW_MOD_CONTROL : 0) | (b.chord.shift ? GLFW_MOD_SHIFT : 0));
                      return true;
                    }
                  return ctx.fail("no key " + a[0] + " in the " + keymapPresetName(keymapPreset()) + " keymap");
                }});

  t.addQuantity("undo-depth",
                [this](std::string&) -> std::optional<double> { return static_cast<double>(undoDepth()); });
  t.addQuantity("redo-depth",
                [this](std::string&) -> std::optional<double> { return static_cast<double>(redoDepth()); });
  t.addQuantity("unsaved", [this](std::string&) -> std::optional<double> { return doc_.dirty ? 1 : 0; });
  t.addQuantity("faces", [this](std::string&) -> std::optional<double> { return doc_.info.nFaces; });
  t.addQuantity("vertices", [this](std::string&) -> std::optional<double> { return doc_.info.nVertices; });
}

} // namespace spin::app
