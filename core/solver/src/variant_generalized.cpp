// The generalized variant (Eq. 6): A*A l = gamma B*A l, the gamma of smallest |gamma|. The first stage finds the
// near-kernel of A*A as the standard variant does (unscaled, by Lanczos); then inverse iteration on the pencil.

#include "eigenproblem.h"

#include <cstdio>

namespace spin {

namespace {

class GeneralizedProblem final : public Eigenproblem {
public:
  const Eigen::VectorXd& scale(const SpinSolver::Internals& d) const override { return d.ones; }

  void assemble(SpinSolver::Internals& d, const Eigen::VectorXd& rho) const override {
    Eigenproblem::assemble(d, rho);
    if (d.R.nonZeros() == 0) d.R = d.assembler->pattern();
    d.assembler->assemble(rho, d.ones, DiracProduct::BhMASym, d.R);
  }

  bool solve(SpinSolver::Internals& d, const Eigen::VectorXcd& start, const SpinOptions& options,
             const CancelToken& cancel, SpinResult& result, Eigen::VectorXcd& lambda) const override {
    if (!smallestEigenvector(d, d.ones, start, false, options, cancel, result, lambda)) return false;
    // When A*A is singular rho is already integrable: gamma = 0 and the first stage's lambda is the answer.
    if (!result.converged || isNearZeroEigenvalue(result.eigenvalue, meanDiagonal(d.E))) return true;
    // x <- (A*A)^{-1} B*A x converges to the gamma of smallest |gamma|.
    Eigen::VectorXcd x = lambda.normalized();
    result.converged = false;
    const double normL = hermitianNorm1(d.E), normR = hermitianNorm1(d.R);
    for (int it = 0; it < options.maxIterations; ++it) {
      if (cancel.cancelled()) return result.status = Status::cancelled(), false;
      const Eigen::VectorXcd Rx = hermitianProduct(d.R, x);
      const Eigen::VectorXcd Lx = hermitianProduct(d.E, x);
      const double gamma = x.dot(Lx).real() / x.dot(Rx).real();
      result.eigenvalue = gamma;
      result.eigenResidual = (Lx - gamma * Rx).norm() / (std::abs(gamma) * Rx.norm());
      // Rounding floor as in residualFloor(): eps (|L| + |gamma| |R|) |x| against |gamma| |R x|.
      result.residualFloor = 8.0 * DBL_EPSILON * (normL + std::abs(gamma) * normR) / (std::abs(gamma) * Rx.norm());
      cancel.report(result.iterations, result.eigenResidual);
      if (result.eigenResidual < std::max(options.tolerance, result.residualFloor)) {
        result.converged = true;
        break;
      }
      x = d.factor.solve(Rx);
      x.normalize();
      ++result.iterations;
    }
    lambda = x;
    if (!result.converged) {
      char msg[160];
      std::snprintf(msg, sizeof msg,
                    "the generalized eigen solve (Eq. 6) stopped after %d solves at relative residual %.3g "
                    "(tolerance %.3g)",
                    result.iterations, result.eigenResidual, options.tolerance);
      result.status = Status::fail(StatusCode::NotConverged, msg);
    }
    return true;
  }
};

} // namespace

const Variant& generalizedVariant() {
  static const GeneralizedProblem problem;
  static const Variant v{{EigenVariant::Generalized, "generalized", "Eq. 6, converged",
                          "A^H M_F A lambda = gamma B^H M_F A lambda, the gamma of smallest |gamma| (Eq. 6)", false,
                          true, true, false},
                         problem};
  return v;
}

} // namespace spin
