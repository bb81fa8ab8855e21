#pragma once
// The boundary-constrained eigenproblem (Sec. 5.7) as a small dense problem on the boundary (not a public
// header; SpinSolver's boundary path uses it).
//
// The reduced matrix is Ered = U^T Er U: Er the real 4|V| form of E, U the identity inside and 4 x 2 columns
// (W, W T~) at each boundary vertex. With Er's interior unknowns first and the boundary's last, Er = L L^T,
// L = [L11 0; L21 L22], and the boundary's Schur complement Z = L22 L22^T does not depend on the targets T~:
//
//   Ered = [L11 0; U^T L21 K] [L11^T L21^T U; 0 K^T]   with   K K^T = S = U^T Z U   (2|B| x 2|B|).
//
// So a drag of the targets changes only S: one factorisation of Er per rho (the interior unknowns in nested
// dissection order, the boundary's last), Z once per factorisation, and per set of targets S and its dense
// Cholesky. A solve with Ered is one forward and one backward substitution with L and dense products with L22.

#include "spin/base/status.h"

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <cholmod.h>
#include <vector>

namespace spin::solver_detail {

class BoundarySchur {
public:
  BoundarySchur();
  ~BoundarySchur();
  BoundarySchur(const BoundarySchur&) = delete;
  BoundarySchur& operator=(const BoundarySchur&) = delete;

  /// Orders and analyses Er (the upper triangle of the real 4|V| form, unknown 4v + k for vertex v): the interior
  /// unknowns by nested dissection, then the boundary vertices' 4 unknowns each, in the order of `boundary`.
  /// `reducedOffset` (#V + 1) numbers the reduced unknowns (4 inside, 2 at the boundary) that solve() uses.
  Status analyze(const Eigen::SparseMatrix<double>& upper, const std::vector<int>& boundary,
                 const std::vector<int>& reducedOffset);
  bool analyzed() const { return L_ != nullptr; }
  /// The numeric factor of Er + shift I and Z. @return FactorizationFailed when Er + shift I is not definite
  Status factorize(const Eigen::SparseMatrix<double>& upper, double shift);
  bool factored() const { return factored_; }
  /// S = U^T Z U for the boundary vertices' columns (#V; used at the `boundary` vertices) and its Cholesky.
  Status setColumns(const std::vector<Eigen::Matrix<double, 4, 2>>& U);
  /// x = Ered^-1 y (reduced unknowns).
  void solve(const Eigen::VectorXd& y, Eigen::VectorXd& x);
  /// Bytes the dense parts take (L22, Z, S).
  std::size_t denseBytes() const;

private:
  cholmod_common common_;
  cholmod_factor* L_ = nullptr;
  bool factored_ = false;
  int nInterior_ = 0, nBoundary_ = 0;          // unknowns of Er: 4 per interior / boundary vertex
  std::vector<int> perm_;                      // Er's unknown at each position of the factor's order
  std::vector<int> reducedOf_;                 // the reduced unknown of each interior position (p < nInterior_)
  std::vector<int> boundary_;                  // the boundary vertices, in order
  std::vector<int> boundaryReduced_;           // the first of the two reduced unknowns of each boundary vertex
  Eigen::MatrixXd L22_, Z_, S_;                // L22 lower triangular, Z = L22 L22^T, S's Cholesky factor (lower)
  std::vector<Eigen::Matrix<double, 4, 2>> U_; // per boundary vertex, in order
  cholmod_dense *rhs_ = nullptr, *x_ = nullptr, *work1_ = nullptr, *work2_ = nullptr;
};

} // namespace spin::solver_detail
