#pragma once
// A tool (or panel) of the editor: a unit with its own panel in the Tools window, and where it needs them, its
// viewport input, its overlay, its script commands, its share of a session and its per-frame work. Tools see
// the editor's parts (the document, the solve controller, the viewport, the messages, the file dialog), not
// the editor, so each lives in its own file and a new one is added in one place (Editor::Editor).
//
// The models: Polyscope's structures that draw their own UI, MeshLib's state plugins (one file, its dialog, its
// viewport input), without their machinery.

#include "dialogs.h"
#include "document.h"
#include "messages.h"
#include "script.h"
#include "session.h"
#include "session_section.h"
#include "solve_controller.h"
#include "viewport.h"

#include "spin/render/renderer.h"

#include <functional>
#include <memory>
#include <string>

struct ImGuiIO;

namespace spin::app {

class ActionTable;

/// The parts of the editor a tool works with.
struct EditorParts {
  Document& document;
  SolveController& solve;
  Viewport& viewport;
  Messages& messages;
  Dialogs& dialogs;
  ActionTable& actions;
};

/// The mouse over the scene this frame.
struct SceneInput {
  const ImGuiIO& io;
  bool overScene = false;      // the cursor is over the 3-D view and ImGui does not want the mouse
  bool cameraDragging = false; // a camera drag that started in the scene is in progress
};

class Tool {
public:
  explicit Tool(EditorParts parts) : parts_(parts) {}
  virtual ~Tool() = default;
  Tool(const Tool&) = delete;
  Tool& operator=(const Tool&) = delete;

  /// The tool's id: its section of a session ("tools": {"<id>": {...}}) and, by custom, the first part of its
  /// actions' ids ("brush.toggle"). Lower case, unique among the tools.
  virtual const char* id() const = 0;
  /// The panel's header in the Tools window.
  virtual const char* title() const = 0;
  /// Whether the panel starts open.
  virtual bool openByDefault() const { return false; }
  /// The panel's widgets (inside its header; ImGui calls only).
  virtual void drawPanel() = 0;
  /// Tools with a higher priority see scene input first (default 0, in the Tools panel's order).
  virtual int inputPriority() const { return 0; }
  /// Scene input before the camera gets it. @return true when the tool used it (the camera does not move)
  virtual bool handleSceneInput(const SceneInput&) { return false; }
  /// Esc: ends an interaction in progress (a radius drag, a preview). @return true when there was one
  virtual bool cancelInteraction() { return false; }
  /// What the tool adds to the scene's drawing: overlays (circles on the surface, translucent surfaces, the face
  /// tint) and lines.
  virtual void decorate(render::DrawOptions&) const {}
  /// 2-D marks over the scene (ImGui's background draw list).
  virtual void drawSceneOverlay() {}
  /// Items the tool adds to a menu of the menu bar ("File", "View").
  virtual void drawMenuItems(const char* /*menu*/) {}
  /// Script commands and `expect` quantities of the tool.
  virtual void addScriptCommands(ScriptTable&) {}
  /// Once per frame on the UI thread (watchers, background jobs, playing flows).
  virtual void update() {}
  /// A new document mesh (the tool drops what belonged to the old one).
  virtual void meshChanged() {}
  /// The tool's share of a session: the fields of its section (a JSON object; none written, no section).
  virtual void saveSession(nlohmann::json& /*section*/) const {}
  /// Reads the tool's section (session_section.h): checks each field through `in`, which keeps the first
  /// problem, and returns what applies it once every section has read well (nullptr: nothing). It may run on
  /// the loading thread: it reads `in` only, never the tool's state, which only the returned function changes.
  /// A section the file does not have reads as empty (the defaults).
  virtual SessionRestore restoreSession(SessionIn& /*in*/) { return nullptr; }
  /// Work in progress that needs frames to keep coming (and that a script's `wait` waits for).
  virtual bool busy() const { return false; }
  /// A running job's stage and progress for the status line ("" when none).
  virtual std::string jobText() const { return ""; }

  /// Whether the tool's panel was open in the last frame drawn (the editor sets it).
  bool panelOpen() const { return panelOpen_; }
  void setPanelOpen(bool open) { panelOpen_ = open; }

protected:
  EditorParts parts_;
  bool panelOpen_ = false;
};

/// Makes a tool for the editor (EditorSettings::tools).
using ToolFactory = std::function<std::unique_ptr<Tool>(EditorParts)>;
template <typename T>
std::unique_ptr<Tool> makeTool(EditorParts parts) {
  return std::make_unique<T>(parts);
}

} // namespace spin::app
