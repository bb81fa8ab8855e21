#pragma once
// The multiresolution preview of a large mesh: a brush dab on a million faces is previewed on a
// coarse stand-in of the surface, not with the fine factor.
//
// Built once per mesh (on the solver's thread, after its set-up):
// - the proxy: the mesh decimated to about targetFaces triangles by edge collapses (decimate.h: its vertices are
//   a subset of the mesh's, its topology the mesh's), with a SpinSolver of its own;
// - for each fine vertex, the proxy face nearest to it and the barycentric coordinates there (lambda's lift);
// - for each fine face, the proxy face nearest to its centroid (rho's transfer, by area).
// Each preview: rho averaged by area onto the proxy's faces, the proxy's eigenproblem stepped with the proxy's
// factor of the last solve (kProxyPreviewSteps preview steps; solved where it has none) and reconstructed on the
// proxy, and the change the proxy sees lifted to the fine mesh:
// - after a converged fine solve (its base): the fine surface of that solve moved by the proxy's displacement
//   since its own solve of the base's rho, interpolated at each fine vertex (lambda likewise, after aligning the
//   proxy's lambda to its base by the best quaternion factor). No fine factorisation and no fine Poisson solve:
//   the proxy's steps and O(F). The error scales with the change since the last solve, not with the whole
//   deformation; a preview of the last solve's rho gives that solve's surface back;
// - before any fine solve: the proxy's lambda, interpolated, and the fine surface integrated from it with the
//   fine mesh's pre-factored Laplacian (SpinSolver::reconstruct); a lifted displacement would show the proxy's
//   edges as creases when it is the whole deformation.
// The converged fine solve still follows when the stroke ends. Its distance to the converged surface and its
// cost: docs/performance.md, "The multiresolution preview".

#include "spin/base/status.h"
#include "spin/mesh/stand_in.h"
#include "spin/mesh/tri_mesh.h"
#include "spin/solver/spin_solver.h"

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <vector>

namespace spin {

/// Meshes of at least this many faces preview on a proxy when SpinSolver::prepareProxyPreview is called with
/// the default size; below it the previous factor's preview is faster (docs/performance.md).
constexpr int kProxyPreviewMinFaces = 200000;
/// The proxy's size by default.
constexpr int kProxyPreviewFaces = 50000;
/// The proxy's preview steps (SpinSolver::preview on the proxy, with its factor of the last solve's rho), or
/// options.previewIterations when that is more: at 110k faces 4 steps were 16 times nearer the converged
/// surface than 2, for 0.06 s more (docs/performance.md).
constexpr int kProxyPreviewSteps = 4;

class ProxyPreview {
public:
  /// Builds the proxy of `fine` (one connected part) with about targetFaces triangles. status() fails when
  /// the decimation does not give a solvable surface of the same topology; the caller then keeps the
  /// previous factor's preview. The cancel token is polled between the stages.
  ProxyPreview(const TriMesh& fine, int targetFaces, const CancelToken& cancel = CancelToken());
  ~ProxyPreview();
  ProxyPreview(const ProxyPreview&) = delete;
  ProxyPreview& operator=(const ProxyPreview&) = delete;

  const Status& status() const { return status_; }
  const TriMesh& proxy() const { return *proxy_; }

  /// rho per proxy face: the area-weighted mean of the fine faces whose centroids are nearest to it (a proxy
  /// face that none is nearest to takes the rho of a fine face at one of its corners).
  Eigen::VectorXd transferRho(const Eigen::VectorXd& fineRho) const;
  /// lambda per fine vertex: the proxy's lambda interpolated at the vertex's nearest proxy point.
  Eigen::MatrixX4d liftLambda(const Eigen::MatrixX4d& proxyLambda) const;

  /// The preview of rho on the fine mesh (see the header comment); `fine` is the fine mesh's solver (its last
  /// solve is the base once rebase() saw it). preview = true, converged = false; eigenvalue, residual and
  /// iterations are the proxy's; from a base, the Poisson residuals are not computed (0).
  SpinResult preview(SpinSolver& fine, const Eigen::VectorXd& fineRho, const SpinOptions& options,
                     const CancelToken& cancel);

  /// Makes the fine solver's last solve (its lambda and rho, and finePositions, its surface) the base of the
  /// next previews: one proxy solve of that rho (SpinSolver::solve calls this at its end). False when there is
  /// no such solve or the proxy's solve failed (the previews then start from the input).
  bool rebase(const SpinSolver& fine, const Eigen::MatrixX3d& finePositions, const SpinOptions& options,
              const CancelToken& cancel);

private:
  Status build(const TriMesh& fine, int targetFaces, const CancelToken& cancel);
  Status status_;
  std::shared_ptr<TriMesh> proxy_;
  std::unique_ptr<SpinSolver> solver_;
  std::vector<int> proxyToFine_; // #proxy V: the fine vertex it is
  std::vector<int> vertexFace_;  // #fine V: the nearest proxy face
  Eigen::MatrixX3d vertexBary_;  // #fine V: barycentric coordinates in it
  FaceTransfer transfer_;        // rho's transfer: each fine face to the proxy face nearest its centroid
  // What the previews' change is measured from: the fine solver's last solve and the proxy's solve of its rho.
  struct Base {
    Eigen::MatrixX3d fine, proxy;             // the surfaces
    Eigen::MatrixX4d fineLambda, proxyLambda; // the proxy's aligned to the fine one at the proxy's vertices
    std::uint64_t serial = 0;                 // SpinSolver::lastSolved's
    Placement placement = Placement::Original;
    bool valid = false;
  } base_;
  Eigen::MatrixXd lift(const Eigen::MatrixXd& perProxyVertex) const;
};

} // namespace spin
