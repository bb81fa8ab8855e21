#include "editor.h"

#include "spin/render/camera.h"

// The editor's own GL work (offscreen screenshots, the depth read of a pick) needs GL 3.0 entry points; the
// executable links libGL, which exports them.
#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>

#include <imgui.h>
#include <imgui_stdlib.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <glm/glm.hpp>
#include <utility>

namespace fs = std::filesystem;

namespace spin::app {

namespace {

// What the open file dialog is for.
enum DialogPurpose {
  kNone = 0,
  kOpenMesh,
  kOpenRho,
  kExport,
  kScreenshot,
  kImportRhoFile,
  kExportRhoFile,
  kSaveSession,
  kExportRhoImage
};

constexpr std::size_t kMaxMessages = 200;
const ImVec4 kErrorColor(1.0f, 0.42f, 0.38f, 1.0f);
const ImVec4 kWarningColor(1.0f, 0.8f, 0.35f, 1.0f);
const ImVec4 kOkColor(0.55f, 0.9f, 0.55f, 1.0f);

const std::vector<std::string> kMeshExtensions = {".obj"};
const std::vector<std::string> kOpenExtensions = {".obj", ".spinpaint"};
const std::vector<std::string> kImageExtensions = {".png", ".jpg", ".jpeg", ".tga", ".bmp", ".psd",
                                                   ".gif", ".hdr", ".pic",  ".pnm", ".pgm", ".ppm"};

bool isImagePath(const std::string& path) {
  const std::string e = lowerExtension(path);
  return std::find(kImageExtensions.begin(), kImageExtensions.end(), e) != kImageExtensions.end();
}

std::string format(const char* fmt, double a) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, fmt, a);
  return buffer;
}

/// "solving... 0.4 s, 5 solves, residual 3.2e-07" for the status line.
std::string progressText(const SolveProgress& p) {
  char text[128];
  int n = std::snprintf(text, sizeof text, "%s... %.1f s", solveStageName(p.stage), p.elapsedSeconds);
  if (p.solves > 0 && n > 0 && n < static_cast<int>(sizeof text))
    n += std::snprintf(text + n, sizeof text - n, ", %d solve%s", p.solves, p.solves == 1 ? "" : "s");
  if (p.residual >= 0 && n > 0 && n < static_cast<int>(sizeof text))
    std::snprintf(text + n, sizeof text - n, ", residual %.2g", p.residual);
  return text;
}

std::string absoluteOrSame(const std::string& path) {
  std::error_code ec;
  const fs::path p = fs::absolute(path, ec);
  return ec ? path : p.lexically_normal().string();
}

/// One "label: value" row of a two-column table.
void row(const char* label, const std::string& value) {
  ImGui::TableNextRow();
  ImGui::TableSetColumnIndex(0);
  ImGui::TextDisabled("%s", label);
  ImGui::TableSetColumnIndex(1);
  ImGui::TextUnformatted(value.c_str());
}
void row(const char* label, int value) {
  row(label, std::to_string(value));
}

bool beginTable(const char* id, float labelWidth = 0) {
  if (!ImGui::BeginTable(id, 2, ImGuiTableFlags_RowBg)) return false;
  ImGui::TableSetupColumn("label", ImGuiTableColumnFlags_WidthFixed,
                          labelWidth > 0 ? labelWidth : ImGui::GetFontSize() * 8.5f);
  ImGui::TableSetupColumn("value", ImGuiTableColumnFlags_WidthStretch);
  return true;
}

const char* const kViewLabels[] = {"Texture", "Checker", "Grid", "ρ", "Quasi-conformal error", "Smooth", "Flat"};
const render::View kViews[] = {render::View::Texture, render::View::Checker,        render::View::Grid,
                               render::View::Rho,     render::View::QuasiConformal, render::View::Smooth,
                               render::View::Flat};

} // namespace

const char* surfaceModeName(SurfaceMode mode) {
  switch (mode) {
  case SurfaceMode::Original:
    return "original";
  case SurfaceMode::Deformed:
    return "deformed";
  case SurfaceMode::SideBySide:
    return "side by side";
  }
  return "?";
}

// === Construction

Editor::Editor(EditorSettings settings)
    : autoSolve_(settings.autoSolve), recent_(settings.recentFilesPath), settings_(std::move(settings)) {
  const Status s = recent_.load();
  if (!s.ok()) message(MessageLevel::Warning, s.message);
}

Editor::~Editor() {
  // A clean exit: the recovery file this run wrote has served its purpose (a crash leaves it for the next run).
  if (wroteRecovery_ && !settings_.recoveryPath.empty()) {
    std::error_code ec;
    fs::remove(settings_.recoveryPath, ec);
  }
}

void Editor::attachRenderer(std::unique_ptr<render::Renderer> renderer) {
  renderer_ = std::move(renderer);
  uploadDocument();
}

void Editor::releaseRenderer() {
  renderer_.reset();
}

// === Messages

void Editor::message(MessageLevel level, const std::string& text) {
  if (level == MessageLevel::Error) ++errorCount_;
  if (!messages_.empty() && messages_.back().level == level && messages_.back().text == text) {
    ++messages_.back().count;
    return;
  }
  messages_.push_back({level, text, 1});
  if (messages_.size() > kMaxMessages) messages_.erase(messages_.begin());
}

void Editor::showLoadError(const std::string& text) {
  loadError_ = text;
  openLoadErrorPopup_ = true;
}

std::string Editor::windowTitle() const {
  if (!doc_.loaded()) return "SpinPaint";
  const std::string name = sessionPath_.empty() ? fileName(doc_.path) : fileName(sessionPath_);
  return std::string(dirty_ ? "* " : "") + "SpinPaint - " + name;
}

// === Document

Status Editor::openMesh(const std::string& path) {
  ObjModel model;
  TriMesh mesh;
  const Status s = loadMesh(path, model, mesh);
  if (!s.ok()) {
    // The previous document stays as it was.
    message(MessageLevel::Error, s.message);
    showLoadError(s.message);
    std::error_code ec;
    if (!fs::exists(path, ec)) recent_.remove(path);
    return s;
  }
  sessionPath_.clear();
  return adoptMesh(path, std::move(model), std::move(mesh));
}

Status Editor::adoptMesh(const std::string& path, ObjModel model, TriMesh mesh) {
  worker_.cancelAll(); // a solve of the old mesh must not land on the new one
  awaiting_ = 0;
  doc_.path = absoluteOrSame(path);
  doc_.model = std::move(model);
  auto shared = std::make_shared<TriMesh>(std::move(mesh));
  doc_.mesh = shared;
  ++doc_.meshVersion;
  painter_ = std::make_unique<BrushPainter>(*shared);
  bvhOriginal_ = TriangleBvh(shared->V, shared->F);
  bvhDeformed_ = bvhOriginal_;
  bvhDeformedStale_ = false;
  hover_.reset();
  stroking_ = false;
  dirty_ = false;
  autosavePending_ = false;
  undo_.clear(); // rho of another mesh cannot come back
  redo_.clear();
  doc_.deformed = shared->V;
  doc_.hasDeformed = false;
  doc_.shownGeneration = 0;
  lastSolve_ = SolveSummary{};
  lastSolveError_.clear();

  MeshInfo& info = doc_.info;
  info = MeshInfo{};
  const TriMesh& m = *shared;
  info.nVertices = m.nVertices();
  info.nFaces = m.nFaces();
  info.nEdges = m.nEdges();
  info.nPolygons = doc_.model.nPolygons();
  info.nBoundaryLoops = m.nBoundaryLoops();
  info.genus = m.genus;
  info.nComponents = m.nComponents;
  info.eulerCharacteristic = m.eulerCharacteristic;
  info.nUnusedVertices = static_cast<int>(std::count(m.objToVertex.begin(), m.objToVertex.end(), -1));
  info.hasUV = m.hasUV;
  info.nWarnings = static_cast<int>(doc_.model.warnings.size());
  {
    Eigen::Vector3d centre;
    boundsOf(false, centre, info.radius);
  }
  for (const std::string& t : doc_.model.diffuseTextures)
    if (!t.empty()) {
      info.texturePath = t;
      break;
    }
  if (!info.texturePath.empty()) {
    std::error_code ec;
    info.textureMissing = !fs::is_regular_file(info.texturePath, ec);
    if (info.textureMissing) message(MessageLevel::Warning, "texture not found: " + info.texturePath);
  } else {
    // readObj leaves a missing map_Kd out of diffuseTextures and says so in a warning
    // ("...: texture 'NAME' of material 'M' not found (looked for PATH)"): show that path as missing.
    const std::string key = "not found (looked for ";
    for (const std::string& w : doc_.model.warnings) {
      const std::size_t at = w.find(key);
      if (w.find(": texture '") == std::string::npos || at == std::string::npos || w.back() != ')') continue;
      info.texturePath = w.substr(at + key.size(), w.size() - 1 - (at + key.size()));
      info.textureMissing = true;
      break;
    }
  }
  for (const std::string& w : doc_.model.warnings) message(MessageLevel::Warning, w);

  const Status r = recomputeRho();
  if (!r.ok()) message(MessageLevel::Warning, r.message);
  uploadDocument();

  const bool orthographic = camera_.orthographic;
  camera_ = render::OrbitCamera{};
  camera_.orthographic = orthographic;
  frameAll();
  frameOnFirstSolution_ = true;

  const Status recent = recent_.add(doc_.path);
  if (!recent.ok()) message(MessageLevel::Warning, recent.message);
  message(MessageLevel::Info, "opened " + fileName(doc_.path) + ": " + std::to_string(info.nVertices) + " vertices, " +
                                  std::to_string(info.nFaces) + " faces");
  afterDocumentEdit();
  return Status::success();
}

void Editor::uploadDocument() {
  if (!renderer_ || !doc_.loaded()) return;
  renderer_->setMesh(*doc_.mesh);
  if (!doc_.info.texturePath.empty() && !doc_.info.textureMissing) {
    const Status t = renderer_->setTexture(doc_.info.texturePath);
    if (!t.ok()) {
      doc_.info.textureMissing = true;
      message(MessageLevel::Warning, t.message);
    }
  }
  if (doc_.rho.size() == doc_.mesh->nFaces()) showRho();
  if (doc_.hasDeformed) {
    renderer_->updatePositions(render::Surface::Deformed, doc_.deformed);
    if (lastSolve_.result.qcPerFace.size() == doc_.mesh->nFaces())
      renderer_->setQuality(lastSolve_.result.qcPerFace, lastSolve_.result.qMean, lastSolve_.result.qMax);
  }
}

Status Editor::recomputeRho() {
  if (!doc_.loaded()) return Status::success();
  Status s;
  doc_.rho = Eigen::VectorXd::Zero(doc_.mesh->nFaces());
  if (haveRhoImage_) {
    Eigen::VectorXd rho;
    s = rhoFromImage(*doc_.mesh, rhoImage_, rhoScale_, rho);
    if (s.ok())
      doc_.rho = std::move(rho);
    else
      s.message = fileName(doc_.path) + ": " + s.message + " (ρ = 0)";
  }
  showRho();
  return s;
}

Eigen::VectorXd Editor::effectiveRho() const {
  return rhoGain_ == 1.0 ? doc_.rho : Eigen::VectorXd(rhoGain_ * doc_.rho);
}

void Editor::showRho() {
  if (renderer_ && doc_.loaded() && doc_.rho.size() == doc_.mesh->nFaces()) renderer_->setRho(effectiveRho());
}

Status Editor::setRhoGain(double gain) {
  if (!std::isfinite(gain) || std::abs(gain) > 1e6) {
    const Status s = Status::invalid("the rho gain must be a finite number of at most 1e6 in size");
    message(MessageLevel::Error, s.message);
    return s;
  }
  if (gain == rhoGain_) return Status::success();
  pushHistory();
  rhoGain_ = gain;
  showRho();
  afterDocumentEdit();
  return Status::success();
}

Status Editor::loadRhoImage(const std::string& path, double scale) {
  if (!std::isfinite(scale)) {
    const Status s = Status::invalid("the rho scale must be a finite number");
    message(MessageLevel::Error, s.message);
    return s;
  }
  GrayImage image;
  const Status s = loadGrayImage(path, image);
  if (!s.ok()) {
    message(MessageLevel::Error, s.message);
    return s;
  }
  pushHistory();
  rhoImage_ = std::move(image);
  haveRhoImage_ = true;
  rhoImagePath_ = absoluteOrSame(path);
  rhoPathField_ = rhoImagePath_;
  rhoScale_ = scale;
  const Status r = recomputeRho();
  if (!r.ok()) {
    message(MessageLevel::Error, r.message);
    return r;
  }
  if (doc_.loaded())
    message(MessageLevel::Info, "ρ from " + fileName(path) + ": [" + format("%.3g", doc_.rho.minCoeff()) + ", " +
                                    format("%.3g", doc_.rho.maxCoeff()) + "]");
  else
    message(MessageLevel::Info, "ρ image " + fileName(path) + " loaded (applies to the next mesh)");
  afterDocumentEdit();
  return Status::success();
}

Status Editor::setRhoScale(double scale) {
  if (!std::isfinite(scale)) return Status::invalid("the rho scale must be a finite number");
  pushHistory();
  rhoScale_ = scale;
  const Status r = recomputeRho();
  if (!r.ok())
    message(MessageLevel::Warning, r.message);
  else
    afterDocumentEdit();
  return r;
}

void Editor::clearRho() {
  pushHistory();
  haveRhoImage_ = false;
  rhoImage_ = GrayImage{};
  rhoImagePath_.clear();
  rhoPathField_.clear();
  recomputeRho();
  afterDocumentEdit();
}

void Editor::afterDocumentEdit() {
  if (autoSolve_ && doc_.loaded()) requestSolve();
}

std::uint64_t Editor::requestSolve() {
  if (!doc_.loaded()) {
    message(MessageLevel::Warning, "nothing to solve: open a mesh first");
    return 0;
  }
  SolveJob job;
  job.mesh = doc_.mesh;
  job.meshVersion = doc_.meshVersion;
  job.rho = effectiveRho();
  job.options = solveOptions_;
  job.preview = false;
  awaiting_ = worker_.submit(std::move(job));
  previewInFlight_ = previewWanted_ = false;
  return awaiting_;
}

void Editor::cancelSolve() {
  if (!solving()) return;
  worker_.cancelAll();
  awaiting_ = 0;
  previewInFlight_ = previewWanted_ = false;
  message(MessageLevel::Info, "solve cancelled");
}

bool Editor::pollSolver() {
  const bool changed = takeOutcome();
  if (!worker_.busy()) previewInFlight_ = false;
  if (previewWanted_ && !previewInFlight_ && stroking_ && doc_.loaded()) submitPreview(); // dabs since the last
  return changed;
}

bool Editor::takeOutcome() {
  const bool busy = worker_.busy(); // read before taking: a job publishes its outcome before it stops being busy
  std::optional<SolveOutcome> outcome = worker_.takeOutcome();
  if (!outcome) {
    if (!busy) awaiting_ = 0; // the request was dropped (cancelled or stale): nothing is coming
    return false;
  }
  if (outcome->generation >= awaiting_) awaiting_ = 0;
  if (outcome->meshVersion != doc_.meshVersion || !doc_.loaded()) return false; // a mesh we closed
  if (outcome->generation < doc_.shownGeneration) return false;                 // older than what is shown

  SpinResult& r = outcome->result;
  if (!r.status.ok()) {
    // Keep the last good surface; say why this one failed.
    lastSolveError_ = std::string(statusCodeName(r.status.code)) + ": " + r.status.message;
    message(MessageLevel::Error, "solve failed: " + r.status.message);
    return true;
  }
  if (r.positions.rows() != doc_.mesh->nVertices()) {
    lastSolveError_ = "the solver returned " + std::to_string(r.positions.rows()) + " positions for " +
                      std::to_string(doc_.mesh->nVertices()) + " vertices";
    message(MessageLevel::Error, lastSolveError_);
    return true;
  }
  doc_.deformed = std::move(r.positions);
  doc_.hasDeformed = true;
  bvhDeformedStale_ = true;
  doc_.shownGeneration = outcome->generation;
  if (renderer_) {
    renderer_->updatePositions(render::Surface::Deformed, doc_.deformed);
    if (r.qcPerFace.size() == doc_.mesh->nFaces()) renderer_->setQuality(r.qcPerFace, r.qMean, r.qMax);
  }
  lastSolve_.valid = true;
  lastSolve_.generation = outcome->generation;
  lastSolve_.setupTimes = outcome->setupTimes;
  lastSolve_.solverRebuilt = outcome->solverRebuilt;
  lastSolve_.seconds = outcome->seconds;
  lastSolve_.result = std::move(r);
  lastSolve_.result.positions.resize(0, 3);
  lastSolve_.result.lambda.resize(0, 4);
  lastSolveError_.clear();
  if (frameOnFirstSolution_) {
    frameAll(); // the deformed surface may be larger than the original the camera was framed to
    frameOnFirstSolution_ = false;
  }
  char text[160];
  std::snprintf(text, sizeof text, "solved in %.2f s: %d solves, residual %.2g%s, Q_mean %.4f", outcome->seconds,
                lastSolve_.result.iterations, lastSolve_.result.eigenResidual,
                lastSolve_.result.converged ? "" : " (not converged)", lastSolve_.result.qMean);
  message(MessageLevel::Info, text);
  return true;
}

Status Editor::exportDeformed(const std::string& path, ExportFrame frame) {
  Status s;
  if (!doc_.loaded())
    s = Status::invalid("nothing to export: open a mesh first");
  else if (!doc_.hasDeformed)
    s = Status::invalid("nothing to export yet: solve first");
  if (s.ok()) {
    const TriMesh& m = *doc_.mesh;
    std::vector<Eigen::Vector3d> positions = doc_.model.positions; // unused `v` keep theirs
    for (std::size_t i = 0; i < positions.size() && i < m.objToVertex.size(); ++i)
      if (m.objToVertex[i] >= 0) positions[i] = doc_.deformed.row(m.objToVertex[i]).transpose();
    if (frame == ExportFrame::Normalised) {
      Eigen::Vector3d centre;
      double radius = 1;
      boundsOf(true, centre, radius);
      for (Eigen::Vector3d& p : positions) p = (p - centre) / radius;
    }
    // The MTL and its textures beside the OBJ (unless it goes to the mesh's own folder), then the OBJ.
    ObjModel model;
    std::vector<std::string> warnings;
    s = copyMaterials(doc_.model, path, model, warnings);
    for (const std::string& w : warnings) message(MessageLevel::Warning, w);
    if (s.ok()) s = writeObj(path, model, positions);
  }
  if (s.ok())
    message(MessageLevel::Info, "exported " + path);
  else
    message(MessageLevel::Error, s.message);
  return s;
}

Status Editor::screenshot(const std::string& path, const ScreenshotOptions& options) {
  Status s;
  int w = options.width > 0 ? options.width : sceneViewport_.width;
  int h = options.height > 0 ? options.height : sceneViewport_.height;
  if (w <= 0 || h <= 0) w = 1280, h = 800;
  if (!renderer_) s = Status::fail(StatusCode::InternalError, "no renderer (the editor runs without a window)");
  if (s.ok() && (w > 16384 || h > 16384)) s = Status::invalid("the screenshot size is too large");

  if (s.ok()) {
    // Offscreen: the panels stay out of the picture and the alpha channel is the background's.
    GLint previousFramebuffer = 0;
    glGetIntegerv(GL_FRAMEBUFFER_BINDING, &previousFramebuffer);
    GLuint fbo = 0, color = 0, depth = 0;
    glGenFramebuffers(1, &fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    glGenRenderbuffers(1, &color);
    glBindRenderbuffer(GL_RENDERBUFFER, color);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, w, h);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color);
    glGenRenderbuffers(1, &depth);
    glBindRenderbuffer(GL_RENDERBUFFER, depth);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, w, h);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth);
    glBindRenderbuffer(GL_RENDERBUFFER, 0);
    std::vector<std::uint8_t> pixels;
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
      s = Status::fail(StatusCode::InternalError,
                       "cannot make an offscreen framebuffer of " + std::to_string(w) + " x " + std::to_string(h));
    } else {
      render::DrawOptions o = drawOptions_;
      o.transparentBackground = options.transparentBackground;
      for (const auto& [surface, viewport] : sceneLayout({0, 0, w, h})) {
        render::DrawOptions part = o;
        part.surface = surface;
        if (surfaceMode_ == SurfaceMode::SideBySide && surface == render::Surface::Original) part.colorBar = false;
        renderer_->draw(camera_, part, viewport);
      }
      glFinish();
      pixels = render::Renderer::readPixels({0, 0, w, h});
      if (glGetError() != GL_NO_ERROR) s = Status::fail(StatusCode::InternalError, "OpenGL reported an error");
    }
    glBindFramebuffer(GL_FRAMEBUFFER, static_cast<GLuint>(previousFramebuffer));
    glDeleteRenderbuffers(1, &color);
    glDeleteRenderbuffers(1, &depth);
    glDeleteFramebuffers(1, &fbo);
    if (s.ok()) s = render::writePng(path, w, h, pixels);
  }
  if (s.ok())
    message(MessageLevel::Info, "screenshot " + path + " (" + std::to_string(w) + " x " + std::to_string(h) + ")");
  else
    message(MessageLevel::Error, s.message);
  return s;
}

void Editor::openDropped(const std::vector<std::string>& paths) {
  bool meshOpened = false;
  for (const std::string& p : paths) {
    if (lowerExtension(p) == ".obj" || lowerExtension(p) == kSessionExtension) {
      if (meshOpened) {
        message(MessageLevel::Warning, "one mesh at a time: ignored " + fileName(p));
        continue;
      }
      requestOpen(p);
      meshOpened = true;
    } else if (isImagePath(p)) {
      loadRhoImage(p, rhoScale_);
    } else {
      message(MessageLevel::Warning, "cannot open " + fileName(p) + ": drop an .obj mesh or a ρ image");
    }
  }
}

// === Sessions, autosave, recovery

Status Editor::open(const std::string& path) {
  return lowerExtension(path) == kSessionExtension ? openSession(path) : openMesh(path);
}

void Editor::requestOpen(const std::string& path) {
  confirmThen([this, path] { open(path); });
}

void Editor::markEdited() {
  dirty_ = true;
  if (!autosavePending_) editedAt_ = std::chrono::steady_clock::now();
  autosavePending_ = true;
}

SessionData Editor::sessionData() const {
  SessionData d;
  d.meshPath = doc_.path;
  d.nVertices = doc_.mesh ? doc_.mesh->nVertices() : 0;
  d.nFaces = doc_.mesh ? doc_.mesh->nFaces() : 0;
  d.rho = doc_.rho.size() == d.nFaces ? doc_.rho : Eigen::VectorXd::Zero(d.nFaces);
  d.rhoGain = rhoGain_;
  d.rhoImagePath = haveRhoImage_ ? rhoImagePath_ : std::string();
  d.rhoScale = rhoScale_;
  d.brush = brush_;
  d.brushEnabled = brushEnabled_;
  d.solver = solveOptions_;
  d.autoSolve = autoSolve_;
  d.camera = camera_;
  d.draw = drawOptions_;
  d.surfaceMode = static_cast<int>(surfaceMode_);
  return d;
}

Status Editor::saveSession(const std::string& path) {
  Status s = doc_.loaded() ? Status::success() : Status::invalid("nothing to save: open a mesh first");
  if (s.ok() && solveOptions_.boundary == BoundaryCondition::Given)
    message(MessageLevel::Warning, "the session keeps no tangent file: its boundary condition is saved as free");
  if (s.ok()) s = writeSession(path, sessionData());
  if (!s.ok()) {
    message(MessageLevel::Error, s.message);
    return s;
  }
  sessionPath_ = absoluteOrSame(path);
  dirty_ = false;
  autosavePending_ = false;
  discardRecovery(); // everything is in the session now
  const Status recent = recent_.add(sessionPath_);
  if (!recent.ok()) message(MessageLevel::Warning, recent.message);
  message(MessageLevel::Info, "session saved to " + path);
  return s;
}

Status Editor::openSession(const std::string& path) {
  SessionData d;
  Status s = readSession(path, d);
  ObjModel model;
  TriMesh mesh;
  if (s.ok()) {
    s = loadMesh(d.meshPath, model, mesh);
    if (!s.ok()) s.message = fileName(path) + ": its mesh cannot be opened: " + s.message;
  }
  if (s.ok() && (mesh.nFaces() != d.nFaces || mesh.nVertices() != d.nVertices))
    s = Status::invalid(fileName(path) + ": its mesh " + d.meshPath + " has " + std::to_string(mesh.nVertices()) +
                        " vertices and " + std::to_string(mesh.nFaces()) + " faces, the session was saved with " +
                        std::to_string(d.nVertices) + " and " + std::to_string(d.nFaces));
  if (!s.ok()) {
    message(MessageLevel::Error, s.message); // the open document stays as it was
    showLoadError(s.message);
    return s;
  }
  // Settings first (adoptMesh solves with them when auto-solve is on), then the mesh, then rho.
  brush_ = d.brush;
  brushEnabled_ = d.brushEnabled;
  solveOptions_ = d.solver;
  autoSolve_ = false; // one solve below, after rho is in place
  drawOptions_ = d.draw;
  surfaceMode_ = static_cast<SurfaceMode>(std::clamp(d.surfaceMode, 0, 2));
  haveRhoImage_ = false;
  rhoImage_ = GrayImage{};
  rhoImagePath_.clear();
  rhoPathField_.clear();
  adoptMesh(d.meshPath, std::move(model), std::move(mesh));
  autoSolve_ = d.autoSolve;
  doc_.rho = d.rho;
  rhoGain_ = d.rhoGain;
  rhoScale_ = d.rhoScale;
  if (!d.rhoImagePath.empty()) {
    // The image is remembered (and watched) but not re-applied: the session's rho is what was painted.
    GrayImage image;
    if (loadGrayImage(d.rhoImagePath, image).ok()) {
      rhoImage_ = std::move(image);
      haveRhoImage_ = true;
      rhoImagePath_ = d.rhoImagePath;
      rhoPathField_ = rhoImagePath_;
      std::error_code ec;
      rhoImageTime_ = fs::last_write_time(rhoImagePath_, ec);
    } else {
      message(MessageLevel::Warning, "the session's ρ image " + d.rhoImagePath + " is gone (ρ is kept)");
    }
  }
  showRho();
  camera_ = d.camera;
  frameOnFirstSolution_ = false;
  needsFrame_ = false;
  sessionPath_ = absoluteOrSame(path);
  dirty_ = false;
  autosavePending_ = false;
  const Status recent = recent_.add(sessionPath_);
  if (!recent.ok()) message(MessageLevel::Warning, recent.message);
  message(MessageLevel::Info, "session " + fileName(path) + " opened");
  requestSolve();
  return Status::success();
}

Status Editor::autosaveNow() {
  if (settings_.recoveryPath.empty() || !doc_.loaded() || !dirty_) return Status::success();
  if (recoveryHeld_) { // an earlier run's work waits in the file ("Later"): never overwrite it
    autosavePending_ = false;
    return Status::fail(StatusCode::IoError, "autosave is off while the earlier run's recovery file waits (" +
                                                 settings_.recoveryPath + "): recover or discard it first");
  }
  std::error_code ec;
  fs::create_directories(fs::path(settings_.recoveryPath).parent_path(), ec);
  const Status s = writeSession(settings_.recoveryPath, sessionData());
  autosavedAt_ = std::chrono::steady_clock::now();
  if (s.ok()) {
    wroteRecovery_ = true;
    autosavePending_ = false;
  } else {
    message(MessageLevel::Warning, "autosave failed: " + s.message);
  }
  return s;
}

void Editor::tick() {
  const auto now = std::chrono::steady_clock::now();
  const auto seconds = [&](std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double>(now - t).count();
  };
  // Autosave: the edit is at most autosaveSeconds old when it reaches the disk; a failed write retries later.
  if (autosavePending_ && !stroking_ && !settings_.recoveryPath.empty() &&
      seconds(editedAt_) >= settings_.autosaveSeconds && seconds(autosavedAt_) >= settings_.autosaveSeconds / 2)
    autosaveNow();
  // The rho image: reloaded (an undoable edit) when its file changes, checked twice a second.
  if (haveRhoImage_ && !rhoImagePath_.empty() && !stroking_ && seconds(watchedAt_) >= 0.5) {
    watchedAt_ = now;
    std::error_code ec;
    const fs::file_time_type t = fs::last_write_time(rhoImagePath_, ec);
    if (!ec && t != rhoImageTime_) {
      GrayImage image;
      const Status s = loadGrayImage(rhoImagePath_, image);
      if (s.ok()) {
        rhoImageTime_ = t;
        pushHistory();
        rhoImage_ = std::move(image);
        const Status r = recomputeRho();
        message(r.ok() ? MessageLevel::Info : MessageLevel::Warning,
                r.ok() ? "ρ image " + fileName(rhoImagePath_) + " changed on disk: reloaded" : r.message);
        afterDocumentEdit();
      } // else: a half-written file; the next check tries again
    }
  }
}

void Editor::checkForRecovery() {
  std::error_code ec;
  if (settings_.recoveryPath.empty() || !fs::is_regular_file(settings_.recoveryPath, ec)) return;
  recoveryOffered_ = true;
  openRecoveryPopup_ = true;
}

Status Editor::recover() {
  recoveryOffered_ = false;
  const Status s = openSession(settings_.recoveryPath);
  if (!s.ok()) return s;
  recent_.remove(settings_.recoveryPath);
  recoveryHeld_ = false;
  sessionPath_.clear(); // the recovered work belongs to no file yet
  dirty_ = true;
  markEdited();
  message(MessageLevel::Info, "recovered the unsaved work of the last run");
  return s;
}

void Editor::postponeRecovery() {
  recoveryOffered_ = false; // the file stays for the next start, and autosave leaves it alone
  recoveryHeld_ = true;
  message(MessageLevel::Warning, "the earlier run's recovery file is kept; autosave is off until it is recovered "
                                 "or discarded (File > Recover / Discard autosaved work)");
}

void Editor::discardRecovery() {
  recoveryOffered_ = false;
  recoveryHeld_ = false;
  if (settings_.recoveryPath.empty()) return;
  std::error_code ec;
  fs::remove(settings_.recoveryPath, ec);
  wroteRecovery_ = false;
}

void Editor::confirmThen(std::function<void()> then) {
  if (!dirty_) {
    then();
    return;
  }
  unsavedPrompt_ = std::make_unique<std::function<void()>>(std::move(then));
  openUnsavedPopup_ = true;
}

void Editor::answerUnsavedPrompt(int answer) {
  if (!unsavedPrompt_) return;
  std::function<void()> then = std::move(*unsavedPrompt_);
  unsavedPrompt_.reset();
  if (answer == 0) {
    if (!sessionPath_.empty()) {
      if (saveSession(sessionPath_).ok()) then();
    } else {
      afterSave_ = std::move(then);
      openDialog(kSaveSession);
    }
  } else if (answer == 1) {
    discardRecovery();
    dirty_ = false;
    autosavePending_ = false;
    then();
  }
}

// === View

void Editor::boundsOf(bool deformed, Eigen::Vector3d& center, double& radius) const {
  center.setZero();
  radius = 1.0;
  if (!doc_.loaded()) return;
  const Eigen::MatrixX3d& P = deformed && doc_.hasDeformed ? doc_.deformed : doc_.mesh->V;
  if (P.rows() == 0) return;
  const Eigen::RowVector3d lo = P.colwise().minCoeff(), hi = P.colwise().maxCoeff();
  center = (0.5 * (lo + hi)).transpose();
  radius = std::max((P.rowwise() - center.transpose()).rowwise().norm().maxCoeff(), 1e-9);
}

void Editor::frameAll() {
  Eigen::Vector3d c0, c1;
  double r0 = 1, r1 = 1;
  boundsOf(false, c0, r0);
  boundsOf(true, c1, r1);
  Eigen::Vector3d c = surfaceMode_ == SurfaceMode::Original ? c0 : c1;
  double r = surfaceMode_ == SurfaceMode::Original ? r0 : r1;
  if (surfaceMode_ == SurfaceMode::SideBySide) r = std::max(r0, r1) + 0.5 * (c1 - c0).norm();
  // OrbitCamera::frame fits the vertical field of view; a narrow view (side by side) needs the horizontal one.
  float w = sceneRect_.w > 0 ? sceneRect_.w : 16.0f, h = sceneRect_.h > 0 ? sceneRect_.h : 10.0f;
  if (surfaceMode_ == SurfaceMode::SideBySide) w /= 2;
  const float aspect = w / h;
  if (aspect < 1.0f) r /= aspect;
  // Before the first layout the aspect is a guess: frame again once the panels have laid out the view.
  needsFrame_ = !(sceneRect_.w > 0 && sceneRect_.h > 0);
  camera_.frame(glm::vec3(static_cast<float>(c.x()), static_cast<float>(c.y()), static_cast<float>(c.z())),
                static_cast<float>(r));
}

std::vector<std::pair<render::Surface, render::Viewport>> Editor::sceneLayout(const render::Viewport& area) const {
  switch (surfaceMode_) {
  case SurfaceMode::Original:
    return {{render::Surface::Original, area}};
  case SurfaceMode::Deformed:
    return {{render::Surface::Deformed, area}};
  case SurfaceMode::SideBySide: {
    const int half = area.width / 2;
    return {{render::Surface::Original, {area.x, area.y, half, area.height}},
            {render::Surface::Deformed, {area.x + half, area.y, area.width - half, area.height}}};
  }
  }
  return {};
}

void Editor::drawScene(int framebufferWidth, int framebufferHeight) {
  render::Viewport area;
  area.x = static_cast<int>(std::lround(sceneRect_.x * framebufferScaleX_));
  area.width = static_cast<int>(std::lround(sceneRect_.w * framebufferScaleX_));
  area.height = static_cast<int>(std::lround(sceneRect_.h * framebufferScaleY_));
  area.y = framebufferHeight - static_cast<int>(std::lround(sceneRect_.y * framebufferScaleY_)) - area.height;
  area.width = std::min(area.width, framebufferWidth - area.x);
  sceneViewport_ = area;
  framebufferHeight_ = framebufferHeight;
  if (!renderer_ || area.width <= 0 || area.height <= 0) {
    pendingPick_.reset();
    return;
  }
  for (const auto& [surface, viewport] : sceneLayout(area)) {
    render::DrawOptions o = drawOptions_;
    o.surface = surface;
    if (surfaceMode_ == SurfaceMode::SideBySide && surface == render::Surface::Original) o.colorBar = false;
    applyBrushRing(o);
    renderer_->draw(camera_, o, viewport);
  }
  if (pendingPick_) {
    pickOrbitCenter(pendingPick_->first, pendingPick_->second, framebufferHeight);
    pendingPick_.reset();
  }
}

void Editor::pickOrbitCenter(float windowX, float windowY, int framebufferHeight) {
  const int px = static_cast<int>(windowX * framebufferScaleX_);
  const int py = framebufferHeight - 1 - static_cast<int>(windowY * framebufferScaleY_);
  for (const auto& [surface, vp] : sceneLayout(sceneViewport_)) {
    if (px < vp.x || py < vp.y || px >= vp.x + vp.width || py >= vp.y + vp.height) continue;
    float depth = 1.0f;
    glReadPixels(px, py, 1, 1, GL_DEPTH_COMPONENT, GL_FLOAT, &depth);
    if (!(depth < 1.0f)) return; // background: keep the centre
    const float aspect = static_cast<float>(vp.width) / static_cast<float>(vp.height);
    const glm::mat4 inverse = glm::inverse(camera_.projection(aspect) * camera_.view());
    const glm::vec4 ndc((px + 0.5f - vp.x) / vp.width * 2.0f - 1.0f, (py + 0.5f - vp.y) / vp.height * 2.0f - 1.0f,
                        depth * 2.0f - 1.0f, 1.0f);
    glm::vec4 world = inverse * ndc;
    if (std::abs(world.w) < 1e-12f) return;
    world /= world.w;
    const glm::vec3 point(world);
    const float distance = glm::length(camera_.eye() - point);
    camera_.target = point;
    if (!camera_.orthographic && distance > 0) camera_.distance = distance;
    return;
  }
}

void Editor::applyBrushRing(render::DrawOptions& o) const {
  if (!brushEnabled_ || !hover_) return;
  // Green raises, purple lowers (the rho view's colours), white for the other modes; Ctrl/Shift as they paint.
  const BrushMode mode = stroking_ ? stroke_.mode : strokeBrush().mode;
  const float raise[3] = {0.16f, 0.75f, 0.35f}, lower[3] = {0.62f, 0.25f, 0.80f}, other[3] = {0.95f, 0.95f, 0.95f};
  const float* c = mode == BrushMode::Raise ? raise : mode == BrushMode::Lower ? lower : other;
  if (mode == BrushMode::Set) c = brush_.value > 0 ? raise : brush_.value < 0 ? lower : other;
  o.brushRadius = static_cast<float>(brush_.radius);
  for (int k = 0; k < 3; ++k) o.brushCenter[k] = static_cast<float>((*hover_)[k]), o.brushColor[k] = c[k];
}

std::optional<SurfaceHit> Editor::pick(float windowX, float windowY) const {
  if (!doc_.loaded() || framebufferHeight_ <= 0) return std::nullopt;
  const int px = static_cast<int>(windowX * framebufferScaleX_);
  const int py = framebufferHeight_ - 1 - static_cast<int>(windowY * framebufferScaleY_);
  for (const auto& [surface, vp] : sceneLayout(sceneViewport_)) {
    if (px < vp.x || py < vp.y || px >= vp.x + vp.width || py >= vp.y + vp.height) continue;
    // The ray through the pixel, from the near to the far plane.
    const float aspect = static_cast<float>(vp.width) / static_cast<float>(vp.height);
    const glm::mat4 inverse = glm::inverse(camera_.projection(aspect) * camera_.view());
    const float nx = (px + 0.5f - vp.x) / vp.width * 2.0f - 1.0f, ny = (py + 0.5f - vp.y) / vp.height * 2.0f - 1.0f;
    glm::vec4 a = inverse * glm::vec4(nx, ny, -1.0f, 1.0f), b = inverse * glm::vec4(nx, ny, 1.0f, 1.0f);
    a /= a.w;
    b /= b.w;
    Ray ray;
    ray.origin = Eigen::Vector3d(a.x, a.y, a.z);
    ray.direction = Eigen::Vector3d(b.x - a.x, b.y - a.y, b.z - a.z);
    const bool deformed = surface == render::Surface::Deformed && doc_.hasDeformed;
    if (deformed && bvhDeformedStale_) {
      bvhDeformed_.refit(doc_.deformed);
      bvhDeformedStale_ = false;
    }
    SurfaceHit hit = (deformed ? bvhDeformed_ : bvhOriginal_).raycast(ray);
    if (!hit.hit) return std::nullopt;
    if (painter_) hit.point = painter_->originalPoint(hit);
    return hit;
  }
  return std::nullopt;
}

Brush Editor::strokeBrush() const {
  Brush b = brush_;
  if (!ImGui::GetCurrentContext()) return b;
  const ImGuiIO& io = ImGui::GetIO();
  if (io.KeyShift)
    b.mode = BrushMode::Smooth;
  else if (io.KeyCtrl && b.mode == BrushMode::Raise)
    b.mode = BrushMode::Lower;
  else if (io.KeyCtrl && b.mode == BrushMode::Lower)
    b.mode = BrushMode::Raise;
  return b;
}

bool Editor::paintAt(float windowX, float windowY) {
  if (!painter_) return false;
  const std::optional<SurfaceHit> hit = pick(windowX, windowY);
  if (!hit) return false;
  return strokeTo(hit->point, hit->face);
}

bool Editor::paintAtSurface(const Eigen::Vector3d& point) {
  if (!doc_.loaded() || !painter_ || !point.allFinite()) return false;
  return strokeTo(point, -1);
}

bool Editor::strokeTo(const Eigen::Vector3d& point, int seedFace) {
  if (doc_.rho.size() != doc_.mesh->nFaces()) doc_.rho = Eigen::VectorXd::Zero(doc_.mesh->nFaces());
  if (!stroking_) {
    stroke_ = strokeBrush(); // the modifiers at the start of a stroke hold for all of it
    spacer_.reset();
  }
  const double step = std::max(stroke_.spacing, 0.01) * stroke_.radius;
  const std::vector<Eigen::Vector3d> centres = spacer_.next(point, step);
  if (centres.empty()) return stroking_; // too close to the last dab: nothing to do yet
  if (!stroking_) pushHistory();         // one undo step per stroke
  stroking_ = true;
  bool changed = false;
  for (const Eigen::Vector3d& c : centres)
    changed |= !painter_->dabAt(c, (c - point).norm() == 0 ? seedFace : -1, stroke_, doc_.rho).empty();
  if (!changed) return true;
  showRho();
  if (!autoSolve_) return true;
  // One preview in flight at a time: a dab during a running preview waits for it (pollSolver submits the
  // newest rho then), so previews keep landing while the cursor moves instead of cancelling each other.
  if (previewInFlight_ && worker_.busy())
    previewWanted_ = true;
  else
    submitPreview();
  return true;
}

void Editor::submitPreview() {
  SolveJob job; // the live preview: the previous factor, a few steps
  job.mesh = doc_.mesh;
  job.meshVersion = doc_.meshVersion;
  job.rho = effectiveRho();
  job.options = solveOptions_;
  job.preview = true;
  awaiting_ = worker_.submit(std::move(job));
  previewInFlight_ = true;
  previewWanted_ = false;
}

Status Editor::importRhoFile(const std::string& path) {
  if (!doc_.loaded()) return Status::invalid("open a mesh first");
  Eigen::VectorXd rho;
  const Status s = rhoFromFile(path, doc_.mesh->nFaces(), rho);
  if (!s.ok()) {
    message(MessageLevel::Error, s.message); // rho stays as it was
    return s;
  }
  pushHistory();
  doc_.rho = std::move(rho);
  const bool gainReset = rhoGain_ != 1.0;
  rhoGain_ = 1.0; // what was imported is what the solver gets
  showRho();
  message(MessageLevel::Info, "ρ from " + fileName(path) + (gainReset ? " (gain reset to 1)" : ""));
  afterDocumentEdit();
  return Status::success();
}

Status Editor::exportRhoImage(const std::string& path, int bits) {
  Status s = doc_.loaded() ? Status::success() : Status::invalid("open a mesh first");
  GrayImage image;
  if (s.ok()) {
    const int w = haveRhoImage_ ? rhoImage_.width : 1024, h = haveRhoImage_ ? rhoImage_.height : 1024;
    s = rhoToImage(*doc_.mesh, effectiveRho(), rhoScale_, w, h, image);
  }
  if (s.ok()) s = writeGrayPng(path, image, bits);
  if (s.ok() && doc_.rho.size() && effectiveRho().cwiseAbs().maxCoeff() > std::abs(rhoScale_))
    message(MessageLevel::Warning, "|ρ| exceeds the scale " + format("%.3g", rhoScale_) + ": the image clips it");
  message(s.ok() ? MessageLevel::Info : MessageLevel::Error,
          s.ok() ? "ρ image written to " + fileName(path) + " (" + std::to_string(bits) + " bit)" : s.message);
  return s;
}

std::optional<Eigen::Vector3d> Editor::snapToSurface(const Eigen::Vector3d& p) const {
  if (!painter_ || !p.allFinite()) return std::nullopt;
  return painter_->snap(p);
}

Status Editor::exportRhoFile(const std::string& path) {
  if (!doc_.loaded()) return Status::invalid("open a mesh first");
  const Status s = writeRhoFile(path, effectiveRho());
  message(s.ok() ? MessageLevel::Info : MessageLevel::Error, s.ok() ? "ρ written to " + fileName(path) : s.message);
  return s;
}

void Editor::pushHistory() {
  if (!doc_.loaded()) return;
  markEdited();
  undo_.push_back(currentRhoState());
  redo_.clear();
  std::size_t bytes = 0;
  for (const RhoState& r : undo_) bytes += static_cast<std::size_t>(r.rho.size()) * sizeof(double);
  while (bytes > kHistoryBytes && undo_.size() > 1) {
    bytes -= static_cast<std::size_t>(undo_.front().rho.size()) * sizeof(double);
    undo_.erase(undo_.begin());
  }
}

void Editor::restoreRho(RhoState state) {
  markEdited();
  doc_.rho = std::move(state.rho);
  rhoGain_ = state.gain;
  rhoScale_ = state.scale;
  showRho();
  requestSolve();
}

bool Editor::undo() {
  if (undo_.empty() || !doc_.loaded()) return false;
  if (stroking_) endStroke();
  redo_.push_back(currentRhoState());
  RhoState previous = std::move(undo_.back());
  undo_.pop_back();
  restoreRho(std::move(previous));
  return true;
}

bool Editor::redo() {
  if (redo_.empty() || !doc_.loaded()) return false;
  if (stroking_) endStroke();
  undo_.push_back(currentRhoState());
  RhoState next = std::move(redo_.back());
  redo_.pop_back();
  restoreRho(std::move(next));
  return true;
}

void Editor::endStroke() {
  if (!stroking_) return;
  stroking_ = false;
  spacer_.reset();
  if (autoSolve_) requestSolve(); // converge when the stroke ends
}

void Editor::handleSceneInput() {
  ImGuiIO& io = ImGui::GetIO();
  framebufferScaleX_ = io.DisplayFramebufferScale.x > 0 ? io.DisplayFramebufferScale.x : 1.0f;
  framebufferScaleY_ = io.DisplayFramebufferScale.y > 0 ? io.DisplayFramebufferScale.y : 1.0f;
  const bool overScene = !io.WantCaptureMouse && sceneRect_.contains(io.MousePos.x, io.MousePos.y);

  // F: the radius follows the mouse (right = larger) until a click; Esc or the right button restores it.
  if (adjustingRadius_) {
    brush_.radius = std::clamp(adjustStartRadius_ * std::exp((io.MousePos.x - adjustStartX_) / 150.0), 0.001, 10.0);
    if (ImGui::IsMouseClicked(0) || ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Enter))) {
      adjustingRadius_ = false;
    } else if (ImGui::IsMouseClicked(1) || ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Escape))) {
      brush_.radius = adjustStartRadius_;
      adjustingRadius_ = false;
    }
    return;
  }

  // The brush ring follows the surface point under the cursor (the radius drag keeps it where F was pressed).
  if (brushEnabled_ && overScene && dragButton_ < 0) {
    const std::optional<SurfaceHit> h = pick(io.MousePos.x, io.MousePos.y);
    hover_ = h ? std::optional<Eigen::Vector3d>(h->point) : std::nullopt;
  } else if (!adjustingRadius_) {
    hover_.reset();
  }

  // Painting: left button with the brush on (Ctrl inverts, Shift smooths; middle pans, Alt+left orbits).
  if (brushEnabled_ && dragButton_ < 0) {
    if (overScene && io.MouseDown[0] && !io.KeyAlt) {
      if (ImGui::IsMouseClicked(0) || io.MouseDelta.x != 0.0f || io.MouseDelta.y != 0.0f)
        paintAt(io.MousePos.x, io.MousePos.y);
      return;
    }
    if (stroking_ && !io.MouseDown[0]) endStroke();
  }

  if (dragButton_ < 0 && overScene) {
    for (int button : {0, 2}) {
      if (!ImGui::IsMouseClicked(button)) continue;
      dragButton_ = button;
      dragPans_ = button == 2 || io.KeyShift;
      break;
    }
  }
  if (dragButton_ >= 0) {
    if (!io.MouseDown[dragButton_]) {
      dragButton_ = -1;
    } else if (io.MouseDelta.x != 0.0f || io.MouseDelta.y != 0.0f) {
      frameOnFirstSolution_ = false;
      const float h = std::max(sceneRect_.h, 1.0f);
      if (dragPans_)
        camera_.pan(2.0f * io.MouseDelta.x / h, -2.0f * io.MouseDelta.y / h);
      else
        camera_.orbit(-0.35f * io.MouseDelta.x, 0.35f * io.MouseDelta.y);
    }
  }
  if (overScene && io.MouseWheel != 0.0f) {
    camera_.zoom(std::pow(0.88f, io.MouseWheel));
    frameOnFirstSolution_ = false;
  }
  if (overScene && ImGui::IsMouseDoubleClicked(0)) {
    pendingPick_ = std::make_pair(io.MousePos.x, io.MousePos.y);
    frameOnFirstSolution_ = false;
  }
}

void Editor::perform(Action action) {
  switch (action) {
  case Action::Solve:
    requestSolve();
    break;
  case Action::CancelSolve:
    if (adjustingRadius_) { // Esc ends the radius drag first
      brush_.radius = adjustStartRadius_;
      adjustingRadius_ = false;
      break;
    }
    cancelSolve();
    break;
  case Action::FrameAll:
    frameAll();
    break;
  case Action::ToggleOrthographic:
    camera_.orthographic = !camera_.orthographic;
    break;
  case Action::ToggleWireframe:
    drawOptions_.wireframe = !drawOptions_.wireframe;
    break;
  case Action::CycleSurface:
    surfaceMode_ = static_cast<SurfaceMode>((static_cast<int>(surfaceMode_) + 1) % 3);
    break;
  case Action::OpenMeshDialog:
    openDialog(kOpenMesh);
    break;
  case Action::OpenRhoDialog:
    openDialog(kOpenRho);
    break;
  case Action::ExportDialog:
    openDialog(kExport);
    break;
  case Action::ScreenshotDialog:
    openDialog(kScreenshot);
    break;
  case Action::ToggleHelp:
    showHelp_ = !showHelp_;
    break;
  case Action::ToggleBrush:
    brushEnabled_ = !brushEnabled_;
    break;
  case Action::BrushSmaller:
    brush_.radius = std::max(0.001, brush_.radius / 1.2);
    break;
  case Action::BrushLarger:
    brush_.radius = std::min(10.0, brush_.radius * 1.2);
    break;
  case Action::AdjustBrushRadius:
    if (adjustingRadius_) {
      adjustingRadius_ = false; // F again keeps the radius
    } else if (ImGui::GetCurrentContext()) {
      adjustingRadius_ = true;
      adjustStartX_ = ImGui::GetIO().MousePos.x;
      adjustStartRadius_ = brush_.radius;
      brushEnabled_ = true;
    }
    break;
  case Action::ResetRho:
    clearRho();
    break;
  case Action::Undo:
    if (!undo()) message(MessageLevel::Info, "nothing to undo");
    break;
  case Action::Redo:
    if (!redo()) message(MessageLevel::Info, "nothing to redo");
    break;
  case Action::Quit:
    confirmThen([this] { quit_ = true; });
    break;
  case Action::OpenSessionDialog:
    openDialog(kOpenMesh);
    break;
  case Action::SaveSession:
    if (!sessionPath_.empty())
      saveSession(sessionPath_);
    else
      openDialog(kSaveSession);
    break;
  case Action::SaveSessionAs:
    openDialog(kSaveSession);
    break;
  }
}

// === ImGui

void Editor::openDialog(int purpose) {
  if (dialog_.isOpen()) return;
  const std::string folder = doc_.loaded() ? fs::path(doc_.path).parent_path().string() : std::string();
  const std::string stem = doc_.loaded() ? fs::path(doc_.path).stem().string() : std::string("spinpaint");
  switch (purpose) {
  case kOpenMesh:
    dialog_.open("Open mesh or session", FileDialogMode::Open, kOpenExtensions,
                 sessionPath_.empty() ? doc_.path : sessionPath_);
    break;
  case kSaveSession:
    if (!doc_.loaded()) return;
    dialog_.open("Save session", FileDialogMode::Save, {kSessionExtension},
                 sessionPath_.empty() ? (fs::path(folder.empty() ? "." : folder) / (stem + kSessionExtension)).string()
                                      : sessionPath_);
    break;
  case kOpenRho:
    dialog_.open("Open ρ image", FileDialogMode::Open, kImageExtensions,
                 rhoImagePath_.empty() ? folder : rhoImagePath_);
    break;
  case kExport:
    if (!doc_.hasDeformed) {
      message(MessageLevel::Warning, "nothing to export yet: solve first");
      return;
    }
    dialog_.open("Export deformed OBJ", FileDialogMode::Save, kMeshExtensions,
                 (fs::path(folder.empty() ? "." : folder) / (stem + "-deformed.obj")).string());
    dialog_.setExtraWidgets([this] {
      ImGui::Checkbox("normalised (centred, radius 1)", &exportNormalised_);
      if (ImGui::IsItemHovered())
        ImGui::SetTooltip("off: the original frame and units (the solve's placement); on: the bounding box centred "
                          "at the origin, the farthest vertex at distance 1");
    });
    break;
  case kImportRhoFile:
    dialog_.open("Import ρ (one value per face)", FileDialogMode::Open, {".txt"}, folder);
    break;
  case kExportRhoImage:
    if (!doc_.loaded()) return;
    dialog_.open("Export ρ image (through the UVs)", FileDialogMode::Save, {".png"},
                 (fs::path(folder.empty() ? "." : folder) / (stem + "-rho.png")).string());
    dialog_.setExtraWidgets([this] {
      ImGui::RadioButton("16 bit", &rhoImageBits_, 16);
      ImGui::SameLine();
      ImGui::RadioButton("8 bit", &rhoImageBits_, 8);
      ImGui::SameLine();
      ImGui::TextDisabled("gray = (ρ / %.3g + 1) / 2", rhoScale_);
    });
    break;
  case kExportRhoFile:
    if (!doc_.loaded()) return;
    dialog_.open("Export ρ (one value per face)", FileDialogMode::Save, {".txt"},
                 (fs::path(folder.empty() ? "." : folder) / (stem + "-rho.txt")).string());
    break;
  case kScreenshot:
    if (!renderer_) {
      message(MessageLevel::Warning, "screenshots need a window");
      return;
    }
    dialog_.open("Screenshot", FileDialogMode::Save, {".png"},
                 (fs::path(folder.empty() ? "." : folder) / (stem + ".png")).string());
    dialog_.setExtraWidgets([this] {
      ImGui::Checkbox("Transparent background", &screenshotOptions_.transparentBackground);
      ImGui::SameLine();
      ImGui::SetNextItemWidth(140);
      int size[2] = {screenshotOptions_.width, screenshotOptions_.height};
      if (ImGui::InputInt2("size (0 = view)", size)) {
        screenshotOptions_.width = std::clamp(size[0], 0, 16384);
        screenshotOptions_.height = std::clamp(size[1], 0, 16384);
      }
    });
    break;
  default:
    return;
  }
  dialogPurpose_ = purpose;
}

void Editor::drawUi() {
  ImGuiIO& io = ImGui::GetIO();
  framebufferScaleX_ = io.DisplayFramebufferScale.x > 0 ? io.DisplayFramebufferScale.x : 1.0f;
  framebufferScaleY_ = io.DisplayFramebufferScale.y > 0 ? io.DisplayFramebufferScale.y : 1.0f;
  drawMenuBar();
  drawToolsPanel();
  drawInspectorPanel();
  drawStatusBar();
  drawSceneOverlay();
  if (showHelp_) drawHelpWindow();
  if (showMessages_) drawMessagesWindow();
  drawDialogs();
  drawModals();
}

void Editor::drawMenuBar() {
  if (!ImGui::BeginMainMenuBar()) return;
  if (ImGui::BeginMenu("File")) {
    if (ImGui::MenuItem("Open...", "Ctrl+O")) openDialog(kOpenMesh);
    if (ImGui::BeginMenu("Open Recent", !recent_.paths().empty())) {
      std::string chosen;
      for (const std::string& p : recent_.paths())
        if (ImGui::MenuItem(p.c_str())) chosen = p;
      ImGui::Separator();
      if (ImGui::MenuItem("Clear list")) recent_.clear();
      ImGui::EndMenu();
      if (!chosen.empty()) requestOpen(chosen);
    }
    if (ImGui::MenuItem("Open ρ image...", "Ctrl+I")) openDialog(kOpenRho);
    ImGui::Separator();
    if (ImGui::MenuItem("Save session", "Ctrl+S", false, doc_.loaded())) perform(Action::SaveSession);
    if (ImGui::MenuItem("Save session as...", "Ctrl+Shift+S", false, doc_.loaded())) openDialog(kSaveSession);
    if (recoveryHeld_) {
      if (ImGui::MenuItem("Recover autosaved work")) confirmThen([this] { recover(); });
      if (ImGui::MenuItem("Discard autosaved work")) discardRecovery();
    }
    ImGui::Separator();
    if (ImGui::MenuItem("Import ρ file...", nullptr, false, doc_.loaded())) openDialog(kImportRhoFile);
    if (ImGui::MenuItem("Export ρ file...", nullptr, false, doc_.loaded())) openDialog(kExportRhoFile);
    if (ImGui::MenuItem("Export ρ image...", nullptr, false, doc_.loaded() && doc_.mesh->hasUV))
      openDialog(kExportRhoImage);
    if (ImGui::MenuItem("Export deformed OBJ...", "Ctrl+E", false, doc_.hasDeformed)) openDialog(kExport);
    if (ImGui::MenuItem("Screenshot...", "Ctrl+P", false, renderer_ != nullptr)) openDialog(kScreenshot);
    ImGui::Separator();
    if (ImGui::MenuItem("Quit", "Ctrl+Q")) perform(Action::Quit);
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("View")) {
    for (int i = 0; i < 7; ++i)
      if (ImGui::MenuItem(kViewLabels[i], nullptr, drawOptions_.view == kViews[i])) drawOptions_.view = kViews[i];
    ImGui::Separator();
    ImGui::MenuItem("Wireframe", "W", &drawOptions_.wireframe);
    ImGui::Separator();
    const char* const surfaceLabels[] = {"Original", "Deformed", "Side by side (Tab cycles)"};
    for (int i = 0; i < 3; ++i)
      if (ImGui::MenuItem(surfaceLabels[i], nullptr, static_cast<int>(surfaceMode_) == i))
        surfaceMode_ = static_cast<SurfaceMode>(i);
    ImGui::Separator();
    ImGui::MenuItem("Orthographic", "5", &camera_.orthographic);
    if (ImGui::MenuItem("Frame all", "Home / Num .")) frameAll();
    ImGui::Separator();
    ImGui::SetNextItemWidth(160);
    ImGui::SliderFloat("UV scale", &drawOptions_.uvScale, 1.0f, 64.0f, "%.1f", ImGuiSliderFlags_Logarithmic);
    ImGui::SetNextItemWidth(160);
    ImGui::DragFloat("ρ colour range", &drawOptions_.rhoRange, 0.05f, 0.0f, 1000.0f,
                     drawOptions_.rhoRange > 0 ? "%.2f" : "auto");
    ImGui::MenuItem("Repeat texture", nullptr, &drawOptions_.textureRepeat);
    ImGui::MenuItem("Colour bar", nullptr, &drawOptions_.colorBar);
    ImGui::ColorEdit3("Background", drawOptions_.background, ImGuiColorEditFlags_NoInputs);
    ImGui::Separator();
    ImGui::MenuItem("Tools panel", nullptr, &showTools_);
    ImGui::MenuItem("Inspector panel", nullptr, &showInspector_);
    ImGui::MenuItem("Messages", nullptr, &showMessages_);
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("Help")) {
    ImGui::MenuItem("Keys and mouse", "F1", &showHelp_);
    ImGui::EndMenu();
  }
  const float menuHeight = ImGui::GetWindowSize().y;
  ImGui::EndMainMenuBar();

  // The scene gets what the menu, the panels and the status bar leave.
  const ImGuiViewport* viewport = ImGui::GetMainViewport();
  const float statusHeight = ImGui::GetFrameHeight();
  sceneRect_.x = viewport->Pos.x + (showTools_ ? toolsWidth_ : 0.0f);
  sceneRect_.y = viewport->Pos.y + menuHeight;
  sceneRect_.w =
      std::max(0.0f, viewport->Size.x - (showTools_ ? toolsWidth_ : 0.0f) - (showInspector_ ? inspectorWidth_ : 0.0f));
  sceneRect_.h = std::max(0.0f, viewport->Size.y - menuHeight - statusHeight);
  if (needsFrame_ && sceneRect_.w > 0 && sceneRect_.h > 0) frameAll();
}

void Editor::drawToolsPanel() {
  if (!showTools_) return;
  const ImGuiViewport* viewport = ImGui::GetMainViewport();
  ImGui::SetNextWindowPos(ImVec2(viewport->Pos.x, sceneRect_.y), ImGuiCond_Always);
  ImGui::SetNextWindowSize(ImVec2(toolsWidth_, sceneRect_.h), ImGuiCond_Always);
  ImGui::SetNextWindowSizeConstraints(ImVec2(220, 0), ImVec2(std::max(220.0f, viewport->Size.x * 0.45f), FLT_MAX));
  const ImGuiWindowFlags flags = ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoCollapse |
                                 ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoBringToFrontOnFocus;
  if (ImGui::Begin("Tools", nullptr, flags)) {
    // --- rho source
    if (ImGui::CollapsingHeader("ρ source", ImGuiTreeNodeFlags_DefaultOpen)) {
      ImGui::TextDisabled("grayscale image at the UVs: ρ = (2g - 1) · scale");
      ImGui::SetNextItemWidth(-70);
      if (ImGui::InputTextWithHint("##rhoPath", "image path", &rhoPathField_, ImGuiInputTextFlags_EnterReturnsTrue) &&
          !rhoPathField_.empty())
        loadRhoImage(rhoPathField_, rhoScale_);
      ImGui::SameLine();
      if (ImGui::Button("Browse")) openDialog(kOpenRho);
      double scale = rhoScale_;
      ImGui::SetNextItemWidth(120);
      if (ImGui::InputDouble("scale", &scale, 0.5, 1.0, "%.3g", ImGuiInputTextFlags_EnterReturnsTrue) &&
          scale != rhoScale_)
        setRhoScale(scale);
      ImGui::SameLine();
      ImGui::BeginDisabled(!haveRhoImage_ && !(doc_.rho.size() > 0 && doc_.rho.cwiseAbs().maxCoeff() > 0));
      if (ImGui::Button("Reset ρ")) clearRho();
      ImGui::EndDisabled();
      if (ImGui::IsItemHovered()) ImGui::SetTooltip("ρ = 0 everywhere: forgets the image and the paint (undoable)");
      // The global gain: one undo step per drag of the slider.
      float gain = static_cast<float>(rhoGain_);
      ImGui::SetNextItemWidth(120);
      const bool gainChanged = ImGui::DragFloat("gain", &gain, 0.01f, -100.0f, 100.0f, "%.3f");
      if (ImGui::IsItemActivated()) gainDragStart_ = rhoGain_;
      if (gainChanged) {
        rhoGain_ = gain;
        showRho();
      }
      if (ImGui::IsItemDeactivatedAfterEdit()) {
        const double finalGain = rhoGain_;
        rhoGain_ = gainDragStart_;
        setRhoGain(finalGain);
      }
      if (ImGui::IsItemHovered())
        ImGui::SetTooltip("the solver gets gain x the painted ρ; ρ is in 1 / (mesh length unit)");
      if (doc_.loaded() && doc_.rho.size() > 0) {
        // gain x rho without a copy (a negative gain swaps the ends); the radius was measured at load.
        const double a = rhoGain_ * doc_.rho.minCoeff(), c = rhoGain_ * doc_.rho.maxCoeff();
        const double lo = std::min(a, c), hi = std::max(a, c), radius = doc_.info.radius;
        ImGui::Text("ρ in [%.3g, %.3g] / unit; x radius: [%.3g, %.3g]", lo, hi, lo * radius, hi * radius);
      } else if (haveRhoImage_)
        ImGui::TextDisabled("%s (%d x %d), no mesh yet", fileName(rhoImagePath_).c_str(), rhoImage_.width,
                            rhoImage_.height);
      else
        ImGui::TextDisabled("no ρ image: ρ = 0 (the identity)");
    }

    // --- brush
    if (ImGui::CollapsingHeader("Brush (paint ρ)", ImGuiTreeNodeFlags_DefaultOpen)) {
      ImGui::Checkbox("paint with the left button (B)", &brushEnabled_);
      const char* modes[] = {"raise", "lower", "smooth", "erase", "set"};
      int mode = static_cast<int>(brush_.mode);
      if (ImGui::Combo("mode", &mode, modes, 5)) brush_.mode = static_cast<BrushMode>(mode);
      const char* falloffs[] = {"smooth", "linear", "constant", "sharp"};
      int falloff = static_cast<int>(brush_.falloff);
      if (ImGui::Combo("falloff", &falloff, falloffs, 4)) brush_.falloff = static_cast<Falloff>(falloff);
      float radius = static_cast<float>(brush_.radius), strength = static_cast<float>(brush_.strength);
      if (ImGui::SliderFloat("radius", &radius, 0.005f, 1.0f, "%.3f", ImGuiSliderFlags_Logarithmic))
        brush_.radius = radius;
      if (ImGui::SliderFloat("strength", &strength, 0.0f, 2.0f, "%.2f")) brush_.strength = strength;
      ImGui::Checkbox("mirror x", &brush_.mirror[0]);
      ImGui::SameLine();
      ImGui::Checkbox("y", &brush_.mirror[1]);
      ImGui::SameLine();
      ImGui::Checkbox("z", &brush_.mirror[2]);
      float spacing = static_cast<float>(brush_.spacing);
      if (ImGui::SliderFloat("spacing", &spacing, 0.02f, 2.0f, "%.2f x radius", ImGuiSliderFlags_Logarithmic))
        brush_.spacing = spacing;
      if (brush_.mode == BrushMode::Set) {
        float value = static_cast<float>(brush_.value);
        if (ImGui::SliderFloat("value", &value, -5.0f, 5.0f, "%.2f")) brush_.value = value;
      }
      ImGui::TextDisabled("live preview while stroking, converged solve on release");
      ImGui::BeginDisabled(undo_.empty());
      if (ImGui::Button("Undo (Ctrl+Z)")) undo();
      ImGui::EndDisabled();
      ImGui::SameLine();
      ImGui::BeginDisabled(redo_.empty());
      if (ImGui::Button("Redo (Ctrl+Y)")) redo();
      ImGui::EndDisabled();
    }

    // --- solver
    if (ImGui::CollapsingHeader("Solver", ImGuiTreeNodeFlags_DefaultOpen)) {
      const EigenVariant variants[] = {EigenVariant::Standard, EigenVariant::Generalized, EigenVariant::SpinXForm};
      if (ImGui::BeginCombo("variant", variantName(solveOptions_.variant))) {
        for (EigenVariant v : variants)
          if (ImGui::Selectable(variantName(v), solveOptions_.variant == v)) solveOptions_.variant = v;
        ImGui::EndCombo();
      }
      if (ImGui::IsItemHovered())
        ImGui::SetTooltip("standard: Eq. 7, converged\ngeneralized: Eq. 6, converged\nspinxform: SpinXForm v0.1, "
                          "3 inverse iterations");
      if (ImGui::BeginCombo("placement", placementName(solveOptions_.placement))) {
        for (Placement p : {Placement::Original, Placement::Unit})
          if (ImGui::Selectable(placementName(p), solveOptions_.placement == p)) solveOptions_.placement = p;
        ImGui::EndCombo();
      }
      const double minTolerance = 1e-14, maxTolerance = 1e-2;
      ImGui::SliderScalar("tolerance", ImGuiDataType_Double, &solveOptions_.tolerance, &minTolerance, &maxTolerance,
                          "%.0e", ImGuiSliderFlags_Logarithmic | ImGuiSliderFlags_AlwaysClamp);
      ImGui::SliderInt("max solves", &solveOptions_.maxIterations, 1, 1000, "%d", ImGuiSliderFlags_Logarithmic);
      ImGui::Checkbox("auto-solve on changes", &autoSolve_);

      ImGui::BeginDisabled(!doc_.loaded());
      if (ImGui::Button("Solve (Space)", ImVec2(140, 0))) requestSolve();
      ImGui::EndDisabled();
      ImGui::SameLine();
      ImGui::BeginDisabled(!solving());
      if (ImGui::Button("Cancel (Esc)")) cancelSolve();
      ImGui::EndDisabled();

      const SolveProgress progress = worker_.progress();
      if (solving()) {
        const char* spinner = "|/-\\";
        const int tick = static_cast<int>(ImGui::GetTime() * 8.0) % 4;
        ImGui::Text("%c %s", spinner[tick], progressText(progress).c_str());
      } else if (!lastSolveError_.empty()) {
        ImGui::PushStyleColor(ImGuiCol_Text, kErrorColor);
        ImGui::TextWrapped("Solve failed: %s", lastSolveError_.c_str());
        ImGui::PopStyleColor();
        if (lastSolve_.valid) ImGui::TextDisabled("showing the last good solution");
      } else if (!lastSolve_.valid) {
        ImGui::TextDisabled(doc_.loaded() ? "not solved yet" : "open a mesh (File > Open, or drop an .obj)");
      }
      if (lastSolve_.valid) drawSolveSummary(false);
    }

    // --- display
    if (ImGui::CollapsingHeader("Display", ImGuiTreeNodeFlags_DefaultOpen)) {
      int view = 0;
      for (int i = 0; i < 7; ++i)
        if (drawOptions_.view == kViews[i]) view = i;
      if (ImGui::Combo("view", &view, kViewLabels, 7)) drawOptions_.view = kViews[view];
      int mode = static_cast<int>(surfaceMode_);
      ImGui::RadioButton("original", &mode, 0);
      ImGui::SameLine();
      ImGui::RadioButton("deformed", &mode, 1);
      ImGui::SameLine();
      ImGui::RadioButton("side by side", &mode, 2);
      surfaceMode_ = static_cast<SurfaceMode>(mode);
      ImGui::Checkbox("wireframe", &drawOptions_.wireframe);
      ImGui::SameLine();
      ImGui::Checkbox("orthographic", &camera_.orthographic);
      ImGui::SliderFloat("UV scale", &drawOptions_.uvScale, 1.0f, 64.0f, "%.1f", ImGuiSliderFlags_Logarithmic);
      if (ImGui::Button("Frame all (Home)")) frameAll();
    }
  }
  toolsWidth_ = ImGui::GetWindowWidth();
  ImGui::End();
}

void Editor::drawSolveSummary(bool detailed) {
  const SpinResult& r = lastSolve_.result;
  if (!beginTable(detailed ? "##solveDetailed" : "##solveShort")) return;
  row("γ", format("%.10g", r.eigenvalue));
  row("residual", format("%.3g", r.eigenResidual) + (r.converged ? " (converged)" : " (not converged)"));
  if (detailed) row("residual floor", format("%.3g", r.residualFloor));
  row("solves", r.iterations);
  row("Q_mean", format("%.6f", r.qMean));
  row("Q_max", format("%.6f", r.qMax));
  if (detailed) {
    row("variant", variantName(lastSolve_.options.variant));
    row("Poisson residual", format("%.3g", r.poissonResidual));
    row("integrability", format("%.3g", r.integrabilityResidual));
    if (r.shift != 0) row("diagonal shift", format("%.3g", r.shift));
    row("generation", std::to_string(lastSolve_.generation));
  }
  const UpdateTimes& t = r.times;
  row("seconds", format("%.3f", lastSolve_.seconds) + (lastSolve_.solverRebuilt ? " (with set-up)" : ""));
  row("  assembly", format("%.3f", t.assembly));
  row("  factorisation", format("%.3f", t.factorization));
  row("  iterations", format("%.3f", t.iterations));
  row("  Poisson", format("%.3f", t.poisson));
  row("  quality", format("%.3f", t.quality));
  if (detailed && lastSolve_.solverRebuilt) {
    const SetupTimes& s = lastSolve_.setupTimes;
    row("set-up", format("%.3f", s.total()));
    row("  pattern", format("%.3f", s.pattern));
    row("  analysis", format("%.3f", s.analysis));
    row("  Laplacian", format("%.3f", s.laplacian));
  }
  ImGui::EndTable();
}

void Editor::drawInspectorPanel() {
  if (!showInspector_) return;
  const ImGuiViewport* viewport = ImGui::GetMainViewport();
  ImGui::SetNextWindowPos(ImVec2(viewport->Pos.x + viewport->Size.x - inspectorWidth_, sceneRect_.y), ImGuiCond_Always);
  ImGui::SetNextWindowSize(ImVec2(inspectorWidth_, sceneRect_.h), ImGuiCond_Always);
  const ImGuiWindowFlags flags = ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoCollapse |
                                 ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoBringToFrontOnFocus |
                                 ImGuiWindowFlags_NoResize;
  if (ImGui::Begin("Inspector", nullptr, flags)) {
    if (!doc_.loaded()) {
      ImGui::TextDisabled("no mesh");
    } else {
      const MeshInfo& i = doc_.info;
      ImGui::TextWrapped("%s", doc_.path.c_str());
      if (ImGui::CollapsingHeader("Mesh", ImGuiTreeNodeFlags_DefaultOpen) && beginTable("##mesh")) {
        row("vertices", i.nVertices);
        row("faces", i.nFaces);
        row("polygons", i.nPolygons);
        row("edges", i.nEdges);
        row("boundary loops", i.nBoundaryLoops);
        row("genus", i.genus);
        row("components", i.nComponents);
        row("Euler characteristic", i.eulerCharacteristic);
        row("unused vertices", i.nUnusedVertices);
        row("texture coordinates", i.hasUV ? "yes" : "no");
        row("texture",
            i.texturePath.empty() ? "none" : fileName(i.texturePath) + (i.textureMissing ? " (missing)" : ""));
        row("OBJ warnings", i.nWarnings);
        ImGui::EndTable();
        if (!i.texturePath.empty() && ImGui::IsItemHovered()) ImGui::SetTooltip("%s", i.texturePath.c_str());
        if (i.textureMissing) ImGui::TextColored(kWarningColor, "texture missing: %s", i.texturePath.c_str());
      }
      if (ImGui::CollapsingHeader("Solve statistics", ImGuiTreeNodeFlags_DefaultOpen)) {
        if (lastSolve_.valid)
          drawSolveSummary(true);
        else
          ImGui::TextDisabled("not solved yet");
        if (!lastSolveError_.empty()) ImGui::TextColored(kErrorColor, "last solve failed");
      }
    }
  }
  ImGui::End();
}

void Editor::drawStatusBar() {
  const ImGuiViewport* viewport = ImGui::GetMainViewport();
  const float h = ImGui::GetFrameHeight();
  ImGui::SetNextWindowPos(ImVec2(viewport->Pos.x, viewport->Pos.y + viewport->Size.y - h), ImGuiCond_Always);
  ImGui::SetNextWindowSize(ImVec2(viewport->Size.x, h), ImGuiCond_Always);
  ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(8, 2));
  ImGui::PushStyleVar(ImGuiStyleVar_WindowRounding, 0);
  const ImGuiWindowFlags flags = ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove |
                                 ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoBringToFrontOnFocus |
                                 ImGuiWindowFlags_NoFocusOnAppearing;
  if (ImGui::Begin("##status", nullptr, flags)) {
    if (solving()) {
      ImGui::TextUnformatted(progressText(worker_.progress()).c_str());
    } else if (!messages_.empty()) {
      const Message& m = messages_.back();
      const ImVec4 color = m.level == MessageLevel::Error     ? kErrorColor
                           : m.level == MessageLevel::Warning ? kWarningColor
                                                              : ImGui::GetStyleColorVec4(ImGuiCol_Text);
      if (m.count > 1)
        ImGui::TextColored(color, "%s (x%d)", m.text.c_str(), m.count);
      else
        ImGui::TextColored(color, "%s", m.text.c_str());
      if (ImGui::IsItemHovered()) ImGui::SetTooltip("View > Messages shows them all");
      if (ImGui::IsItemClicked()) showMessages_ = true;
    } else {
      ImGui::TextDisabled("ready");
    }
    if (doc_.loaded()) {
      char text[96];
      std::snprintf(text, sizeof text, "%d vertices  %d faces  %s%s", doc_.info.nVertices, doc_.info.nFaces,
                    surfaceModeName(surfaceMode_), camera_.orthographic ? "  ortho" : "");
      ImGui::SameLine(std::max(ImGui::GetCursorPosX() + 20, viewport->Size.x - ImGui::CalcTextSize(text).x - 12));
      ImGui::TextDisabled("%s", text);
    }
  }
  ImGui::End();
  ImGui::PopStyleVar(2);
}

void Editor::drawSceneOverlay() {
  ImDrawList* draw = ImGui::GetBackgroundDrawList();
  const ImU32 textColor = IM_COL32(235, 235, 235, 220), dimColor = IM_COL32(200, 200, 200, 160);
  // The brush ring at the cursor: the radius at the orbit target's depth, green to raise, purple to lower, white
  // otherwise (the colours of the rho view).
  const ImGuiIO& io = ImGui::GetIO();
  if (brushEnabled_ && doc_.loaded() && !hover_ && sceneRect_.contains(io.MousePos.x, io.MousePos.y)) {
    const float pixels = static_cast<float>(brush_.radius) / std::max(camera_.viewHeight(), 1e-12f) * sceneRect_.h;
    const ImU32 ring = brush_.mode == BrushMode::Raise   ? IM_COL32(40, 170, 80, 230)
                       : brush_.mode == BrushMode::Lower ? IM_COL32(140, 60, 180, 230)
                                                         : IM_COL32(240, 240, 240, 200);
    draw->AddCircle(io.MousePos, std::max(pixels, 3.0f), ring, 48, 2.0f);
  }
  if (!doc_.loaded()) {
    const char* hint = "Open a mesh: File > Open..., Open Recent, or drop an .obj here";
    const ImVec2 size = ImGui::CalcTextSize(hint);
    draw->AddText(ImVec2(sceneRect_.x + (sceneRect_.w - size.x) / 2, sceneRect_.y + (sceneRect_.h - size.y) / 2),
                  dimColor, hint);
    return;
  }
  const float pad = 8.0f;
  if (surfaceMode_ == SurfaceMode::SideBySide) {
    draw->AddText(ImVec2(sceneRect_.x + pad, sceneRect_.y + pad), textColor, "original");
    draw->AddText(ImVec2(sceneRect_.x + sceneRect_.w / 2 + pad, sceneRect_.y + pad), textColor,
                  doc_.hasDeformed ? "deformed" : "deformed (not solved yet)");
  } else if (surfaceMode_ == SurfaceMode::Deformed && !doc_.hasDeformed) {
    draw->AddText(ImVec2(sceneRect_.x + pad, sceneRect_.y + pad), dimColor, "not solved yet: press Space");
  }
  if (solving()) {
    const std::string text = progressText(worker_.progress());
    draw->AddText(ImVec2(sceneRect_.x + pad, sceneRect_.y + sceneRect_.h - ImGui::GetFontSize() - pad), textColor,
                  text.c_str());
  }
  // Labels of the renderer's colour bar (NDC x from 1 - 60 / width, i.e. 30 pixels from the right; y over the middle 70
  // %).
  const bool bar = drawOptions_.colorBar &&
                   (drawOptions_.view == render::View::Rho || drawOptions_.view == render::View::QuasiConformal);
  if (bar && sceneRect_.w > 120) {
    std::string top, middle, bottom;
    if (drawOptions_.view == render::View::Rho) {
      const double range = drawOptions_.rhoRange > 0
                               ? drawOptions_.rhoRange
                               : (doc_.rho.size() ? std::abs(rhoGain_) * doc_.rho.cwiseAbs().maxCoeff() : 0.0);
      top = format("%+.3g", range);
      middle = "0";
      bottom = format("%+.3g", -range);
    } else {
      top = "1.5";
      middle = "1.25";
      bottom = "1";
    }
    const float barLeft = sceneRect_.x + sceneRect_.w - 30.0f / framebufferScaleX_; // NDC 1 - 60 / width
    const float y0 = sceneRect_.y + 0.15f * sceneRect_.h, y1 = sceneRect_.y + 0.85f * sceneRect_.h;
    const float half = ImGui::GetFontSize() / 2;
    const std::pair<float, const std::string*> labels[] = {{y0, &top}, {(y0 + y1) / 2, &middle}, {y1, &bottom}};
    for (const auto& [y, label] : labels) {
      const float w = ImGui::CalcTextSize(label->c_str()).x;
      draw->AddText(ImVec2(barLeft - w - 6, y - half), textColor, label->c_str());
    }
  }
}

void Editor::drawHelpWindow() {
  ImGui::SetNextWindowSize(ImVec2(ImGui::GetFontSize() * 36.0f, 0), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowPos(ImGui::GetMainViewport()->GetCenter(), ImGuiCond_FirstUseEver, ImVec2(0.5f, 0.5f));
  if (ImGui::Begin("Keys and mouse", &showHelp_, ImGuiWindowFlags_NoSavedSettings)) {
    static const char* const kRows[][2] = {
        {"Left drag", "orbit (with the brush on: paint)"},
        {"Middle drag, Shift + left drag", "pan (with the brush on: middle only)"},
        {"Ctrl / Shift + left drag", "brush: inverted (raise <-> lower) / smooth"},
        {"Alt + left drag", "orbit with the brush on"},
        {"Wheel", "zoom"},
        {"Double-click", "orbit about the surface point under the cursor"},
        {"Home, numpad .", "frame all"},
        {"5, numpad 5", "perspective / orthographic"},
        {"W", "wireframe"},
        {"Tab", "original / deformed / side by side"},
        {"B", "brush on / off (left-drag paints rho)"},
        {"[  ]", "brush radius smaller / larger"},
        {"F", "brush radius follows the mouse; click sets it, Esc restores it"},
        {"Ctrl+Z", "undo the last rho edit"},
        {"Ctrl+Y, Ctrl+Shift+Z", "redo"},
        {"Space", "solve"},
        {"Esc", "cancel the solve"},
        {"Ctrl+O", "open a mesh"},
        {"Ctrl+I", "open a ρ image"},
        {"Ctrl+E", "export the deformed OBJ"},
        {"Ctrl+P", "screenshot"},
        {"F1", "this window"},
        {"Ctrl+Q", "quit"},
        {"Drop files", "an .obj opens it, an image loads it as ρ"},
    };
    if (beginTable("##keys", ImGui::GetFontSize() * 13.0f)) {
      for (const auto& r : kRows) row(r[0], r[1]);
      ImGui::EndTable();
    }
    ImGui::Separator();
    ImGui::TextDisabled("SpinPaint: spin transformations (Crane, Pinkall, Schröder 2011)");
  }
  ImGui::End();
}

void Editor::drawMessagesWindow() {
  ImGui::SetNextWindowSize(ImVec2(560, 300), ImGuiCond_FirstUseEver);
  if (ImGui::Begin("Messages", &showMessages_, ImGuiWindowFlags_NoSavedSettings)) {
    if (ImGui::Button("Clear")) messages_.clear();
    ImGui::Separator();
    ImGui::BeginChild("##log");
    for (const Message& m : messages_) {
      const ImVec4 color = m.level == MessageLevel::Error     ? kErrorColor
                           : m.level == MessageLevel::Warning ? kWarningColor
                                                              : ImGui::GetStyleColorVec4(ImGuiCol_Text);
      ImGui::PushStyleColor(ImGuiCol_Text, color);
      if (m.count > 1)
        ImGui::TextWrapped("%s (x%d)", m.text.c_str(), m.count);
      else
        ImGui::TextWrapped("%s", m.text.c_str());
      ImGui::PopStyleColor();
    }
    if (ImGui::GetScrollY() >= ImGui::GetScrollMaxY()) ImGui::SetScrollHereY(1.0f);
    ImGui::EndChild();
  }
  ImGui::End();
}

void Editor::drawDialogs() {
  if (!dialog_.draw()) return;
  const std::string path = dialog_.path();
  const int purpose = dialogPurpose_;
  dialogPurpose_ = kNone;
  switch (purpose) {
  case kOpenMesh:
    requestOpen(path);
    break;
  case kSaveSession:
    if (saveSession(path).ok() && afterSave_) afterSave_();
    afterSave_ = nullptr;
    break;
  case kOpenRho:
    loadRhoImage(path, rhoScale_);
    break;
  case kExport:
    exportDeformed(path, exportNormalised_ ? ExportFrame::Normalised : ExportFrame::Original);
    break;
  case kScreenshot:
    screenshot(path, screenshotOptions_);
    break;
  case kImportRhoFile:
    importRhoFile(path);
    break;
  case kExportRhoFile:
    exportRhoFile(path);
    break;
  case kExportRhoImage:
    exportRhoImage(path, rhoImageBits_);
    break;
  default:
    break;
  }
}

void Editor::drawModals() {
  const char* title = "Could not open the mesh";
  if (openLoadErrorPopup_) {
    ImGui::OpenPopup(title);
    openLoadErrorPopup_ = false;
  }
  ImGui::SetNextWindowPos(ImGui::GetMainViewport()->GetCenter(), ImGuiCond_Appearing, ImVec2(0.5f, 0.5f));
  if (ImGui::BeginPopupModal(title, nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
    ImGui::PushTextWrapPos(ImGui::GetFontSize() * 40.0f);
    ImGui::TextColored(kErrorColor, "%s", loadError_.c_str());
    ImGui::PopTextWrapPos();
    ImGui::Spacing();
    ImGui::TextDisabled(doc_.loaded() ? "The previous mesh is still open." : "No mesh is open.");
    if (ImGui::Button("OK", ImVec2(120, 0)) || ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Enter)) ||
        ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Escape))) {
      loadError_.clear();
      ImGui::CloseCurrentPopup();
    }
    ImGui::SameLine();
    if (ImGui::Button("Copy message")) ImGui::SetClipboardText(loadError_.c_str());
    ImGui::EndPopup();
  }

  const char* unsavedTitle = "Unsaved changes";
  if (openUnsavedPopup_) {
    ImGui::OpenPopup(unsavedTitle);
    openUnsavedPopup_ = false;
  }
  ImGui::SetNextWindowPos(ImGui::GetMainViewport()->GetCenter(), ImGuiCond_Appearing, ImVec2(0.5f, 0.5f));
  if (ImGui::BeginPopupModal(unsavedTitle, nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
    ImGui::Text("The painted ρ of %s has changes that no session holds.", fileName(doc_.path).c_str());
    ImGui::TextDisabled(sessionPath_.empty() ? "Save asks for a session file." : "Save writes %s.",
                        fileName(sessionPath_).c_str());
    int answer = -1;
    if (ImGui::Button("Save", ImVec2(120, 0))) answer = 0;
    ImGui::SameLine();
    if (ImGui::Button("Don't save", ImVec2(120, 0))) answer = 1;
    ImGui::SameLine();
    if (ImGui::Button("Cancel", ImVec2(120, 0)) || ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Escape))) answer = 2;
    if (answer >= 0) {
      ImGui::CloseCurrentPopup();
      answerUnsavedPrompt(answer);
    }
    ImGui::EndPopup();
  }

  const char* recoveryTitle = "Recover unsaved work?";
  if (openRecoveryPopup_) {
    ImGui::OpenPopup(recoveryTitle);
    openRecoveryPopup_ = false;
  }
  ImGui::SetNextWindowPos(ImGui::GetMainViewport()->GetCenter(), ImGuiCond_Appearing, ImVec2(0.5f, 0.5f));
  if (ImGui::BeginPopupModal(recoveryTitle, nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
    ImGui::TextUnformatted("The last run of SpinPaint ended with unsaved changes; they were autosaved.");
    ImGui::TextDisabled("%s", settings_.recoveryPath.c_str());
    if (ImGui::Button("Recover", ImVec2(120, 0))) {
      ImGui::CloseCurrentPopup();
      recover();
    }
    ImGui::SameLine();
    if (ImGui::Button("Discard", ImVec2(120, 0))) {
      ImGui::CloseCurrentPopup();
      discardRecovery();
    }
    ImGui::SameLine();
    if (ImGui::Button("Later", ImVec2(120, 0))) {
      ImGui::CloseCurrentPopup();
      postponeRecovery();
    }
    ImGui::EndPopup();
  }
}

} // namespace spin::app
