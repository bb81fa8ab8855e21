#pragma once
// Actions: what menus, keys, scripts and buttons can ask the editor to do, each with a string id ("brush.toggle",
// "view.front", "file.open_mesh", "edit.undo"), a label, a test of whether it is available now, what it does and
// its default keys (Blender's operators, without the machinery). Whoever runs an action declares it: the editor
// its own (file, edit, solve), each tool its own in its constructor, so a new tool with a key touches no list
// here. The keymap (keymap.h) binds the keys of the current preset to ids; menus draw actions with their
// shortcut and grey them out when they are not available (menuItem in keymap.h); the Help window lists the
// actions that have keys.
//
// Ids are "<part>.<verb>", lower case with underscores: the part names the tool ("brush", "boundary", "rho") or
// the editor's menu ("file", "edit", "view", "solve", "help") the action belongs to.

#include <functional>
#include <map>
#include <string>
#include <vector>

namespace spin::app {

/// A key with its modifiers, as the keymap matches it, and as the Help window and menus show it.
struct KeyChord {
  int key = 0;           // GLFW_KEY_* (keys.h; the files that declare keys include it)
  bool ctrl = false;     // Ctrl held
  bool shift = false;    // Shift held (with Ctrl; plain keys ignore Shift)
  const char* text = ""; // as shown: "Ctrl+Shift+S"
};

struct ActionSpec {
  std::string label;             // for menus
  std::function<bool()> enabled; // nullptr: always
  std::function<void()> run;
  std::string unavailable = {};    // what a key press says while the action is not enabled ("nothing to undo")
  std::vector<KeyChord> keys = {}; // the default keys (every preset has them; keymap.cpp's presets add more)
  std::string help = {};           // the Help window's line for the keys ("" for the label)
};

class ActionTable {
public:
  /// Declares an action; an id is declared once (a second declaration is a programming error).
  void define(const std::string& id, ActionSpec spec);
  /// Runs the action when it is defined and enabled. @return whether it ran
  bool run(const std::string& id) const;
  bool enabled(const std::string& id) const;
  bool defined(const std::string& id) const { return specs_.count(id) != 0; }
  const std::string& label(const std::string& id) const;
  /// What to say when the action was asked for while not enabled ("" for nothing).
  const std::string& unavailable(const std::string& id) const;
  /// The action's spec, or null when no action has the id.
  const ActionSpec* find(const std::string& id) const;
  /// Every id, in the order declared (the editor's, then the tools' in the Tools panel's order).
  const std::vector<std::string>& ids() const { return order_; }

private:
  std::map<std::string, ActionSpec> specs_;
  std::vector<std::string> order_;
};

} // namespace spin::app
