#include "document.h"

#include "file_dialog.h"

#include "spin/io/rho_source.h"
#include "spin/mesh/geometry.h"

#include <algorithm>
#include <filesystem>

namespace fs = std::filesystem;

namespace spin::app {

std::string absoluteOrSame(const std::string& path) {
  std::error_code ec;
  const fs::path p = fs::absolute(path, ec);
  return ec ? path : p.lexically_normal().string();
}

// === Preparing a mesh (any thread)

namespace {

double boundingRadius(const Eigen::MatrixX3d& P) {
  if (P.rows() == 0) return 1.0;
  const Eigen::RowVector3d lo = P.colwise().minCoeff(), hi = P.colwise().maxCoeff();
  const Eigen::RowVector3d centre = 0.5 * (lo + hi);
  return std::max((P.rowwise() - centre).rowwise().norm().maxCoeff(), 1e-9);
}

MeshInfo describe(const ObjModel& model, const TriMesh& m, std::vector<std::string>& warnings) {
  MeshInfo info;
  info.nVertices = m.nVertices();
  info.nFaces = m.nFaces();
  info.nEdges = m.nEdges();
  info.nPolygons = model.nPolygons();
  info.nBoundaryLoops = m.nBoundaryLoops();
  info.genus = m.genus;
  {
    const std::string g = genusText(m); // "genus 1", per part for several, or why it is not defined
    info.genusText = g.rfind("genus ", 0) == 0 ? g.substr(6) : g.rfind("genus: ", 0) == 0 ? g.substr(7) : g;
  }
  info.nComponents = m.nComponents;
  info.eulerCharacteristic = m.eulerCharacteristic;
  info.nUnusedVertices = static_cast<int>(std::count(m.objToVertex.begin(), m.objToVertex.end(), -1));
  info.hasUV = m.hasUV;
  info.nWarnings = static_cast<int>(model.warnings.size());
  info.radius = boundingRadius(m.V);
  for (const std::string& t : model.diffuseTextures)
    if (!t.empty()) {
      info.texturePath = t;
      break;
    }
  if (!info.texturePath.empty()) {
    std::error_code ec;
    info.textureMissing = !fs::is_regular_file(info.texturePath, ec);
    if (info.textureMissing) warnings.push_back("texture not found: " + info.texturePath);
  } else {
    // readObj leaves a missing map_Kd out of diffuseTextures and says so in a warning
    // ("...: texture 'NAME' of material 'M' not found (looked for PATH)"): show that path as missing.
    const std::string key = "not found (looked for ";
    for (const std::string& w : model.warnings) {
      const std::size_t at = w.find(key);
      if (w.find(": texture '") == std::string::npos || at == std::string::npos || w.back() != ')') continue;
      info.texturePath = w.substr(at + key.size(), w.size() - 1 - (at + key.size()));
      info.textureMissing = true;
      break;
    }
  }
  return info;
}

} // namespace

Status prepareMesh(const std::string& path, PreparedMesh& out, const std::function<bool(const char*)>& progress,
                   const std::optional<RepairOptions>& repair) {
  const auto goOn = [&](const char* stage) { return !progress || progress(stage); };
  const auto cancelled = [] { return Status::cancelled("opening the mesh was cancelled"); };
  PreparedMesh p;
  p.path = absoluteOrSame(path);
  if (!goOn("reading")) return cancelled();
  Status s = readMesh(path, p.model); // any format read: OBJ, PLY, STL, OFF, glTF (docs/formats.md)
  if (!s.ok()) return s;
  if (repair) {
    if (!goOn("repairing")) return cancelled();
    ObjModel fixed;
    s = repairModel(p.model, *repair, fixed, p.repairReport);
    if (!s.ok()) return s;
    p.model = std::move(fixed);
    p.repair = repair;
  }
  if (!goOn("checking")) return cancelled();
  auto mesh = std::make_shared<TriMesh>();
  s = buildTriMeshReporting(p.model, *mesh);
  if (!s.ok()) return s;
  if (!goOn("building picking structures")) return cancelled();
  p.warnings = p.model.warnings;
  p.info = describe(p.model, *mesh, p.warnings);
  p.bvh = TriangleBvh(mesh->V, mesh->F);
  p.painter = std::make_shared<BrushPainter>(*mesh); // refers to *mesh, which the shared_ptr keeps in place
  p.mesh = std::move(mesh);
  out = std::move(p);
  return Status::success();
}

// === History

void History::push(DocumentState before) {
  undo_.push_back(std::move(before));
  redo_.clear();
  std::size_t bytes = 0;
  for (const DocumentState& s : undo_) bytes += s.bytes();
  while (bytes > kBytes && undo_.size() > 1) {
    bytes -= undo_.front().bytes();
    undo_.erase(undo_.begin());
  }
}

std::optional<DocumentState> History::undo(DocumentState current) {
  if (undo_.empty()) return std::nullopt;
  redo_.push_back(std::move(current));
  DocumentState previous = std::move(undo_.back());
  undo_.pop_back();
  return previous;
}

std::optional<DocumentState> History::redo(DocumentState current) {
  if (redo_.empty()) return std::nullopt;
  undo_.push_back(std::move(current));
  DocumentState next = std::move(redo_.back());
  redo_.pop_back();
  return next;
}

// === Document

std::string Document::folder() const {
  return loaded() ? fs::path(path).parent_path().string() : std::string(".");
}

std::string Document::stem() const {
  return loaded() ? fs::path(path).stem().string() : std::string("spinpaint");
}

std::string Document::besideMesh(const std::string& suffix) const {
  return (fs::path(folder()) / (stem() + suffix)).string();
}

Eigen::VectorXd Document::effectiveRho() const {
  return gain == 1.0 ? rho : Eigen::VectorXd(gain * rho);
}

void Document::beginEdit() {
  if (!loaded()) return;
  if (previewBase_) applyPreview();
  markEdited();
  history.push(state());
}

void Document::restore(DocumentState s) {
  markEdited();
  rho = std::move(s.rho);
  gain = s.gain;
  image.scale = s.scale;
  if (mask.size() != s.mask.size() || mask != s.mask) maskChanged();
  mask = std::move(s.mask);
  if (boundary != s.boundary) boundaryChanged();
  boundary = std::move(s.boundary);
  rhoChanged();
}

bool Document::undo() {
  if (!loaded()) return false;
  if (previewBase_) { // undo during a preview takes the preview back
    cancelPreview();
    return true;
  }
  std::optional<DocumentState> s = history.undo(state());
  if (!s) return false;
  restore(std::move(*s));
  return true;
}

bool Document::redo() {
  if (!loaded()) return false;
  if (previewBase_) applyPreview(); // a new edit: nothing is left to redo
  std::optional<DocumentState> s = history.redo(state());
  if (!s) return false;
  restore(std::move(*s));
  return true;
}

void Document::beginPreview(const void* owner) {
  if (!loaded() || previewOpen(owner)) return;
  if (previewBase_) applyPreview();
  previewBase_ = state();
  previewOwner_ = owner;
  previewWasDirty_ = dirty;
}

void Document::applyPreview() {
  if (!previewBase_) return;
  DocumentState base = std::move(*previewBase_);
  previewBase_.reset();
  previewOwner_ = nullptr;
  history.push(std::move(base));
  markEdited();
}

void Document::cancelPreview() {
  if (!previewBase_) return;
  DocumentState base = std::move(*previewBase_);
  previewBase_.reset();
  previewOwner_ = nullptr;
  restore(std::move(base));
  dirty = previewWasDirty_;
}

void Document::adopt(PreparedMesh p, bool keepHistory) {
  // Another mesh starts clean: no rho image (its rho belonged to the old mesh's UVs), gain 1. An image chosen
  // while no mesh was open is the first mesh's; a repair or its undo keeps the image of the same model.
  if (!keepHistory && loaded()) {
    image = RhoImageSource{};
    gain = 1.0;
  }
  previewBase_.reset();
  previewOwner_ = nullptr;
  path = std::move(p.path);
  model = std::move(p.model);
  mesh = std::move(p.mesh);
  info = std::move(p.info);
  bvh = std::move(p.bvh);
  painter = std::move(p.painter);
  repair = std::move(p.repair);
  repairReport = p.repairReport;
  repairedOnOpen = !keepHistory && repair.has_value();
  ++meshVersion;
  if (keepHistory) {
    markEdited();
  } else {
    dirty = false;
    history.clear(); // rho of another mesh cannot come back
  }
  mask.resize(0);
  boundary = BoundarySpec{};
  boundaryChanged();
  target.reset();
  targetChanged();
  deformed = mesh->V;
  hasDeformed = false;
  shownGeneration = 0;
  quality.resize(0);
  rho = Eigen::VectorXd::Zero(mesh->nFaces());
  rhoChanged();
  maskChanged();
  deformedChanged();
}

PreparedMesh Document::takeMesh() {
  PreparedMesh p;
  p.path = path;
  p.model = std::move(model);
  p.mesh = std::move(mesh);
  p.info = info;
  p.bvh = std::move(bvh);
  p.painter = std::move(painter);
  p.repair = repair;
  p.repairReport = repairReport;
  model = ObjModel();
  mesh.reset();
  painter.reset();
  return p;
}

const Eigen::MatrixX3d& Document::boundaryTangents(BoundaryTangent kind) const {
  BoundaryCache& c = tangentCache_[kind == BoundaryTangent::Central ? 1 : 0];
  if (!loaded()) {
    c.value.resize(0, 3);
    return c.value;
  }
  if (c.meshVersion != meshVersion || c.kind < 0) {
    const std::vector<Eigen::Vector3d> t = tangentsOf(*mesh, mesh->V, kind == BoundaryTangent::Central);
    c.value = Eigen::MatrixX3d::Zero(mesh->nVertices(), 3);
    for (int v = 0; v < mesh->nVertices(); ++v) c.value.row(v) = t[v].transpose();
    c.meshVersion = meshVersion, c.kind = static_cast<int>(kind);
  }
  return c.value;
}

const Eigen::MatrixX3d& Document::vertexNormalField() const {
  BoundaryCache& c = normalCache_;
  if (!loaded()) {
    c.value.resize(0, 3);
    return c.value;
  }
  if (c.meshVersion != meshVersion || c.kind < 0) {
    c.value = vertexNormals(mesh->V, mesh->F);
    c.meshVersion = meshVersion, c.kind = 0;
  }
  return c.value;
}

std::shared_ptr<const std::vector<Eigen::Vector3d>> Document::boundaryTargets(BoundaryTangent kind) const {
  BoundaryCache& c = targetCache_;
  if (!loaded()) return nullptr;
  if (!c.targets || c.meshVersion != meshVersion || c.revision != boundaryRevision ||
      c.kind != static_cast<int>(kind)) {
    c.targets = std::make_shared<const std::vector<Eigen::Vector3d>>(
        spin::boundaryTargets(*mesh, boundary, boundaryTangents(kind), vertexNormalField()));
    c.meshVersion = meshVersion, c.revision = boundaryRevision, c.kind = static_cast<int>(kind);
  }
  return c.targets;
}

Status Document::recomputeRhoFromImage() {
  if (!loaded()) return Status::success();
  Status s;
  rho = Eigen::VectorXd::Zero(mesh->nFaces());
  if (image.loaded) {
    Eigen::VectorXd fromImage;
    s = rhoFromImage(*mesh, image.image, image.scale, fromImage);
    if (s.ok())
      rho = std::move(fromImage);
    else
      s.message = fileName(path) + ": " + s.message + " (ρ = 0)";
  }
  rhoChanged();
  return s;
}

} // namespace spin::app
