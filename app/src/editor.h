#pragma once
// The editor: the composition root of its parts and tools, and the face it shows to the platform layer
// (main.cpp), to scripts and to tests.
//
//   document.h           the mesh, rho, mask, solution, history and unsaved changes
//   solve_controller.h   requests to the solver thread, live previews, outcomes
//   viewport.h           camera, layout, picking, navigation, drawing
//   session_controller.h sessions, autosave, recovery, the unsaved-changes prompt
//   actions.h, keymap.h  what menus, keys and scripts can do, and the one key table
//   tools/*.h            one unit per tool or panel (panel, input, overlay, script commands)
//   panels/*.cpp         inspector, status bar, help, messages, modals, scene labels
//
// Nothing here needs a window: without a renderer the editor runs headless (the UI tests drive it with a bare
// ImGui context). Nothing calls exit(); failures are Status values shown in the status line or, for a failed
// load, in a modal.

#include "actions.h"
#include "dialogs.h"
#include "document.h"
#include "file_dialog.h"
#include "messages.h"
#include "preferences.h"
#include "script.h"
#include "session.h"
#include "session_controller.h"
#include "solve_controller.h"
#include "tool.h"
#include "viewport.h"

#include "spin/jobs/task_worker.h"
#include "spin/render/camera.h"
#include "spin/render/renderer.h"

#include <Eigen/Core>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace spin::app {

struct EditorSettings {
  std::string recentFilesPath; // "" = keep the recent list in memory only
  bool autoSolve = true;       // solve after every edit of rho (a live preview while stroking)
  std::string recoveryPath;    // autosave target while there are unsaved changes; "" = no autosave
  double autosaveSeconds = 30; // at most this long between an edit and its autosave
  std::string orderingCache;   // folder of the set-up's vertex-graph orderings (ordering_cache.h); "" = none
  std::string demoMesh;        // the bundled demo (File > Open demo); "" = none installed
  std::string demoRhoImage;    // its rho image, loaded with it
  std::string preferencesPath; // preferences.h: read at start, written when changed; "" = in memory only
  /// Tools besides the built-in ones, after them in the Tools panel: one line registers one,
  /// `settings.tools.push_back(makeTool<NameTool>);` (tool.h).
  std::vector<ToolFactory> tools;
};

class Editor : private SessionHost {
public:
  explicit Editor(EditorSettings settings);
  ~Editor() override;
  Editor(const Editor&) = delete;
  Editor& operator=(const Editor&) = delete;

  // === GL (optional: without a renderer the editor runs headless)
  /// Takes the renderer of the current GL context and uploads the document to it.
  void attachRenderer(std::unique_ptr<render::Renderer> renderer) { viewport_.attachRenderer(std::move(renderer)); }
  /// Destroys the renderer (call while its GL context is still current).
  void releaseRenderer() { viewport_.releaseRenderer(); }
  bool hasRenderer() const { return viewport_.hasRenderer(); }

  // === Frame
  /// Menus, panels, dialogs, modals (ImGui calls only).
  void drawUi();
  /// Tools' input (the brush), then orbit, pan, zoom and double-click, unless ImGui wants the mouse.
  void handleSceneInput();
  /// Draws the scene into the view left between the panels of a framebuffer of the given size (pixels).
  void drawScene(int framebufferWidth, int framebufferHeight);
  /// Uploads what changed in the document to the renderer (drawScene does it first; benchmarks time it alone).
  void uploadChanges() { viewport_.upload(); }
  /// A key press from the platform layer (GLFW key code and modifier bits), looked up in the keymap.
  /// @return whether the key is bound (it is then the view's, not ImGui's).
  bool handleKey(int key, int mods);
  /// Runs an action by its id (actions.h), as its key or menu item would. @return whether it ran
  bool perform(const std::string& action) { return actions_.run(action); }
  /// The actions of the editor and its tools, with their default keys.
  const ActionTable& actions() const { return actions_; }
  /// Takes a finished outcome, if any, and shows it (once per frame on the GL thread). @return true on a change
  bool pollSolver();
  /// Once per frame: tools' per-frame work (watchers, jobs) and autosave when due.
  void tick();

  // === Document
  /// Opens a mesh (.obj) or a session (.spinpaint) by its extension.
  Status open(const std::string& path);
  /// Like open() from the UI: asks about unsaved changes first, then opens in the background (openAsync).
  void requestOpen(const std::string& path);
  /// File > Open demo: the bundled demo mesh with its rho image (EditorSettings::demoMesh), as requestOpen.
  void openDemo();
  /// Opens a mesh or a session on a background thread (reading, checking, the picking structures); the document
  /// stays as it is, and the window keeps drawing, until the new one is ready and is adopted in one step. A
  /// newer open replaces a running one; Esc cancels. `then` runs after a successful open.
  void openAsync(const std::string& path, std::function<void()> then = nullptr);
  bool loading() const { return loadRequest_ != 0; } // an open is on its way (none after a cancel)
  void cancelLoading();
  /// Loads an OBJ. On failure the previous document stays and a modal shows the message.
  Status openMesh(const std::string& path);
  /// Opens dropped files: the first .obj or session as the document; an image asks whether it is the rho image
  /// or a displacement for a conformal bump (without a textured mesh it is the rho image).
  void openDropped(const std::vector<std::string>& paths);
  /// The question about a dropped image is up.
  bool dropQuestionShown() const { return !droppedImage_.empty(); }
  /// Answers it: 0 the rho image, 1 a displacement (bump), 2 cancel.
  void answerDropQuestion(int answer);
  /// Writes the model with the deformed positions (unused `v` keep theirs), atomically: UVs, normals' indices,
  /// materials, groups and the face order as read; the MTL and the texture beside it when they are not there.
  Status exportDeformed(const std::string& path, ExportFrame frame = ExportFrame::Original);
  /// The same from a snapshot, written on a background thread (the File menu's export: a million faces take
  /// seconds); the status line shows it and the messages its result.
  void exportDeformedAsync(const std::string& path, ExportFrame frame);
  bool exporting() const { return exporter_.busy(); }
  /// Renders the scene (without the panels) offscreen and writes a PNG. Needs the renderer.
  Status screenshot(const std::string& path, const ScreenshotOptions& options);
  /// A picture of the whole window, panels included, asked for by a script: the platform layer takes the path
  /// after drawing a frame, saves the window and reports the result.
  std::string takeWindowScreenshotRequest() { return std::exchange(windowShot_, std::string()); }
  void windowScreenshotDone(const Status& s);

  // rho: the document's (the rho source tool edits it: tool<RhoSourceTool>())
  double rhoGain() const { return doc_.gain; }
  Eigen::VectorXd effectiveRho() const { return doc_.effectiveRho(); }
  const std::string& rhoImagePath() const { return doc_.image.path; }
  double rhoScale() const { return doc_.image.scale; }

  // Solving
  std::uint64_t requestSolve() { return solve_.requestSolve(); }
  void cancelSolve() { solve_.cancel(); }
  bool& autoSolve() { return solve_.autoSolve(); }
  SpinOptions& solveOptions() { return solve_.options(); }
  const SolveSummary& lastSolve() const { return solve_.last(); }
  int previewsShown() const { return solve_.previewsShown(); }
  const std::string& lastSolveError() const { return solve_.lastError(); }
  SolveProgress solveProgress() const { return solve_.progress(); }
  /// Called on the solver thread when an outcome is ready (the platform layer wakes its event loop).
  void setOnSolveOutcome(std::function<void()> callback) { solve_.setOnOutcome(std::move(callback)); }
  /// A solve is pending or running (or its outcome not polled yet).
  bool solving() const { return solve_.solving(); }
  /// A live preview is in flight (a stroke goes on), not a converged solve.
  bool previewing() const { return solve_.live(); }
  /// A solve or a tool's job is running.
  bool busy() const;
  /// Frames should keep coming (a solve or a job runs, a drag is in progress).
  bool animating() const;

  // Picking (painting is the brush tool's: tool<BrushTool>())
  std::optional<SurfaceHit> pick(float windowX, float windowY) const { return viewport_.pick(windowX, windowY); }

  // History
  bool undo();
  bool redo();
  /// Repairs the open mesh (the file as read, with these options): one undoable step, kept in sessions.
  /// `inBackground`: on the loading thread, as an open (the window draws, Esc cancels); else at once.
  Status repairMesh(const RepairOptions& options, bool inBackground = false);
  std::size_t undoDepth() const { return doc_.history.undoDepth(); }
  std::size_t redoDepth() const { return doc_.history.redoDepth(); }
  static constexpr std::size_t kHistoryBytes = History::kBytes;

  // === Sessions, autosave and recovery
  Status saveSession(const std::string& path) { return session_.save(path); }
  Status openSession(const std::string& path) { return session_.open(path); }
  const std::string& sessionPath() const { return session_.path(); }
  bool unsavedChanges() const { return doc_.dirty; }
  Status autosaveNow() { return session_.autosaveNow(); }
  /// A background autosave is being written.
  bool autosaving() const { return session_.autosaving(); }
  bool recoveryOffered() const { return session_.recoveryOffered(); }
  void checkForRecovery() { session_.checkForRecovery(); }
  const std::string& offeredRecovery() const { return session_.offeredRecovery(); }
  const std::string& offeredDescription() const { return session_.offeredDescription(); }
  const std::string& recoveryPath() const { return session_.recoveryPath(); }
  Status recover() { return session_.recover(); }
  void discardRecovery() { session_.discardRecovery(); }
  void postponeRecovery() { session_.postponeRecovery(); }
  void confirmThen(std::function<void()> then) { session_.confirmThen(std::move(then)); }
  bool unsavedPromptShown() const { return session_.promptShown(); }
  /// Answers the unsaved-changes prompt (as its buttons do): 0 save, 1 don't save, 2 cancel.
  void answerUnsavedPrompt(int answer) { session_.answerPrompt(answer); }

  // === View
  void frameAll() { viewport_.frameAll(); }
  void setSurfaceMode(SurfaceMode mode) { viewport_.surfaceMode = mode; }
  SurfaceMode surfaceMode() const { return viewport_.surfaceMode; }
  render::DrawOptions& drawOptions() { return viewport_.draw; }
  render::OrbitCamera& camera() { return viewport_.camera; }
  const Viewport& viewport() const { return viewport_; }
  Viewport& viewport() { return viewport_; }

  // === State for the platform layer, scripts and tests
  const Document& document() const { return doc_; }
  const std::vector<Message>& messages() const { return messages_.all(); }
  int errorCount() const { return messages_.errorCount(); }
  bool quitRequested() const { return quit_; }
  /// Quitting: cancels the solve and any open, finishes every file being written (exports, the autosave) and
  /// removes this run's recovery file, as the destructor would. Returns whether the destructor would still wait
  /// for the solver thread (a factorisation cannot be interrupted: seconds at a million faces), when the caller
  /// may end the process instead: nothing is left to write.
  bool finishForExit();
  std::string windowTitle() const;
  const RecentFiles& recentFiles() const { return recent_; }
  bool helpShown() const { return showHelp_; }
  const Preferences& preferences() const { return preferences_; }
  /// Sets the keymap preset (keys, the view's mouse, the Help window) and saves the preferences.
  Status setKeymap(KeymapPreset preset);
  bool loadErrorShown() const { return messages_.alertShown(); }
  /// The sections of a session besides the document's: every tool's reader, by the tool's id (readSession).
  const SessionSchema& sessionSchema() const override { return sessionSchema_; }
  /// The commands and quantities scripts may use (the editor's and every tool's).
  const ScriptTable& scriptTable() const { return script_; }
  /// A tool by its type (nullptr when the editor has none): how tests, scripts and the editor reach a tool.
  template <typename T>
  T* tool() const {
    for (const std::unique_ptr<Tool>& t : tools_)
      if (T* found = dynamic_cast<T*>(t.get())) return found;
    return nullptr;
  }
  /// A tool by its id (Tool::id), or nullptr.
  Tool* tool(const std::string& id) const;

private:
  // SessionHost
  SessionData sessionData() const override;
  void applySession(SessionData session, PreparedMesh mesh) override;
  void askSessionPath(std::function<void(const std::string&)> then) override;

  void adopt(PreparedMesh mesh, bool keepHistory = false);
  void endStroke(); // a stroke in progress ends before the history moves or the mesh changes
  bool swapMesh(bool undo);
  void finishRepair(PreparedMesh repaired);
  void defineActions();
  void addScriptCommands();
  void drawMenuBar();
  void drawToolsPanel();
  void openMeshDialog();
  void openExportDialog();
  void openScreenshotDialog();
  void decorate(render::DrawOptions& options) const;
  void drawDropQuestion();
  void pollLoading();
  std::string loadingText() const;

  // === Parts (in construction order)
  Messages messages_;
  RecentFiles recent_;
  Document doc_;
  SolveController solve_;
  Viewport viewport_;
  Dialogs dialogs_;
  ActionTable actions_;
  SessionController session_;
  std::vector<std::unique_ptr<Tool>> tools_; // in the Tools panel's order
  std::vector<Tool*> inputOrder_;            // the same, by input priority (Tool::inputPriority)
  SessionSchema sessionSchema_;              // their sections of a session, by id (read on the loading thread)
  ScriptTable script_;
  TaskWorker loader_{true}; // opens meshes and sessions in the background (at a lower priority)
  struct Loaded;
  std::shared_ptr<Loaded> loading_;
  std::uint64_t loadRequest_ = 0;
  std::string loadingPath_;
  std::function<void()> afterLoad_;
  TaskWorker exporter_{true}; // writes exports in the background
  std::uint64_t exportRequest_ = 0;
  std::string exportingPath_;
  std::shared_ptr<std::vector<std::string>> exportWarnings_;
  void pollExport();
  /// The outcome of an export in the status line; what was left out of it also in a dialog.
  void reportExport(const std::string& path, const std::vector<std::string>& warnings, const std::string& error);
  /// The export's positions in the file's order (unused `v` keep theirs), in the chosen frame.
  std::vector<Eigen::Vector3d> exportPositions(ExportFrame frame) const;
  MeshWriteExtras exportExtras() const;

  // === UI state
  std::string demoMesh_, demoRhoImage_; // the bundled demo, "" when none is installed
  ScreenshotOptions screenshotOptions_;
  bool exportNormalised_ = false;
  std::string droppedImage_;                 // waiting for the answer to the drop question
  std::string windowShot_;                   // a window screenshot to save after the next frame
  std::map<std::string, bool> panelOpening_; // Tools panel headers to open or close on the next frame
  std::optional<Status> windowShotResult_;
  bool openDropPopup_ = false;
  bool showTools_ = true, showInspector_ = true, showHelp_ = false, showMessages_ = false;
  bool showPreferences_ = false;
  Preferences preferences_;
  std::string preferencesPath_;
  bool quit_ = false;
  float toolsWidth_ = 330.0f, inspectorWidth_ = 320.0f;
  bool inspectorCollapsed_ = false, layoutFitted_ = false; // the Inspector folded; the first frame's widths set
};

} // namespace spin::app
