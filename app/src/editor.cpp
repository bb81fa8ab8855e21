#include "editor.h"

#include "keymap.h"
#include "keys.h"
#include "tools/boundary_tool.h"
#include "tools/brush_tool.h"
#include "tools/bump_tool.h"
#include "tools/display_panel.h"
#include "tools/filters_tool.h"
#include "tools/flow_tool.h"
#include "tools/mask_tool.h"
#include "tools/mesh_problems_tool.h"
#include "tools/projection_tool.h"
#include "tools/rho_source_tool.h"
#include "tools/solver_panel.h"
#include "tools/spectrum_tool.h"
#include "ui_widgets.h"

#include "spin/base/atomic_write.h"

#include <imgui.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <thread>

namespace fs = std::filesystem;

namespace spin::app {

Editor::Editor(EditorSettings settings)
    : recent_(settings.recentFilesPath), solve_(doc_, messages_, settings.autoSolve), viewport_(doc_, messages_),
      session_(settings.recoveryPath, settings.autosaveSeconds, doc_, messages_, recent_, *this),
      demoMesh_(settings.demoMesh), demoRhoImage_(settings.demoRhoImage) {
  const Status s = recent_.load();
  if (!s.ok()) messages_.warning(s.message);
  preferencesPath_ = settings.preferencesPath;
  if (!preferencesPath_.empty()) {
    const Status p = loadPreferences(preferencesPath_, preferences_);
    if (!p.ok()) messages_.warning(p.message + " (the defaults are used)");
  }
  setKeymapPreset(preferences_.keymap);
  if (!settings.orderingCache.empty())
    solve_.setOrderingCache(std::make_shared<const OrderingCache>(settings.orderingCache));
  defineActions();
  const EditorParts parts{doc_, solve_, viewport_, messages_, dialogs_, actions_};
  // The Tools panel, in order. A new tool is one line here (and its files).
  tools_.push_back(std::make_unique<MeshProblemsTool>(
      parts, [this](const RepairOptions& o, bool inBackground) { return repairMesh(o, inBackground); }));
  tools_.push_back(std::make_unique<RhoSourceTool>(parts));
  tools_.push_back(std::make_unique<BrushTool>(parts));
  tools_.push_back(std::make_unique<MaskTool>(parts, *tool<BrushTool>()));
  tools_.push_back(std::make_unique<FiltersTool>(parts));
  tools_.push_back(std::make_unique<BumpTool>(parts));
  tools_.push_back(std::make_unique<ProjectionTool>(parts));
  tools_.push_back(std::make_unique<FlowTool>(parts));
  tools_.push_back(std::make_unique<SpectrumTool>(parts));
  tools_.push_back(std::make_unique<BoundaryTool>(parts));
  tools_.push_back(std::make_unique<SolverPanel>(parts));
  tools_.push_back(std::make_unique<DisplayPanel>(parts));
  for (const ToolFactory& make : settings.tools) tools_.push_back(make(parts)); // registered from outside
  addScriptCommands();
  for (const std::unique_ptr<Tool>& t : tools_) {
    t->addScriptCommands(script_);
    inputOrder_.push_back(t.get());
  }
  for (const std::unique_ptr<Tool>& t : tools_) {
    Tool* tool = t.get();
    SPIN_ASSERT(this->tool(tool->id()) == tool, "tool ids are unique");
    sessionSchema_.sections.emplace_back(tool->id(), [tool](SessionIn& in) { return tool->restoreSession(in); });
  }
  std::stable_sort(inputOrder_.begin(), inputOrder_.end(),
                   [](const Tool* a, const Tool* b) { return a->inputPriority() > b->inputPriority(); });
}

Editor::~Editor() = default;

Tool* Editor::tool(const std::string& id) const {
  for (const std::unique_ptr<Tool>& t : tools_)
    if (id == t->id()) return t.get();
  return nullptr;
}

void Editor::endStroke() {
  if (BrushTool* brush = tool<BrushTool>(); brush->stroking()) brush->endStroke();
}

bool Editor::finishForExit() {
  solve_.cancel();
  loader_.cancelAll();
  while (exporter_.busy()) {
    if (std::optional<TaskWorker::Finished> f = exporter_.takeFinished(); f && !f->error.empty())
      std::fprintf(stderr, "spinpaint: export: %s\n", f->error.c_str());
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  session_.finish();
  return solve_.shutdownWouldWait();
}

std::string Editor::windowTitle() const {
  if (!doc_.loaded()) return "SpinPaint";
  const std::string name = session_.path().empty() ? fileName(doc_.path) : fileName(session_.path());
  return std::string(doc_.dirty ? "* " : "") + "SpinPaint - " + name;
}

bool Editor::busy() const {
  if (solve_.solving() || loader_.busy() || exporter_.busy()) return true;
  for (const std::unique_ptr<Tool>& t : tools_)
    if (t->busy()) return true;
  return false;
}

bool Editor::animating() const {
  return busy() || viewport_.dragging();
}

// === Actions

void Editor::defineActions() {
  ActionTable& a = actions_;
  const auto loaded = [this] { return doc_.loaded(); };
  a.define("solve.run", {"Solve",
                         loaded,
                         [this] { solve_.requestSolve(); },
                         "nothing to solve: open a mesh first",
                         {{GLFW_KEY_SPACE, false, false, "Space"}},
                         "solve"});
  a.define("edit.cancel", {"Cancel",
                           nullptr,
                           [this] {
                             if (loading()) return cancelLoading();
                             for (const std::unique_ptr<Tool>& t : tools_)
                               if (t->cancelInteraction()) return; // Esc ends the innermost interaction
                             if (showHelp_ && !solve_.solving()) {
                               showHelp_ = false; // then the Help window
                               return;
                             }
                             solve_.cancel();
                           },
                           "",
                           {{GLFW_KEY_ESCAPE, false, false, "Esc"}},
                           "cancel the solve (or the radius drag)"});
  a.define("edit.undo", {"Undo",
                         [this] { return doc_.loaded() && (doc_.history.undoDepth() > 0 || doc_.anyPreviewOpen()); },
                         [this] { undo(); },
                         "nothing to undo",
                         {{GLFW_KEY_Z, true, false, "Ctrl+Z"}},
                         "undo the last edit"});
  a.define("edit.redo", {"Redo",
                         [this] { return doc_.loaded() && doc_.history.redoDepth() > 0; },
                         [this] { redo(); },
                         "nothing to redo",
                         {{GLFW_KEY_Y, true, false, "Ctrl+Y"}, {GLFW_KEY_Z, true, true, "Ctrl+Shift+Z"}},
                         "redo"});
  a.define("file.open_mesh", {"Open...",
                              nullptr,
                              [this] { openMeshDialog(); },
                              "",
                              {{GLFW_KEY_O, true, false, "Ctrl+O"}},
                              "open a mesh or a session"});
  a.define("file.open_session", {"Open session...", nullptr, [this] { openMeshDialog(); }});
  a.define("file.save_session", {"Save session",
                                 loaded,
                                 [this] { session_.saveOrAsk(); },
                                 "",
                                 {{GLFW_KEY_S, true, false, "Ctrl+S"}},
                                 "save the session"});
  a.define("file.save_session_as",
           {"Save session as...",
            loaded,
            [this] { askSessionPath([this](const std::string& p) { shownToUser(session_.save(p)); }); },
            "",
            {{GLFW_KEY_S, true, true, "Ctrl+Shift+S"}},
            "save the session as ..."});
  a.define("file.export", {"Export deformed OBJ...",
                           [this] { return doc_.hasDeformed; },
                           [this] { openExportDialog(); },
                           "nothing to export yet: solve first",
                           {{GLFW_KEY_E, true, false, "Ctrl+E"}},
                           "export the deformed OBJ"});
  a.define("file.screenshot", {"Screenshot...",
                               [this] { return viewport_.hasRenderer(); },
                               [this] { openScreenshotDialog(); },
                               "screenshots need a window",
                               {{GLFW_KEY_P, true, false, "Ctrl+P"}, {GLFW_KEY_F12, false, false, "F12"}},
                               "screenshot"});
  a.define("help.toggle", {"Keys and mouse",
                           nullptr,
                           [this] { showHelp_ = !showHelp_; },
                           "",
                           {{GLFW_KEY_F1, false, false, "F1"}},
                           "this window"});
  a.define("file.quit", {"Quit",
                         nullptr,
                         [this] { session_.confirmThen([this] { quit_ = true; }); },
                         "",
                         {{GLFW_KEY_Q, true, false, "Ctrl+Q"}},
                         "quit"});
}

bool Editor::handleKey(int key, int mods) {
  const std::optional<std::string> action = actionForKey(actions_, key, mods);
  if (!action) return false;
  if (!actions_.run(*action) && !actions_.unavailable(*action).empty()) messages_.info(actions_.unavailable(*action));
  return true;
}

Status Editor::setKeymap(KeymapPreset preset) {
  preferences_.keymap = preset;
  setKeymapPreset(preset);
  if (preferencesPath_.empty()) return Status::success();
  const Status s = savePreferences(preferencesPath_, preferences_);
  if (!s.ok()) messages_.warning("the preferences were not saved: " + s.message);
  return s;
}

// === Frame

bool Editor::pollSolver() {
  const std::uint64_t before = doc_.deformedRevision;
  const bool changed = solve_.poll();
  if (doc_.deformedRevision != before && doc_.hasDeformed) viewport_.solutionShown();
  return changed;
}

void Editor::tick() {
  pollLoading();
  pollExport();
  for (const std::unique_ptr<Tool>& t : tools_) t->update();
  session_.tick(doc_.liveEdit || doc_.anyPreviewOpen());
}

void Editor::handleSceneInput() {
  ImGuiIO& io = ImGui::GetIO();
  viewport_.setFramebufferScale(io.DisplayFramebufferScale.x, io.DisplayFramebufferScale.y);
  const bool overScene = !io.WantCaptureMouse && viewport_.sceneRect().contains(io.MousePos.x, io.MousePos.y);
  // A click in the view takes the keyboard back from any panel's widget (a text field keeps no focus there).
  if (overScene && (ImGui::IsMouseClicked(0) || ImGui::IsMouseClicked(1) || ImGui::IsMouseClicked(2)))
    ImGui::SetWindowFocus(nullptr);
  const SceneInput input{io, overScene, viewport_.dragging()};
  for (Tool* t : inputOrder_)
    if (t->handleSceneInput(input)) return;
  viewport_.navigate(io, overScene);
}

void Editor::decorate(render::DrawOptions& options) const {
  for (const std::unique_ptr<Tool>& t : tools_) t->decorate(options);
}

void Editor::drawScene(int framebufferWidth, int framebufferHeight) {
  viewport_.drawScene(framebufferWidth, framebufferHeight, [this](render::DrawOptions& o) { decorate(o); });
}

// === Document

Status Editor::open(const std::string& path) {
  return isSessionPath(path) ? session_.open(path) : openMesh(path);
}

void Editor::requestOpen(const std::string& path) {
  session_.confirmThen([this, path] { openAsync(path); });
}

void Editor::openDemo() {
  if (demoMesh_.empty()) return;
  session_.confirmThen([this] {
    openAsync(demoMesh_, [this] {
      if (!demoRhoImage_.empty())
        warnOnFailure(messages_, tool<RhoSourceTool>()->loadImage(demoRhoImage_, 5.0, false)); // run.sh's scale
    });
  });
}

/// What a background open hands to the UI thread.
struct Editor::Loaded {
  bool session = false;
  bool repair = false; // a repair of the open mesh (repairMesh in the background)
  Status status;
  SessionData data;
  PreparedMesh mesh;
};

void Editor::openAsync(const std::string& path, std::function<void()> then) {
  auto result = std::make_shared<Loaded>();
  result->session = isSessionPath(path);
  loadingPath_ = absoluteOrSame(path);
  afterLoad_ = std::move(then);
  loading_ = result;
  loadRequest_ =
      loader_.submit([path, result, &schema = sessionSchema_](const CancelToken& cancel, TaskProgress& progress) {
        const auto stage = [&](const char* name) {
          progress.set(0.0, name);
          return !cancel.cancelled();
        };
        result->status = result->session ? SessionController::prepare(path, schema, result->data, result->mesh, stage)
                                         : prepareMesh(path, result->mesh, stage);
        return std::string();
      });
  messages_.info("opening " + fileName(path) + "...");
}

void Editor::cancelLoading() {
  if (!loading()) return;
  loader_.cancelAll();
  loadRequest_ = 0;
  loading_.reset();
  afterLoad_ = nullptr;
  messages_.info("opening " + fileName(loadingPath_) + " cancelled: the document stays as it was");
}

std::string Editor::loadingText() const {
  if (!loading()) return "";
  const char* stage = loader_.progress().stage();
  return (loading_ && loading_->repair ? "repairing " : "opening ") + fileName(loadingPath_) + ": " +
         (stage ? stage : "waiting") + "... " + format("%.1f s", loader_.elapsedSeconds()) + " (Esc cancels)";
}

void Editor::pollLoading() {
  std::optional<TaskWorker::Finished> done = loader_.takeFinished();
  if (!done || done->generation != loadRequest_ || !loading_) return;
  const std::shared_ptr<Loaded> result = std::move(loading_);
  loadRequest_ = 0;
  std::function<void()> then = std::move(afterLoad_);
  afterLoad_ = nullptr;
  const Status& s = result->status;
  if (s.code == StatusCode::Cancelled) return;
  if (!s.ok()) {
    // The previous document stays as it was.
    messages_.error(s.message);
    messages_.alert(s.message);
    std::error_code ec;
    if (!fs::exists(loadingPath_, ec)) warnOnFailure(messages_, recent_.remove(loadingPath_));
    return;
  }
  if (result->repair) {
    finishRepair(std::move(result->mesh));
  } else if (result->session) {
    session_.finishOpen(loadingPath_, std::move(result->data), std::move(result->mesh));
  } else {
    session_.forgetPath();
    adopt(std::move(result->mesh));
  }
  if (then) then();
}

Status Editor::openMesh(const std::string& path) {
  PreparedMesh prepared;
  const Status s = prepareMesh(path, prepared);
  if (!s.ok()) {
    // The previous document stays as it was.
    messages_.error(s.message);
    messages_.alert(s.message);
    std::error_code ec;
    if (!fs::exists(path, ec)) warnOnFailure(messages_, recent_.remove(path));
    return s;
  }
  session_.forgetPath();
  adopt(std::move(prepared));
  return Status::success();
}

void Editor::adopt(PreparedMesh prepared, bool keepHistory) {
  solve_.meshChanged(); // a solve of the old mesh must not land on the new one
  const std::vector<std::string> warnings = std::move(prepared.warnings);
  doc_.adopt(std::move(prepared), keepHistory);
  for (const std::unique_ptr<Tool>& t : tools_) t->meshChanged();
  for (const std::string& w : warnings) messages_.warning(w);
  const Status r = doc_.recomputeRhoFromImage();
  if (!r.ok()) messages_.warning(r.message);
  if (keepHistory) { // a repair or its undo: the same model, the camera stays; the caller says what happened
    const render::OrbitCamera camera = viewport_.camera;
    viewport_.meshChanged();
    viewport_.camera = camera;
    viewport_.keepCamera();
    return;
  }
  viewport_.meshChanged();
  const Status recent = recent_.add(doc_.path);
  if (!recent.ok()) messages_.warning(recent.message);
  messages_.info("opened " + fileName(doc_.path) + ": " + std::to_string(doc_.info.nVertices) + " vertices, " +
                 std::to_string(doc_.info.nFaces) + " faces" +
                 (doc_.info.nComponents > 1 ? " in " + std::to_string(doc_.info.nComponents) + " parts" : ""));
  if (!doc_.mesh->solvable()) panelOpening_["Mesh problems"] = true;
  if (!doc_.mesh->solvable())
    messages_.warning(fileName(doc_.path) + " opens, but painting and solving wait for a repair: " +
                      doc_.mesh->problems.summary() + " (Mesh problems panel)");
  // No solve: opening asks for none (a solve of rho = 0 would spend a whole set-up to give the input back; see
  // docs/decisions.md, "Opening starts no solve"); auto-solve starts with the first edit, Space solves what the
  // file or its rho image gives.
}

void Editor::openDropped(const std::vector<std::string>& paths) {
  bool meshOpened = false;
  for (const std::string& p : paths) {
    if (isMeshPath(p) || isSessionPath(p)) {
      if (meshOpened) {
        messages_.warning("one mesh at a time: ignored " + fileName(p));
        continue;
      }
      requestOpen(p);
      meshOpened = true;
    } else if (isImagePath(p)) {
      if (doc_.loaded() && doc_.mesh->hasUV && droppedImage_.empty()) {
        droppedImage_ = p; // the question: rho image or displacement?
        openDropPopup_ = true;
      } else {
        shownToUser(tool<RhoSourceTool>()->loadImage(p, doc_.image.scale));
      }
    } else {
      messages_.warning("cannot open " + fileName(p) + ": drop a mesh (.obj .ply .stl .off .gltf .glb) or a ρ image");
    }
  }
}

void Editor::windowScreenshotDone(const Status& s) {
  windowShotResult_ = s;
  if (!s.ok()) messages_.error(s.message);
}

void Editor::answerDropQuestion(int answer) {
  const std::string path = std::move(droppedImage_);
  droppedImage_.clear();
  if (answer == 0) shownToUser(tool<RhoSourceTool>()->loadImage(path, doc_.image.scale));
  if (answer == 1) shownToUser(tool<BumpTool>()->loadImage(path));
}

// === History

bool Editor::undo() {
  if (!doc_.loaded() || (doc_.history.undoDepth() == 0 && !doc_.anyPreviewOpen())) return false;
  endStroke();
  const DocumentState* next = doc_.history.nextUndo();
  if (!doc_.anyPreviewOpen() && next && next->mesh) return swapMesh(true);
  if (!doc_.undo()) return false;
  solve_.requestSolve();
  return true;
}

bool Editor::redo() {
  if (!doc_.loaded() || doc_.history.redoDepth() == 0) return false;
  endStroke();
  const DocumentState* next = doc_.history.nextRedo();
  if (!doc_.anyPreviewOpen() && next && next->mesh) return swapMesh(false);
  if (!doc_.redo()) return false;
  solve_.requestSolve();
  return true;
}

// A repair's undo or redo: the mesh of the other side of it comes back from the history whole (no re-reading),
// with the rest of its state.
bool Editor::swapMesh(bool undo) {
  DocumentState current = doc_.state();
  current.mesh = std::make_shared<PreparedMesh>(doc_.takeMesh());
  std::optional<DocumentState> s = undo ? doc_.history.undo(std::move(current)) : doc_.history.redo(std::move(current));
  SPIN_ASSERT(s && s->mesh, "a repair's step holds its mesh");
  PreparedMesh mesh = std::move(*s->mesh);
  s->mesh.reset();
  adopt(std::move(mesh), true);
  doc_.restore(std::move(*s));
  solve_.requestSolve();
  return true;
}

Status Editor::repairMesh(const RepairOptions& options, bool inBackground) {
  if (!doc_.loaded()) return Status::invalid("no mesh to repair");
  // The repair is made on the file as read (so a session can make it again), not on an earlier repair.
  if (inBackground) { // read, repaired and prepared on the loading thread; the window keeps drawing (Esc cancels)
    auto result = std::make_shared<Loaded>();
    result->repair = true;
    loadingPath_ = doc_.path;
    afterLoad_ = nullptr;
    loading_ = result;
    loadRequest_ =
        loader_.submit([path = doc_.path, options, result](const CancelToken& cancel, TaskProgress& progress) {
          const auto stage = [&](const char* name) {
            progress.set(0.0, name);
            return !cancel.cancelled();
          };
          result->status = prepareMesh(path, result->mesh, stage, options);
          return std::string();
        });
    messages_.info("repairing " + fileName(doc_.path) + "...");
    return Status::success();
  }
  PreparedMesh repaired;
  const Status s = prepareMesh(doc_.path, repaired, nullptr, options);
  if (!s.ok()) {
    messages_.error("repair: " + s.message);
    return s;
  }
  finishRepair(std::move(repaired));
  return Status::success();
}

void Editor::finishRepair(PreparedMesh repaired) {
  endStroke();
  if (doc_.anyPreviewOpen()) doc_.applyPreview();
  DocumentState before = doc_.state();
  before.mesh = std::make_shared<PreparedMesh>(doc_.takeMesh());
  doc_.history.push(std::move(before));
  const RepairReport report = repaired.repairReport;
  const std::string left = repaired.mesh->problems.summary();
  adopt(std::move(repaired), true);
  std::string done;
  for (const std::string& line : report.lines()) done += (done.empty() ? "" : "; ") + line;
  messages_.info("repaired " + fileName(doc_.path) + ": " + (done.empty() ? "nothing to repair" : done));
  if (!left.empty()) messages_.warning("still to repair: " + left);
  solve_.requestSolve();
}

// === Sessions

SessionData Editor::sessionData() const {
  SessionData d;
  d.meshPath = doc_.path;
  d.nVertices = doc_.mesh ? doc_.mesh->nVertices() : 0;
  d.nFaces = doc_.mesh ? doc_.mesh->nFaces() : 0;
  d.rho = doc_.rho.size() == d.nFaces ? doc_.rho : Eigen::VectorXd::Zero(d.nFaces);
  d.rhoGain = doc_.gain;
  if (doc_.mask.size() == d.nFaces) d.mask = doc_.mask;
  d.rhoImagePath = doc_.image.loaded ? doc_.image.path : std::string();
  d.rhoScale = doc_.image.scale;
  d.repair = doc_.repair;
  for (const std::unique_ptr<Tool>& t : tools_) {
    nlohmann::json section = nlohmann::json::object();
    t->saveSession(section);
    if (!section.empty()) d.tools[t->id()] = std::move(section);
  }
  return d;
}

void Editor::applySession(SessionData d, PreparedMesh prepared) {
  doc_.image = RhoImageSource{}; // the session's rho is what was painted; its image is only remembered
  solve_.autoSolve() = false;    // one solve below, once rho is in place
  adopt(std::move(prepared));
  for (const SessionRestore& restore : d.restore) restore(); // each tool's section, in the Tools panel's order
  doc_.rho = d.rho;
  doc_.mask = d.mask;
  doc_.maskChanged();
  doc_.gain = d.rhoGain;
  doc_.image.scale = d.rhoScale;
  doc_.rhoChanged();
  solve_.requestSolve();
}

void Editor::askSessionPath(std::function<void(const std::string&)> then) {
  if (!doc_.loaded()) return;
  const std::string start = session_.path().empty() ? doc_.besideMesh(kSessionExtension) : session_.path();
  dialogs_.open("Save session", FileDialogMode::Save, {kSessionExtension}, start, std::move(then));
}

} // namespace spin::app
