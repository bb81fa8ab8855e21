#pragma once
// A coarse stand-in of a large mesh for drawing while the view moves (the aim: no frame longer than 50 ms
// while painting a million faces, on a software rasteriser as on a GPU). A software rasteriser's frame costs
// its triangles (llvmpipe at 1280x800 on this 2-core machine: 198 ms for 995k faces, 36 ms for 30k, 43 ms for
// 50k, 20 ms for 5k), so the editor draws this copy of about kStandInFaces triangles while the camera or a brush
// moves, and the mesh itself once they stop.
//
// The stand-in is the mesh decimated by edge collapses (decimate.h: its vertices are a subset of the mesh's),
// kept in the mesh's vertex numbers, so any surface of the mesh (the original, a solution, a target) is drawn
// coarse by reading its positions at those vertices. Per-face values (rho, the quasi-conformal error, the
// mask) go to it as the area-weighted mean of the fine faces whose centroids are nearest to each coarse face
// (FaceTransfer, which the proxy preview uses for rho too). The vertices of UV seams and material borders are
// not collapsed, so no coarse face crosses one; each coarse corner takes the UV of its vertex in the fine face
// around it nearest to the coarse face's centroid (the coarse face's side of a seam), and each coarse face the
// material of the fine face under it nearest its centroid.

#include "spin/base/cancel.h"
#include "spin/base/status.h"
#include "spin/mesh/tri_mesh.h"

#include <Eigen/Core>
#include <functional>
#include <vector>

namespace spin {

/// Meshes of at least this many faces get a stand-in in the editor.
constexpr int kStandInMinFaces = 200000;
/// The stand-in's size: a painting frame at 995k faces drawing it took 44 ms (30k), 53 ms (50k).
constexpr int kStandInFaces = 30000;

/// Per-face values of a fine mesh carried to the faces of a coarse one: the area-weighted mean of the fine faces
/// mapped to each coarse face (their integral kept); a coarse face that none maps to takes the value of
/// `fallback`, a fine face at one of its corners.
struct FaceTransfer {
  std::vector<int> target;    // #fine F: the coarse face nearest to the fine face's centroid
  Eigen::VectorXd fineArea;   // #fine F
  Eigen::VectorXd mappedArea; // #coarse F: the fine area mapped to it
  std::vector<int> fallback;  // #coarse F
  /// Values per coarse face from values per fine face (#fine F).
  Eigen::VectorXd apply(const Eigen::VectorXd& perFineFace) const;
};

/// The coarse face a fine face maps to: nearest(fineFace, its centroid, the previous fine face's coarse face).
using NearestCoarseFace = std::function<int(int, const Eigen::Vector3d&, int)>;
/// Maps the faces of `fine` to the coarse faces `coarseF` (in fine's vertex numbers) by `nearest`. False when
/// cancelled.
bool buildFaceTransfer(const TriMesh& fine, const Eigen::MatrixX3i& coarseF, const NearestCoarseFace& nearest,
                       const CancelToken& cancel, FaceTransfer& out);

struct StandIn {
  Eigen::MatrixX3i F;        // the coarse triangles, in the fine mesh's vertex numbers
  Eigen::MatrixXd cornerUV;  // #F x 6 (u0 v0 u1 v1 u2 v2); empty when the mesh has no UVs
  std::vector<int> fineFace; // #F: a fine face under each coarse face (whose material it is drawn with)
  FaceTransfer transfer;
  int nFaces() const { return static_cast<int>(F.rows()); }
};

/// Builds the stand-in of `fine` with about targetFaces triangles. The vertices of UV seams and, with faceLabel
/// (one per face: its material), of the borders between labels are kept, so no coarse face crosses either.
/// Each fine face maps to a coarse face of its own connected part. InvalidInput when the mesh is not solvable
/// (decimate.h needs a manifold), not larger than the target, or decimates to more than max(2 targetFaces,
/// faces / 4) (seams and borders everywhere); Cancelled when the token was cancelled.
Status buildStandIn(const TriMesh& fine, int targetFaces, StandIn& out, const CancelToken& cancel = CancelToken(),
                    const std::vector<int>* faceLabel = nullptr);

} // namespace spin
