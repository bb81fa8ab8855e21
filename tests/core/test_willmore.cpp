// Mean curvature and the conformal Willmore flow (Sec. 7.3).

#include "spin/primitives.h"
#include "spin/spin_solver.h"
#include "spin/willmore.h"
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
  EXPECT_NEAR(willmoreEnergy(*sphere, sphere->V), 4 * M_PI, 0.05);            // the integral of H^2 = 4 pi
  EXPECT_LT(willmoreEnergy(*test::diskMesh(8), test::diskMesh(8)->V), 1e-20); // a flat disk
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
