#pragma once
// Projection of an arbitrary deformation onto a nearby spin transformation (paper Sec. 7.2, Figures 4, 14, 21,
// 22): per face the best-fit similarity between the original and the deformed triangle (the rotation of the
// polar decomposition and the geometric mean of the principal stretches), as quaternions averaged to vertices
// (mu); the change of curvature that best explains mu, rho_i = Re(conj((B mu)_i) (D mu)_i) / |(B mu)_i|^2;
// then the usual solve. A blend t interpolates between the spin transformation (t = 0, conformal) and mu
// itself (t = 1: the least-squares reconstruction from mu, closer to the target but not conformal).

#include "spin/mesh/tri_mesh.h"
#include "spin/solver/spin_solver.h"

#include <Eigen/Core>
#include <memory>

namespace spin {

struct ProjectionResult {
  Status status;
  Eigen::MatrixX3d positions; // #V by 3, placed onto the target by the best similarity (least squares)
  Eigen::MatrixX4d mu;        // #V best-fit similarities averaged to vertices
  Eigen::VectorXd rho;        // #F the fitted change of curvature
  SpinResult spin;            // the solve (its positions are in the input's frame)
  double qMean = 1, qMax = 1; // quasi-conformal error of the result against the original
  double distance = 0;        // rms vertex distance to the target / the target's radius
};

// === The pieces (the editor runs them on its solver thread and blends live)

/// Checks the target (one finite position per vertex, no zero-area face), then mu (the best-fit similarities
/// averaged to the vertices, #V quaternions) and the fitted rho (#F).
Status fitSimilarities(const TriMesh& mesh, const Eigen::MatrixX3d& target, Eigen::MatrixX4d& mu, Eigen::VectorXd& rho);
/// lambda at mu's overall scale, right-multiplied by the unit quaternion that brings it closest to mu (lambda q
/// is a solution for every unit q): the lambda that blends with mu.
Eigen::MatrixX4d alignToSimilarities(const Eigen::MatrixX4d& lambda, const Eigen::MatrixX4d& mu);
/// positions placed onto the target by the best similarity (least squares, the target's vertex areas).
Eigen::MatrixX3d placeOnto(const TriMesh& mesh, const Eigen::MatrixX3d& positions, const Eigen::MatrixX3d& target);
/// rms vertex distance to the target / the target's radius (about its mean).
double relativeDistance(const Eigen::MatrixX3d& positions, const Eigen::MatrixX3d& target);

/// @param target  #V by 3 positions of the deformed mesh (same vertices and faces as `mesh`)
/// @param blend   t in [0, 1]: lambda_t = (1 - t) lambda + t mu
ProjectionResult projectDeformation(const std::shared_ptr<const TriMesh>& mesh, const Eigen::MatrixX3d& target,
                                    double blend, SpinOptions options);

/// The least-squares reconstruction from mu alone (blend 1): the baseline of Figure 22.
ProjectionResult leastSquaresFromSimilarities(const std::shared_ptr<const TriMesh>& mesh,
                                              const Eigen::MatrixX3d& target);

} // namespace spin
