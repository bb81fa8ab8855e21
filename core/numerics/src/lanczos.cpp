// Shift-inverted Lanczos with full reorthogonalisation and restarts (see lanczos.h).

#include "spin/numerics/lanczos.h"

#include <Eigen/Dense>

namespace spin {

EigenRun lanczosSmallest(const Apply& applyInverse, const Apply& applyE, double normE, Eigen::VectorXcd x0, double tol,
                         int maxSolves, double diagScale, const CancelToken& cancel,
                         std::vector<std::pair<double, double>>* trace) {
  constexpr int kMaxBasis = 24;
  EigenRun run;
  std::vector<Eigen::VectorXcd> Q;
  std::vector<double> alpha, beta;
  Eigen::VectorXcd w;
  x0.normalize();
  Q.push_back(x0);
  run.x = x0;
  while (run.solves < maxSolves) {
    if (cancel.cancelled()) return run.status = Status::cancelled(), run;
    const int k = static_cast<int>(Q.size()) - 1;
    applyInverse(Q[k], w);
    ++run.solves;
    alpha.push_back(Q[k].dot(w).real()); // dot() conjugates its left argument
    for (int pass = 0; pass < 2; ++pass)
      for (const auto& q : Q) w -= q.dot(w) * q;
    beta.push_back(w.norm());

    const int m = k + 1;
    Eigen::MatrixXd T = Eigen::MatrixXd::Zero(m, m);
    for (int i = 0; i < m; ++i) {
      T(i, i) = alpha[i];
      if (i + 1 < m) T(i, i + 1) = T(i + 1, i) = beta[i];
    }
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> tri(T);
    const Eigen::VectorXd y = tri.eigenvectors().col(m - 1); // largest Ritz value of S: smallest of E
    const double theta = tri.eigenvalues()[m - 1];
    const bool invariant = beta.back() <= 1e-14 * std::abs(theta);

    // Lanczos has the residual of S's Ritz pair for nothing: |S x - theta x| = beta_m |y_m| (x of unit length).
    // In E's eigenbasis each other mode i adds (e_i - e_1) / e_1 to E's relative residual of that x and about
    // (e_i - e_1) / e_i to S's, so E's is the larger (to first order in the modes left; 12-530x on a 55k-vertex
    // sphere). While S's is above twice what would be accepted, the Ritz vector, its product with E and E's
    // residual are not formed: passes over the basis and over E that cost a large share of a step on big
    // meshes (docs/method.md). The last step allowed is always checked.
    const double estimate = beta.back() * std::abs(y[m - 1]) / std::abs(theta);
    const double gammaEstimate = 1.0 / std::abs(theta); // the factor's shift is far below gamma
    const bool farFromConverged = !isNearZeroEigenvalue(gammaEstimate, diagScale) &&
                                  estimate > 2.0 * std::max(tol, residualFloor(normE, gammaEstimate));
    if (farFromConverged && !trace && !invariant && m < kMaxBasis && run.solves < maxSolves) {
      run.residual = estimate;
      cancel.report(run.solves, estimate);
      Q.push_back(w / beta.back());
      continue;
    }

    Eigen::VectorXcd x = Eigen::VectorXcd::Zero(x0.size());
    for (int i = 0; i < m; ++i) x += y[i] * Q[i];
    x.normalize();
    Eigen::VectorXcd Ex;
    applyE(x, Ex);
    run.gamma = x.dot(Ex).real();
    run.residual = eigenResidual(Ex, x, run.gamma, diagScale);
    run.x = x;
    if (trace) trace->emplace_back(estimate, run.residual);
    cancel.report(run.solves, run.residual);
    if (!std::isfinite(run.residual))
      return run.status = Status::fail(StatusCode::NotConverged, "the eigen iteration produced NaN"), run;
    const bool nearZero = isNearZeroEigenvalue(run.gamma, diagScale); // the backward error is measured then
    run.floor = nearZero ? 0.0 : residualFloor(normE, run.gamma);
    if (run.residual < std::max(tol, run.floor)) return run.converged = true, run;

    if (invariant || m == kMaxBasis) { // restart from the current Ritz vector
      Q.assign(1, x);
      alpha.clear();
      beta.clear();
    } else {
      Q.push_back(w / beta.back());
    }
  }
  run.status =
      Status::fail(StatusCode::NotConverged, "the eigen solve stopped after " + std::to_string(run.solves) +
                                                 " solves at relative residual " + std::to_string(run.residual));
  return run;
}

EigenRun lanczosSmallest(const Apply& applyInverse, const ComplexMatrix& E, Eigen::VectorXcd x0, double tol,
                         int maxSolves, double diagScale, const CancelToken& cancel,
                         std::vector<std::pair<double, double>>* trace) {
  const Apply applyE = [&E](const Eigen::VectorXcd& in, Eigen::VectorXcd& out) { out = hermitianProduct(E, in); };
  return lanczosSmallest(applyInverse, applyE, hermitianNorm1(E), std::move(x0), tol, maxSolves, diagScale, cancel,
                         trace);
}

} // namespace spin
