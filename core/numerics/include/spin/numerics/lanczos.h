#pragma once
// The smallest eigenpair of a Hermitian matrix by shift-inverted Lanczos, and the measures the eigen solves share
// (E's mean diagonal and 1-norm from its upper triangle, the relative residual, the rounding floor). Used by
// every variant's eigenproblem and the boundary-constrained solve (core/solver).

#include "spin/base/cancel.h"
#include "spin/base/status.h"
#include "spin/base/tolerances.h"
#include "spin/numerics/dirac.h"

#include <Eigen/Core>
#include <cfloat>
#include <cmath>
#include <functional>
#include <utility>
#include <vector>

namespace spin {

inline double meanDiagonal(const ComplexMatrix& upper) {
  double sum = 0;
  for (int col = 0; col < upper.outerSize(); ++col) {
    const int last = upper.outerIndexPtr()[col + 1] - 1; // the diagonal is the last entry of its column
    sum += upper.valuePtr()[last].real();
  }
  return sum / upper.outerSize();
}

// 1-norm (= infinity norm) of a Hermitian matrix stored as its upper triangle.
inline double hermitianNorm1(const ComplexMatrix& upper) {
  Eigen::VectorXd sums = Eigen::VectorXd::Zero(upper.cols());
  for (int col = 0; col < upper.outerSize(); ++col)
    for (int p = upper.outerIndexPtr()[col]; p < upper.outerIndexPtr()[col + 1]; ++p) {
      const int row = upper.innerIndexPtr()[p];
      const double a = std::abs(upper.valuePtr()[p]);
      sums[col] += a;
      if (row != col) sums[row] += a;
    }
  return sums.maxCoeff();
}

// The smallest relative residual double precision can show for an eigenvalue gamma of E: rounding in E x alone
// is about eps |E| |x|, so |E x - gamma x| / (|gamma| |x|) cannot fall much below eps |E| / |gamma|. On fine
// meshes gamma / |E| ~ h^2 is small and this floor can exceed the requested tolerance (2.5e-10 at 220k
// vertices); a residual at the floor is as converged as the arithmetic allows.
inline double residualFloor(double normE, double gamma) {
  return gamma != 0 ? 8.0 * DBL_EPSILON * normE / std::abs(gamma) : 0.0;
}

struct EigenRun {
  Status status;
  Eigen::VectorXcd x;
  double gamma = 0, residual = 0, floor = 0;
  int solves = 0;
  bool converged = false;
};

using Apply = std::function<void(const Eigen::VectorXcd&, Eigen::VectorXcd&)>;

// Relative residual |E x - gamma x| / (|gamma| |x|); for gamma ~ 0 (E singular: rho already integrable) the
// backward error |E x| / (mean diag(E) |x|) instead, which is the only meaningful measure there.
inline double eigenResidual(const Eigen::VectorXcd& Ex, const Eigen::VectorXcd& x, double gamma, double diagScale) {
  const double denom = !isNearZeroEigenvalue(gamma, diagScale) ? std::abs(gamma) : diagScale;
  return (Ex - gamma * x).norm() / (denom * x.norm());
}

// Smallest eigenpair of the Hermitian E by Lanczos on the shift-inverted operator S = (E + s)^{-1} (applied by
// `applyInverse`, one factor solve), with full reorthogonalisation and restarts every kMaxBasis vectors. Each
// step has the Ritz pair of the largest Ritz value of S; once S's residual of it is near what would be accepted,
// the Ritz vector is formed and its true residual with E checked, so the stopping test is exactly the reported
// residual. Far fewer solves than plain inverse iteration for the same
// tolerance (docs/method.md has the measurements).
// With `trace`, every step is checked and gets (S's residual estimate, E's residual) appended (for tests).
EigenRun lanczosSmallest(const Apply& applyInverse, const Apply& applyE, double normE, Eigen::VectorXcd x0, double tol,
                         int maxSolves, double diagScale, const CancelToken& cancel,
                         std::vector<std::pair<double, double>>* trace = nullptr);

/// The same for a stored E (its products and norm from the matrix).
EigenRun lanczosSmallest(const Apply& applyInverse, const ComplexMatrix& E, Eigen::VectorXcd x0, double tol,
                         int maxSolves, double diagScale, const CancelToken& cancel,
                         std::vector<std::pair<double, double>>* trace = nullptr);

} // namespace spin
