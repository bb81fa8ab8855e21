// The standard variant (Eq. 7): the smallest eigenvector of E = V A^H M_F A V, V = M_V^{-1/2} rescaled to mean 1,
// by shift-inverted Lanczos with E's factor, converged to the tolerance; lambda = V lambda-hat.

#include "eigenproblem.h"

namespace spin {

bool smallestEigenvector(SpinSolver::Internals& d, const Eigen::VectorXd& S, const Eigen::VectorXcd& start, bool lift,
                         const SpinOptions& options, const CancelToken& cancel, SpinResult& result,
                         Eigen::VectorXcd& lambda) {
  // On a coarse open part the spurious kernel K is lifted out: E + sigma K K^H, inverted by Woodbury
  // (spin_solver_kernel.cpp).
  const double diagScale = meanDiagonal(d.E);
  const Eigen::MatrixXcd& K = d.spuriousKernel;
  lift = lift && K.cols() > 0;
  Eigen::MatrixXcd Z;
  Eigen::LDLT<Eigen::MatrixXcd> capacitance;
  const double sigma = diagScale;
  if (lift) {
    Z.resize(K.rows(), K.cols());
    for (int c = 0; c < K.cols(); ++c) Z.col(c) = d.factor.solve(K.col(c));
    const Eigen::MatrixXcd cap = Eigen::MatrixXcd::Identity(K.cols(), K.cols()) / sigma + K.adjoint() * Z;
    capacitance.compute(0.5 * (cap + cap.adjoint()));
  }
  const Apply applyInverse = [&](const Eigen::VectorXcd& in, Eigen::VectorXcd& out) { out = d.factor.solve(in); };
  const Apply liftedInverse = [&](const Eigen::VectorXcd& in, Eigen::VectorXcd& out) {
    out = d.factor.solve(in);
    out -= Z * capacitance.solve(K.adjoint() * out);
  };
  const Apply liftedE = [&](const Eigen::VectorXcd& in, Eigen::VectorXcd& out) {
    out = hermitianProduct(d.E, in) + sigma * (K * (K.adjoint() * in));
  };
  Eigen::VectorXcd x0 = scalePerVertex(start, S, true);
  if (lift) x0 -= K * (K.adjoint() * x0);
  EigenRun run =
      lift ? lanczosSmallest(liftedInverse, liftedE, hermitianNorm1(d.E) + sigma, x0, options.tolerance,
                             options.maxIterations, diagScale, cancel)
           : lanczosSmallest(applyInverse, d.E, x0, options.tolerance, options.maxIterations, diagScale, cancel);
  result.iterations = run.solves;
  d.factorVector = run.x.normalized();
  if (!run.status.ok()) {
    result.status = run.status;
    result.eigenvalue = run.gamma;
    result.eigenResidual = run.residual;
    if (run.status.code == StatusCode::Cancelled) return false;
  }
  lambda = scalePerVertex(run.x, S, false);
  result.eigenvalue = run.gamma;
  result.eigenResidual = run.residual;
  result.residualFloor = run.floor;
  result.converged = run.converged;
  return true;
}

namespace {

class StandardProblem final : public Eigenproblem {
public:
  const Eigen::VectorXd& scale(const SpinSolver::Internals& d) const override { return d.standardScale; }
  bool solve(SpinSolver::Internals& d, const Eigen::VectorXcd& start, const SpinOptions& options,
             const CancelToken& cancel, SpinResult& result, Eigen::VectorXcd& lambda) const override {
    return smallestEigenvector(d, d.standardScale, start, true, options, cancel, result, lambda);
  }
};

} // namespace

const Variant& standardVariant() {
  static const StandardProblem problem;
  static const Variant v{{EigenVariant::Standard, "standard", "Eq. 7, converged",
                          "the smallest eigenvector of (A V)^H M_F (A V), V = M_V^-1/2 (Eq. 7)", true, true, true,
                          true},
                         problem};
  return v;
}

} // namespace spin
