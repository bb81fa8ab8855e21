#pragma once
// The editor: one document (an OBJ mesh, its rho, the last solution), the solver thread, the camera and the
// draw options, and the ImGui panels around them.
//
// The document methods (openMesh, loadRhoImage, requestSolve, pollSolver, exportDeformed, ...) need no window:
// without a renderer they skip the GPU uploads, so a UI test can drive the editor with an ImGui context and no
// GL. drawUi() issues ImGui calls only; drawScene() and screenshot() need the GL context of the renderer.
// Nothing here calls exit(); failures are Status values, shown in the status line or, for a failed load, in a
// modal. Scene input comes from ImGui's IO (mouse) and from perform() (keys mapped by the platform layer).

#include "file_dialog.h"
#include "session.h"
#include "spin/brush.h"
#include "spin/bvh.h"

#include "spin/obj_io.h"
#include "spin/render/camera.h"
#include "spin/render/renderer.h"
#include "spin/rho_source.h"
#include "spin/solver_worker.h"
#include "spin/spin_solver.h"
#include "spin/status.h"
#include "spin/tri_mesh.h"

#include <Eigen/Core>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace spin::app {

// === Document

/// What the inspector shows of a loaded mesh (computed once per load).
struct MeshInfo {
  int nVertices = 0, nFaces = 0, nEdges = 0, nPolygons = 0;
  int nBoundaryLoops = 0, genus = 0, nComponents = 0, eulerCharacteristic = 0;
  int nUnusedVertices = 0; // `v` lines no face uses
  bool hasUV = false;
  std::string texturePath; // first non-empty map_Kd of the model, "" when none
  bool textureMissing = false;
  int nWarnings = 0; // of the OBJ reader
  double radius = 1; // of the bounding sphere about the bounding box's centre (rho x radius is dimensionless)
};

struct Document {
  std::string path; // "" until a mesh is loaded
  ObjModel model;
  std::shared_ptr<const TriMesh> mesh;
  std::uint64_t meshVersion = 0; // bumped by every successful load
  MeshInfo info;

  Eigen::VectorXd rho;               // #F painted rho per face (zeros without a rho source); the solver sees
                                     // rhoGain * rho (Editor::effectiveRho)
  Eigen::MatrixX3d deformed;         // #V by 3, the last good solution
  bool hasDeformed = false;          // deformed holds a solution of this mesh
  std::uint64_t shownGeneration = 0; // solver generation of `deformed`

  bool loaded() const { return mesh != nullptr; }
};

/// The last outcome shown (the positions live in Document::deformed).
struct SolveSummary {
  bool valid = false;
  std::uint64_t generation = 0;
  SpinResult result; // positions and lambda cleared
  SetupTimes setupTimes;
  bool solverRebuilt = false;
  double seconds = 0; // wall time of the job
  SpinOptions options;
};

enum class SurfaceMode { Original, Deformed, SideBySide };
const char* surfaceModeName(SurfaceMode mode);

// === Messages (Polyscope's levels; repeated messages are batched)

enum class MessageLevel { Info, Warning, Error };
struct Message {
  MessageLevel level = MessageLevel::Info;
  std::string text;
  int count = 1; // how many times in a row
};

// === Input from the platform layer

/// Keyboard shortcuts and menu commands; main.cpp maps keys onto these (see the Help window).
enum class Action {
  Solve,
  CancelSolve,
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
  AdjustBrushRadius, // F: the mouse sets the radius until a click (Esc or right click restores it)
  ResetRho,
  Undo,
  Redo,
  Quit
};

struct ScreenshotOptions {
  bool transparentBackground = false;
  int width = 0, height = 0; // pixels; 0 = the size of the scene view
};

struct EditorSettings {
  std::string recentFilesPath; // "" = keep the recent list in memory only
  bool autoSolve = true;       // solve after every edit of rho (a live preview while stroking)
  std::string recoveryPath;    // autosave target while there are unsaved changes; "" = no autosave
  double autosaveSeconds = 30; // at most this long between an edit and its autosave
};

/// Export in the original frame and units, or normalised: the bounding box centred at the origin and the
/// largest distance from that centre 1 (the same similarity for every vertex, so the shape is the same).
enum class ExportFrame { Original, Normalised };

class Editor {
public:
  explicit Editor(EditorSettings settings);
  ~Editor();
  Editor(const Editor&) = delete;
  Editor& operator=(const Editor&) = delete;

  // === GL (optional: without a renderer the editor runs headless)

  /// Takes the renderer of the current GL context and uploads the document to it.
  void attachRenderer(std::unique_ptr<render::Renderer> renderer);
  /// Destroys the renderer (call while its GL context is still current).
  void releaseRenderer();
  bool hasRenderer() const { return renderer_ != nullptr; }

  // === Document

  /// Loads an OBJ. On failure the previous document stays and a modal shows the message.
  Status openMesh(const std::string& path);
  /// Loads a grayscale rho image (any stb_image format); rho = (2 g - 1) * scale at the corners' UVs.
  /// On failure the previous rho stays.
  Status loadRhoImage(const std::string& path, double scale);
  /// Recomputes rho from the loaded image with another scale.
  Status setRhoScale(double scale);
  /// Forgets the rho image and the paint: rho = 0 (undoable).
  void clearRho();
  /// The global gain: the solver, the rho view and the exported rho see gain * the painted rho (undoable).
  /// rho is in units of 1 / length of the mesh file (a change of mean curvature per unit length, Sec. 4).
  Status setRhoGain(double gain);
  double rhoGain() const { return rhoGain_; }
  /// rhoGain * the painted rho: what the solver gets.
  Eigen::VectorXd effectiveRho() const;
  /// Submits the document to the solver thread (never blocks). @return its generation, 0 when nothing to solve.
  std::uint64_t requestSolve();
  void cancelSolve();
  /// Takes a finished outcome, if any, and shows it when it belongs to this mesh and is not older than what is
  /// shown. Call once per frame on the GL thread. @return true when the document changed.
  bool pollSolver();
  /// Reads rho from a per-face text file (one value per face); an undoable edit. On failure rho stays.
  Status importRhoFile(const std::string& path);
  /// Writes rho, one value per face (%.17g), atomically.
  Status exportRhoFile(const std::string& path);
  /// Writes rho as a grayscale PNG through the UVs (SpinXForm's mapping with the current scale: gray
  /// g = (rho / scale + 1) / 2), 8 or 16 bits, the size of the loaded rho image or 1024 x 1024. Reading it back
  /// as the rho image gives rho again (up to the pixels' resolution).
  Status exportRhoImage(const std::string& path, int bits = 16);
  /// The closest point of the original surface to p (scripted strokes are snapped with it).
  std::optional<Eigen::Vector3d> snapToSurface(const Eigen::Vector3d& p) const;
  bool& autoSolve() { return autoSolve_; }
  /// Writes the model with the deformed positions (unused `v` keep theirs), atomically: UVs, normals' indices,
  /// materials, groups and the face order as read; the MTL and the texture beside it when they are not there.
  Status exportDeformed(const std::string& path, ExportFrame frame = ExportFrame::Original);
  /// Opens a mesh (.obj) or a session (.spinpaint) by its extension.
  Status open(const std::string& path);
  /// Like open() from the UI: asks about unsaved changes first.
  void requestOpen(const std::string& path);

  // === Sessions (session.h), autosave and recovery
  Status saveSession(const std::string& path);
  /// Opens the session's mesh and restores rho, gain, brush, solver, camera and display. On failure nothing
  /// changes.
  Status openSession(const std::string& path);
  const std::string& sessionPath() const { return sessionPath_; }
  /// There are edits of rho that no session file holds.
  bool unsavedChanges() const { return dirty_; }
  /// Call once per frame: autosaves when due and reloads a rho image that changed on disk.
  void tick();
  /// Writes the recovery file now (when there are unsaved changes). @return its status.
  Status autosaveNow();
  /// A recovery file from an earlier run that did not end cleanly (offered in a modal).
  bool recoveryOffered() const { return recoveryOffered_; }
  /// Looks for a recovery file (call once at start); shows the offer when there is one.
  void checkForRecovery();
  /// Opens the recovery file as an unsaved document.
  Status recover();
  /// Deletes the recovery file.
  void discardRecovery();
  /// "Later": keeps the recovery file for the next start (or File > Recover); autosave never overwrites it.
  void postponeRecovery();
  /// Runs `then` now when there are no unsaved changes, else after the unsaved-changes prompt (Save, Don't
  /// save, Cancel). The platform layer routes the window's close button through perform(Action::Quit).
  void confirmThen(std::function<void()> then);
  bool unsavedPromptShown() const { return unsavedPrompt_ != nullptr; }
  /// Answers the unsaved-changes prompt (as its buttons do): 0 save, 1 don't save, 2 cancel.
  void answerUnsavedPrompt(int answer);
  /// Renders the scene (without the panels) offscreen and writes a PNG. Needs the renderer.
  Status screenshot(const std::string& path, const ScreenshotOptions& options);
  /// Opens dropped files: the first .obj as the mesh, an image as the rho image.
  void openDropped(const std::vector<std::string>& paths);

  // === View

  void frameAll();
  void setSurfaceMode(SurfaceMode mode) { surfaceMode_ = mode; }
  render::DrawOptions& drawOptions() { return drawOptions_; }
  render::OrbitCamera& camera() { return camera_; }
  SpinOptions& solveOptions() { return solveOptions_; }

  // === Frame

  /// Menus, panels, dialogs, modals (ImGui calls only).
  void drawUi();
  /// Orbit, pan, zoom and double-click picking from ImGui's mouse state, unless ImGui wants the mouse.
  void handleSceneInput();
  /// Draws the scene into the view left between the panels of a framebuffer of the given size (pixels).
  void drawScene(int framebufferWidth, int framebufferHeight);
  void perform(Action action);

  // === State for the platform layer and tests

  const Document& document() const { return doc_; }
  const SolveSummary& lastSolve() const { return lastSolve_; }
  const std::string& lastSolveError() const { return lastSolveError_; }
  const std::vector<Message>& messages() const { return messages_; }
  int errorCount() const { return errorCount_; }
  SolveProgress solveProgress() const { return worker_.progress(); }
  /// Called on the solver thread when an outcome is ready (the platform layer wakes its event loop).
  void setOnSolveOutcome(std::function<void()> callback) { worker_.setOnOutcome(std::move(callback)); }
  /// A solve is pending or running (or its outcome not polled yet).
  bool solving() const { return worker_.busy() || awaiting_ != 0; }
  /// Frames should keep coming (a solve runs, a drag is in progress).
  bool animating() const { return solving() || dragButton_ >= 0; }
  bool quitRequested() const { return quit_; }

  // === Painting rho (issue 4, first step): with the brush on, left-drag paints on the surface under the cursor
  /// The brush tool and its settings.
  bool& brushEnabled() { return brushEnabled_; }
  Brush& brush() { return brush_; }
  /// One dab at window coordinates (the surface under them, original or deformed view): updates rho, the
  /// renderer and submits a live-preview solve. @return false when nothing was hit. Needs a drawn scene.
  /// Dabs are spaced along the stroke's path (Brush::spacing); Ctrl inverts raise/lower, Shift smooths.
  bool paintAt(float windowX, float windowY);
  /// A dab at a point on (or near) the original surface, e.g. a scripted stroke in surface coordinates.
  bool paintAtSurface(const Eigen::Vector3d& point);
  /// Ends a stroke: the full, converged solve.
  void endStroke();
  bool stroking() const { return stroking_; }
  /// The surface point under window coordinates (original or deformed view), mapped to the original surface.
  std::optional<SurfaceHit> pick(float windowX, float windowY) const;

  // === History of rho (strokes, image loads, scale changes, clears), bounded in memory
  /// Restores rho as it was before the last edit (and solves). @return false when there is nothing to undo.
  bool undo();
  bool redo();
  std::size_t undoDepth() const { return undo_.size(); }
  std::size_t redoDepth() const { return redo_.size(); }
  static constexpr std::size_t kHistoryBytes = 512u << 20; // the oldest entries go first beyond this
  std::string windowTitle() const;
  const RecentFiles& recentFiles() const { return recent_; }
  const std::string& rhoImagePath() const { return rhoImagePath_; }
  double rhoScale() const { return rhoScale_; }
  SurfaceMode surfaceMode() const { return surfaceMode_; }
  bool loadErrorShown() const { return !loadError_.empty(); }

private:
  struct Rect {
    float x = 0, y = 0, w = 0, h = 0; // window coordinates (points), origin top-left
    bool contains(float px, float py) const { return px >= x && py >= y && px < x + w && py < y + h; }
  };

  void message(MessageLevel level, const std::string& text);
  void showLoadError(const std::string& text);
  Status recomputeRho();
  void uploadDocument();
  void boundsOf(bool deformed, Eigen::Vector3d& center, double& radius) const;
  std::vector<std::pair<render::Surface, render::Viewport>> sceneLayout(const render::Viewport& area) const;
  void pickOrbitCenter(float windowX, float windowY, int framebufferHeight);
  void afterDocumentEdit(); // auto-solve
  void showRho();           // the effective rho to the renderer
  bool strokeTo(const Eigen::Vector3d& point, int seedFace);
  void submitPreview();
  bool takeOutcome(); // pollSolver's part that shows a finished outcome
  bool previewInFlight_ = false, previewWanted_ = false;
  Brush strokeBrush() const; // the brush with the modifier keys applied

  // === ImGui pieces
  void drawMenuBar();
  void drawToolsPanel();
  void drawInspectorPanel();
  void drawStatusBar();
  void drawSolveSummary(bool detailed);
  void drawHelpWindow();
  void drawMessagesWindow();
  void drawModals();
  void drawDialogs();
  void drawSceneOverlay();
  void openDialog(int purpose);

  // === Document and solver
  Document doc_;
  SolverWorker worker_;
  std::uint64_t awaiting_ = 0; // generation submitted and not answered yet (0 = none)
  SpinOptions solveOptions_;
  SolveSummary lastSolve_;
  std::string lastSolveError_;
  bool autoSolve_ = true;
  double rhoGain_ = 1.0;
  double gainDragStart_ = 1.0;

  // rho source
  std::string rhoImagePath_;
  GrayImage rhoImage_;
  bool haveRhoImage_ = false;
  double rhoScale_ = 5.0;
  std::string rhoPathField_;

  // === View
  std::unique_ptr<render::Renderer> renderer_;
  render::OrbitCamera camera_;
  render::DrawOptions drawOptions_;
  SurfaceMode surfaceMode_ = SurfaceMode::Deformed;

  // === UI state
  RecentFiles recent_;
  FileDialog dialog_;
  int dialogPurpose_ = 0;
  ScreenshotOptions screenshotOptions_;
  int rhoImageBits_ = 16;
  bool exportNormalised_ = false;
  std::vector<Message> messages_;
  int errorCount_ = 0;
  std::string loadError_; // non-empty: the load-error modal is up
  bool openLoadErrorPopup_ = false;
  bool showTools_ = true, showInspector_ = true, showHelp_ = false, showMessages_ = false;
  bool quit_ = false;
  bool needsFrame_ = false;           // frame all once the view's size is known (after a load)
  bool frameOnFirstSolution_ = false; // after a load, until the user moves the camera
  float toolsWidth_ = 330.0f, inspectorWidth_ = 320.0f;
  Rect sceneRect_;                 // the 3-D view between the panels, set by drawUi()
  render::Viewport sceneViewport_; // the same in framebuffer pixels, set by drawScene()
  float framebufferScaleX_ = 1.0f, framebufferScaleY_ = 1.0f;
  int dragButton_ = -1; // mouse button of a drag that started in the scene, -1 = none
  bool dragPans_ = false;
  std::optional<std::pair<float, float>> pendingPick_; // window coordinates of a double-click
  bool brushEnabled_ = false;
  Brush brush_;
  std::unique_ptr<BrushPainter> painter_; // per mesh
  bool stroking_ = false;
  Brush stroke_; // the brush of the stroke in progress (modifiers applied at its start)
  StrokeSpacer spacer_;
  std::optional<Eigen::Vector3d> hover_; // the original-surface point under the cursor (brush on)
  // Ray casts for picking: built once per mesh, the deformed one refit lazily after a new solution.
  mutable TriangleBvh bvhOriginal_, bvhDeformed_;
  mutable bool bvhDeformedStale_ = true;
  void applyBrushRing(render::DrawOptions& o) const;
  bool adjustingRadius_ = false; // F: radius follows the mouse
  float adjustStartX_ = 0;
  double adjustStartRadius_ = 0;
  int framebufferHeight_ = 0;
  struct RhoState {
    Eigen::VectorXd rho;
    double gain = 1.0;
    double scale = 5.0;
  };
  std::vector<RhoState> undo_, redo_; // before each edit / after each undone edit
  RhoState currentRhoState() const { return {doc_.rho, rhoGain_, rhoScale_}; }
  void pushHistory();
  void restoreRho(RhoState state);

  // === Sessions
  Status adoptMesh(const std::string& path, ObjModel model, TriMesh mesh);
  SessionData sessionData() const;
  std::string sessionPath_;
  bool dirty_ = false;
  EditorSettings settings_;
  std::chrono::steady_clock::time_point editedAt_{}, autosavedAt_{};
  bool autosavePending_ = false; // edits since the last autosave
  bool wroteRecovery_ = false;   // this run wrote the recovery file (a clean exit removes it)
  bool recoveryOffered_ = false, openRecoveryPopup_ = false;
  bool recoveryHeld_ = false; // "Later": the earlier run's recovery file is kept and autosave stays off
  std::unique_ptr<std::function<void()>> unsavedPrompt_; // the action waiting on the prompt
  bool openUnsavedPopup_ = false;
  std::function<void()> afterSave_; // run when the Save dialog of the prompt saves
  // rho image watching
  std::filesystem::file_time_type rhoImageTime_{};
  std::chrono::steady_clock::time_point watchedAt_{};
  void markEdited();
};

} // namespace spin::app
