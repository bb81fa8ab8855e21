#pragma once
// rho as an image on the surface (paper Sec. 7.1, Figure 13): filters that act on rho over the surface, not in
// a flat image.
//
// rho is piecewise constant per face; its Laplacian is the finite-volume one on the dual graph: faces i, j that
// share an edge e exchange flux w_ij = |e| / |c_i - c_j| (c the face centroids), so
//   L_F = sum over interior edges of w_ij (e_i - e_j)(e_i - e_j)^T,   M_F = diag(face areas).
// Heat diffusion for a time t solves (M_F + t L_F) rho_t = M_F rho: linear, preserves the area-weighted mean,
// never increases the Dirichlet energy rho^T L_F rho, and is the identity at t = 0.

#include "spin/base/status.h"
#include "spin/mesh/tri_mesh.h"

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <memory>

namespace spin {

/// #F by #F dual-graph Laplacian L_F (symmetric positive semi-definite, constants in its kernel).
Eigen::SparseMatrix<double> faceLaplacian(const TriMesh& mesh);

/// Dirichlet energy rho^T L_F rho and area-weighted mean of a per-face function.
double dirichletEnergy(const TriMesh& mesh, const Eigen::VectorXd& rhoPerFace);
double areaWeightedMean(const TriMesh& mesh, const Eigen::VectorXd& rhoPerFace);

/// Filters with one factorisation of M_F + t L_F per (mesh, time), the last `cachedTimes` of them kept (the
/// least recently used goes first), so a slider that goes back to a time does not factorise again.
class RhoFilter {
public:
  explicit RhoFilter(const TriMesh& mesh, int cachedTimes = 4);
  ~RhoFilter();
  /// Numeric factorisations so far (one per new time).
  int factorizations() const;

  /// Heat diffusion for time t >= 0 (in units of area): a low-pass filter.
  Status lowPass(const Eigen::VectorXd& rho, double t, Eigen::VectorXd& out);
  /// rho - lowPass(rho, t): keeps the detail; 0 for a constant.
  Status highPass(const Eigen::VectorXd& rho, double t, Eigen::VectorXd& out);
  /// rho + amount (rho - lowPass(rho, t)): sharpens features of size about sqrt(t).
  Status unsharpMask(const Eigen::VectorXd& rho, double amount, double t, Eigen::VectorXd& out);

private:
  struct Internals;
  std::unique_ptr<Internals> d_;
};

/// Conformal bumps (Sec. 7.1, Figure 20): the rho whose spin transformation makes a bump like the normal
/// offset f + g N, without its shear. Per face the mean of its corners' (1/2) (L g)_i / M_i with the cotan
/// Laplacian L (positive semi-definite) and M_V; the factor 1/2 and the sign were measured so that the bump
/// rises by g (on a flat square with kept boundary tangents, g = 0.1 at the centre rises 0.109).
Eigen::VectorXd rhoFromDisplacement(const TriMesh& mesh, const Eigen::VectorXd& gPerVertex);

} // namespace spin
