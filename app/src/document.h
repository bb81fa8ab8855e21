#pragma once
// The document: one mesh (as read from its OBJ and as the validated TriMesh the numerics use), the painted rho
// and where it came from, the gain, the mask, the last good solution, the history of edits and the dirty flag.
//
// Plain data with a few operations; it knows nothing of the solver thread, the window or ImGui. Whoever
// changes rho, the mask or the solution bumps the matching revision (rhoChanged(), ...), and the viewport
// uploads what changed before it draws. An edit that the user can undo starts with beginEdit(), which saves
// the state before it in the history.

#include "spin/base/status.h"
#include "spin/editing/brush.h"
#include "spin/io/image.h"
#include "spin/io/mesh_io.h"
#include "spin/io/obj_io.h"
#include "spin/mesh/bvh.h"
#include "spin/mesh/mesh_repair.h"
#include "spin/mesh/tri_mesh.h"
#include "spin/solver/boundary_edit.h"
#include "spin/solver/spin_solver.h"

#include <Eigen/Core>
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace spin::app {

/// What the inspector shows of a loaded mesh (computed once per load).
struct MeshInfo {
  int nVertices = 0, nFaces = 0, nEdges = 0, nPolygons = 0;
  int nBoundaryLoops = 0, genus = 0, nComponents = 0, eulerCharacteristic = 0;
  std::string genusText = "0"; // the Inspector's: per part for several, "not defined ..." with problems
  int nUnusedVertices = 0;     // `v` lines no face uses
  bool hasUV = false;
  std::string texturePath; // first non-empty map_Kd of the model, "" when none
  bool textureMissing = false;
  int nWarnings = 0; // of the OBJ reader
  double radius = 1; // of the bounding sphere about the bounding box's centre (rho x radius is dimensionless)
};

/// A mesh with everything the editor derives from it once, made off the UI thread (prepareMesh) and then
/// adopted by the document in one cheap step.
struct PreparedMesh {
  std::string path; // absolute
  ObjModel model;
  std::shared_ptr<const TriMesh> mesh;
  MeshInfo info;
  TriangleBvh bvh;                       // ray casts on the original surface
  std::shared_ptr<BrushPainter> painter; // adjacency, centroids and areas for the brush
  std::vector<std::string> warnings;     // of the reader, and a missing texture
  std::optional<RepairOptions> repair;   // the repair made on the file as read (sessions repeat it)
  RepairReport repairReport;             // what it did
};

/// Reads, checks and prepares a mesh; with `repair`, repairs the model as read first. A mesh with problems that
/// block the solve (mesh->problems) is prepared all the same: it draws, and waits for a repair. `progress`
/// (optional) hears the stage ("reading", "repairing", "checking", "picking structures") and may return false
/// to stop between stages (then Cancelled). Thread-safe: touches nothing else.
Status prepareMesh(const std::string& path, PreparedMesh& out,
                   const std::function<bool(const char* stage)>& progress = nullptr,
                   const std::optional<RepairOptions>& repair = std::nullopt);

/// The grayscale image rho was read from (SpinXForm's mapping through the UVs) and its scale.
struct RhoImageSource {
  std::string path; // absolute; "" when none
  GrayImage image;
  bool loaded = false;
  double scale = 5.0;
  std::filesystem::file_time_type time{}; // of the file when it was read (the watcher compares)
};

/// What undo and redo restore.
struct DocumentState {
  Eigen::VectorXd rho;
  double gain = 1.0;
  double scale = 5.0;
  Eigen::VectorXd mask; // empty: no mask
  BoundarySpec boundary;
  // A repair's step: the whole mesh before it (or after it, on the redo side); null for other edits.
  std::shared_ptr<PreparedMesh> mesh;
  std::size_t bytes() const {
    return static_cast<std::size_t>(rho.size() + mask.size()) * sizeof(double) +
           boundary.handles.size() * sizeof(BoundaryHandle) +
           (boundary.base ? boundary.base->size() * sizeof(Eigen::Vector3d) : 0) +
           (mesh && mesh->mesh ? static_cast<std::size_t>(mesh->mesh->nFaces()) * 400 : 0); // model, BVH, brush
  }
};

/// Undo and redo stacks of document states, bounded in memory (the oldest go first).
class History {
public:
  static constexpr std::size_t kBytes = 512u << 20;
  /// The state before an edit; forgets what could be redone.
  void push(DocumentState before);
  /// @return the state to restore, or nothing; `current` goes onto the other stack.
  std::optional<DocumentState> undo(DocumentState current);
  std::optional<DocumentState> redo(DocumentState current);
  void clear() { undo_.clear(), redo_.clear(); }
  /// What undo / redo would restore (nullptr when nothing).
  const DocumentState* nextUndo() const { return undo_.empty() ? nullptr : &undo_.back(); }
  const DocumentState* nextRedo() const { return redo_.empty() ? nullptr : &redo_.back(); }
  std::size_t undoDepth() const { return undo_.size(); }
  std::size_t redoDepth() const { return redo_.size(); }

private:
  std::vector<DocumentState> undo_, redo_;
};

class Document {
public:
  // === The mesh (replaced whole by adopt)
  std::string path; // "" until a mesh is loaded
  ObjModel model;
  std::shared_ptr<const TriMesh> mesh;
  std::uint64_t meshVersion = 0; // bumped by every successful load
  MeshInfo info;
  TriangleBvh bvh;                       // of the original surface
  std::shared_ptr<BrushPainter> painter; // per mesh
  std::optional<RepairOptions> repair;   // the repair made on the file (none: the file as it is)
  RepairReport repairReport;
  bool repairedOnOpen = false; // the repair came with the open (a session's), not from the Repair dialog
  bool loaded() const { return mesh != nullptr; }
  /// The size everything relative is measured by: the mesh's bounding radius (1 with no mesh or a flat one).
  double modelRadius() const {
    const double r = loaded() ? info.radius : 1.0;
    return r > 0 && r < 1e300 ? r : 1.0;
  }
  /// The mesh file's folder ("." without a mesh) and name without its extension ("spinpaint" without one), and
  /// a file beside it named stem + suffix: where the dialogs propose to save.
  std::string folder() const;
  std::string stem() const;
  std::string besideMesh(const std::string& suffix) const;

  // === rho: the solver sees gain * rho (effectiveRho)
  Eigen::VectorXd rho; // #F painted rho per face (zeros without a rho source)
  double gain = 1.0;
  RhoImageSource image;
  Eigen::VectorXd mask; // #F in [0, 1]: where filters and Reset act; empty = everywhere (no mask)
  Eigen::VectorXd effectiveRho() const;
  /// The mask's value at face f (1 without a mask).
  double maskAt(int f) const { return mask.size() ? mask[f] : 1.0; }

  // === The boundary condition (open meshes): free, or target tangents built from handles and whole-loop turns
  BoundarySpec boundary;
  void boundaryChanged() { ++boundaryRevision; }
  /// The tangents T of the boundary vertices (#V by 3, zero inside) and the vertex normals N of the original
  /// surface: the frame the boundary's handles turn in (computed once per mesh and kind).
  const Eigen::MatrixX3d& boundaryTangents(BoundaryTangent kind) const;
  const Eigen::MatrixX3d& vertexNormalField() const;
  /// The target tangents T~ of `boundary` (#V, zero inside), cached until the boundary or the kind changes.
  std::shared_ptr<const std::vector<Eigen::Vector3d>> boundaryTargets(BoundaryTangent kind) const;

  // === The last good solution
  Eigen::MatrixX3d deformed;         // #V by 3
  bool hasDeformed = false;          // deformed holds a solution of this mesh
  std::uint64_t shownGeneration = 0; // solver generation of `deformed`
  Eigen::VectorXd quality;           // #F quasi-conformal error of `deformed` (empty when not computed)

  // === A target deformation of the same mesh (a projection's, Sec. 7.2): drawn as a ghost or beside
  std::shared_ptr<const Eigen::MatrixX3d> target; // #V by 3, or none
  void targetChanged() { ++targetRevision; }

  // === Change tracking: the viewport uploads what changed since it last drew
  std::uint64_t rhoRevision = 0, maskRevision = 0, deformedRevision = 0, targetRevision = 0, boundaryRevision = 0;
  void rhoChanged() { ++rhoRevision; }
  void maskChanged() { ++maskRevision; }
  void deformedChanged() { ++deformedRevision; }

  // === Edits, history, unsaved changes
  History history;
  bool liveEdit = false;       // a stroke or a slider drag is in progress (watchers and autosave wait)
  bool dirty = false;          // edits that no session file holds
  std::uint64_t editCount = 0; // every edit (the autosave clock starts at the first one it has not saved)
  /// Before an undoable edit: saves the state in the history and marks the document edited.
  void beginEdit();
  void markEdited() { dirty = true, ++editCount; }
  DocumentState state() const { return {rho, gain, image.scale, mask, boundary, nullptr}; }
  /// Puts a state back (rho, gain, scale, mask, boundary) and marks the document edited.
  void restore(DocumentState state);
  bool undo();
  bool redo();

  // === Previews: a tool shows a tentative edit live (a filter, a bump); applying keeps it as one undoable edit,
  // cancelling puts the state before it back exactly. Another edit (beginEdit, redo) applies an open preview
  // first, undo cancels it and a new mesh drops it, so a tool checks previewOpen(this) to know whether its
  // preview still runs.
  /// Opens a preview owned by `owner` (applying another owner's first); a no-op when `owner`'s is open.
  void beginPreview(const void* owner);
  bool previewOpen(const void* owner) const { return previewBase_ && previewOwner_ == owner; }
  bool anyPreviewOpen() const { return previewBase_.has_value(); }
  /// The state when the open preview began.
  const DocumentState& previewBase() const { return *previewBase_; }
  void applyPreview();
  void cancelPreview();

  /// Takes a prepared mesh: a new meshVersion, rho = 0, no mask, boundary, target, solution or history, and
  /// (replacing another mesh) no rho image and gain 1 (`keepHistory`: a repair or its undo, which hold the other
  /// mesh in the history and keep the image, whose rho is recomputed on the new faces).
  void adopt(PreparedMesh prepared, bool keepHistory = false);
  /// Moves the mesh out (for the history of a repair); adopt() puts one back.
  PreparedMesh takeMesh();
  /// rho from the loaded image at the current scale (zeros without one). @return the image's failure, if any
  Status recomputeRhoFromImage();

private:
  // Caches of the boundary's frames and targets, keyed by what they were made from.
  struct BoundaryCache {
    std::uint64_t meshVersion = 0, revision = 0;
    int kind = -1;
    Eigen::MatrixX3d value;
    std::shared_ptr<const std::vector<Eigen::Vector3d>> targets;
  };
  mutable BoundaryCache tangentCache_[2], normalCache_, targetCache_;

  std::optional<DocumentState> previewBase_;
  const void* previewOwner_ = nullptr;
  bool previewWasDirty_ = false;
};

/// The path made absolute and normal, or as it was when that fails.
std::string absoluteOrSame(const std::string& path);

} // namespace spin::app
