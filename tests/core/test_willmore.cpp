// Mean curvature and the conformal Willmore flow (Sec. 7.3).

#include "spin/mesh/primitives.h"
#include "spin/solver/spin_solver.h"
#include "spin/solver/willmore.h"
#include "test_util.h"

namespace spin {
namespace {

TEST(Willmore, MeanCurvatureOfTheUnitSphereIsOne) {
  auto sphere = test::sphereMesh(16);
  const Eigen::VectorXd H = meanCurvature(*sphere, sphere->V);
  // Pointwise the cotan mean curvature with barycentric areas is only O(1)-accurate at irregular vertices (the 12
  // of valence 5: 0.15 off); its mean converges.
  EXPECT_LT((H.array() - 1.0).abs().mean(), 0.02);
  EXPECT_LT((H.array() - 1.0).abs().maxCoeff(), 0.2);
  EXPECT_NEAR(willmoreEnergy(*sphere, sphere->V), 4 * M_PI, 0.05); // the integral of H^2 = 4 pi
}

// A surface whose mean curvature changes sign: the torus with radii R = sqrt(2) and r = 1 (the Willmore torus),
// H = (R + 2 r cos v) / (2 r (R + r cos v)) with the outward normal (+0.71 outside, -0.71 inside), and
// W = pi^2 / ((r / R) sqrt(1 - (r / R)^2)) = 2 pi^2, the least energy a torus can have. A flat surface cannot
// tell a wrong sign or scale of H (L f is 0 there for any formula); this can.
TEST(Willmore, MeanCurvatureAndEnergyOfTheWillmoreTorus) {
  const int nu = 120, nv = 60;
  const double R = std::sqrt(2.0), r = 1.0;
  Eigen::MatrixX3d V(nu * nv, 3);
  Eigen::MatrixX3i F(2 * nu * nv, 3);
  Eigen::VectorXd exact(nu * nv);
  const auto at = [&](int i, int j) { return (i % nu) * nv + (j % nv); };
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const double u = 2 * M_PI * i / nu, v = 2 * M_PI * j / nv;
      V.row(at(i, j)) << (R + r * std::cos(v)) * std::cos(u), (R + r * std::cos(v)) * std::sin(u), r * std::sin(v);
      exact[at(i, j)] = (R + 2 * r * std::cos(v)) / (2 * r * (R + r * std::cos(v)));
      const int f = 2 * at(i, j);
      F.row(f) << at(i, j), at(i + 1, j), at(i + 1, j + 1); // counter-clockwise seen from outside
      F.row(f + 1) << at(i, j), at(i + 1, j + 1), at(i, j + 1);
    }
  TriMesh torus;
  ASSERT_TRUE(buildTriMesh(V, F, torus).ok());
  const Eigen::VectorXd H = meanCurvature(torus, torus.V);
  EXPECT_LT((H - exact).cwiseAbs().maxCoeff(), 0.01);
  EXPECT_GT(H.maxCoeff(), 0.69);  // outside: +0.707
  EXPECT_LT(H.minCoeff(), -0.69); // inside: -0.707
  EXPECT_NEAR(willmoreEnergy(torus, torus.V), 2 * M_PI * M_PI, 0.01 * 2 * M_PI * M_PI);
}

// Figure 16 top: on a cap (a disk), rho(t) = -t H lowers the Willmore energy monotonically, conformally, and
// rho = -H removes the mean curvature in one step.
TEST(Willmore, FlowOnACapLowersTheEnergyMonotonicallyToAMinimalSurface) {
  auto cap = test::capMesh(24, 0.3);
  const Eigen::VectorXd H = meanCurvaturePerFace(*cap, cap->V);
  SpinSolver solver(cap);
  double previous = willmoreEnergy(*cap, cap->V);
  std::printf("  W(0) = %.4f", previous);
  for (int step = 1; step <= 4; ++step) {
    const SpinResult r = solver.solve(-0.25 * step * H, SpinOptions{});
    ASSERT_TRUE(r.status.ok()) << r.status.message;
    const double w = willmoreEnergy(*cap, r.positions);
    std::printf(", W(%.2f) = %.4f (Q_mean %.4f)", 0.25 * step, w, r.qMean);
    EXPECT_LT(w, previous) << step;
    EXPECT_LT(r.qMean, 1.02);
    previous = w;
  }
  std::printf("\n");
  EXPECT_LT(previous, 1e-3 * willmoreEnergy(*cap, cap->V)); // t = 1: minimal (here: flat)
}

} // namespace
} // namespace spin
