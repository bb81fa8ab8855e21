#pragma once
// Actions: what menus, keys, scripts and buttons can ask the editor to do, each with a label, a test of whether
// it is available now and what it does (Blender's operators, without the machinery). The keymap (keymap.h)
// binds keys to them; menus draw them with their shortcut and grey them out when they are not available
// (menuItem in keymap.h, which knows both).

#include <functional>
#include <map>
#include <string>

namespace spin::app {

enum class Action {
  Solve,
  CancelSolve, // Esc: ends the innermost interaction (a radius drag, ...) first, else cancels the solve
  FrameAll,
  ToggleOrthographic,
  ToggleWireframe,
  CycleSurface,
  OpenMeshDialog,
  OpenRhoDialog,
  ExportDialog,
  OpenSessionDialog,
  SaveSession, // to the session's file, or a dialog when there is none yet
  SaveSessionAs,
  ScreenshotDialog,
  ToggleHelp,
  ToggleBrush,
  BrushSmaller,
  BrushLarger,
  AdjustBrushRadius,   // F: the mouse sets the radius until a click (Esc or right click restores it)
  AdjustBrushStrength, // Blender's Shift+F: the same for the strength
  ViewFront,           // the numpad views: Num 1, 3, 7 and with Ctrl the opposite side
  ViewBack,
  ViewRight,
  ViewLeft,
  ViewTop,
  ViewBottom,
  ResetRho,
  ToggleBoundaryHandles, // H: mouse editing of the boundary's handles
  DeleteBoundaryHandle,  // Delete: the selected handle
  Undo,
  Redo,
  Quit
};

struct ActionSpec {
  std::string label;             // for menus
  std::function<bool()> enabled; // nullptr: always
  std::function<void()> run;
  std::string unavailable = {}; // what a key press says while the action is not enabled ("nothing to undo")
};

class ActionTable {
public:
  void define(Action action, ActionSpec spec) { specs_[action] = std::move(spec); }
  /// Runs the action when it is defined and enabled. @return whether it ran
  bool run(Action action) const;
  bool enabled(Action action) const;
  const std::string& label(Action action) const;
  /// What to say when the action was asked for while not enabled ("" for nothing).
  const std::string& unavailable(Action action) const;

private:
  std::map<Action, ActionSpec> specs_;
};

} // namespace spin::app
