// SpinXForm v0.1's variant: E = A^H M_F A (unscaled), exactly three inverse power iterations from lambda = 1,
// normalised each time; converged only if that happens to reach the tolerance. For comparisons with Crane's code.

#include "eigenproblem.h"

namespace spin {

namespace {

class SpinXFormProblem final : public Eigenproblem {
public:
  const Eigen::VectorXd& scale(const SpinSolver::Internals& d) const override { return d.ones; }

  bool solve(SpinSolver::Internals& d, const Eigen::VectorXcd& start, const SpinOptions& options, const CancelToken&,
             SpinResult& result, Eigen::VectorXcd& lambda) const override {
    Eigen::VectorXcd x = start;
    for (int it = 0; it < 3; ++it) {
      x = d.factor.solve(x);
      x.normalize();
    }
    d.factorVector = x;
    const Eigen::VectorXcd Ex = hermitianProduct(d.E, x);
    result.eigenvalue = x.dot(Ex).real();
    result.eigenResidual = eigenResidual(Ex, x, result.eigenvalue, meanDiagonal(d.E));
    result.iterations = 3;
    result.converged = result.eigenResidual < options.tolerance;
    lambda = x;
    return true;
  }
};

} // namespace

const Variant& spinxformVariant() {
  static const SpinXFormProblem problem;
  static const Variant v{{EigenVariant::SpinXForm, "spinxform", "SpinXForm v0.1, 3 inverse iterations",
                          "SpinXForm v0.1: E = A^H M_F A, three inverse iterations from lambda = 1", false, false,
                          false, false},
                         problem};
  return v;
}

} // namespace spin
