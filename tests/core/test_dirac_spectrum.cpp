// The Dirac spectrum on the unit sphere (Sec. 6.2, Figure 8): integers n with quaternionic multiplicity n + 1,
// no -1, signs flipped by reversing the orientation.

#include "spin/numerics/dirac.h"
#include "spin/solver/dirac_spectrum.h"
#include "test_util.h"

#include <chrono>
#include <map>
#include <string>
#include <vector>

namespace spin {
namespace {

// The expected clusters: n >= 0 with multiplicity n + 1, -n for n >= 2 with multiplicity n - 1.
std::map<int, int> expectedMultiplicities(int maxAbs) {
  std::map<int, int> m;
  for (int n = 0; n <= maxAbs; ++n) m[n] = n + 1;
  for (int n = 2; n <= maxAbs; ++n) m[-n] = n - 1;
  return m;
}

TEST(DiracSpectrum, SphereEigenvaluesAreIntegersWithTheRightMultiplicity) {
  auto sphere = test::sphereMesh(20); // the icosahedral sphere of 8000 faces
  const DiracSpectrum s = diracSpectrum(*sphere, 120);
  ASSERT_TRUE(s.status.ok()) << s.status.message;
  ASSERT_EQ(s.eigenvalues.size(), 120u);
  std::printf("  120 quaternionic eigenvalues in %.2f s, %d solves\n", s.seconds, s.solves);
  for (size_t i = 1; i < s.residuals.size(); ++i) EXPECT_LT(s.residuals[i], 1e-6) << i;
  // Every eigenvalue sits near an integer (within 3 %, 1 % for |n| <= 5), and none near -1.
  std::map<int, int> counted;
  for (double g : s.eigenvalues) {
    const int n = static_cast<int>(std::lround(g));
    EXPECT_NE(n, -1) << g;
    if (std::abs(n) > 10) continue;
    EXPECT_NEAR(g, n, (std::abs(n) <= 5 ? 0.01 : 0.03) * std::max(1, std::abs(n))) << g;
    ++counted[n];
  }
  EXPECT_EQ(counted, expectedMultiplicities(10));
  // The first is the constants, in D's kernel (D 1 = 0: each triangle's edges close), and deflated: no other
  // eigenvalue comes near 0, so the iteration did not find the constants again.
  const Eigen::SparseMatrix<double> D = diracReal(*sphere);
  const auto realOf = [](const Eigen::MatrixX4d& q) {
    Eigen::VectorXd r(4 * q.rows());
    for (int v = 0; v < q.rows(); ++v) r.segment<4>(4 * v) = q.row(v).transpose();
    return r;
  };
  const Eigen::VectorXd constants = realOf(s.vectors[0]), first = realOf(s.vectors[1]);
  EXPECT_GT(constants.norm(), 0.0);
  EXPECT_LT((D * constants).norm() / constants.norm(), 1e-12 * (D * first).norm() / first.norm());
  for (size_t i = 1; i < s.eigenvalues.size(); ++i) EXPECT_GT(std::abs(s.eigenvalues[i]), 0.9) << i;
}

TEST(DiracSpectrum, ProgressFollowsTheTime) {
  // What a progress bar shows: the fraction never goes back, stays below 1 until the end, and after the
  // factorisation tracks the share of the run's time (the complaint was "100 % settled" for its last 60 %).
#ifndef SPIN_SANITIZED
  auto sphere = test::sphereMesh(28);
#else // the order checks only: a smaller sphere (the 15k-vertex one took 73 s under ASan)
  auto sphere = test::sphereMesh(14);
#endif
  std::vector<std::pair<double, double>> seen; // (seconds, fraction)
  std::vector<std::string> stages;
  const auto start = std::chrono::steady_clock::now();
  const DiracSpectrum s = diracSpectrum(*sphere, 40, 1e-6, CancelToken(), [&](double f, const char* stage) {
    seen.push_back({std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), f});
    stages.push_back(stage);
  });
  const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_TRUE(s.status.ok()) << s.status.message;
  ASSERT_GT(seen.size(), 10u);
  EXPECT_EQ(stages.front(), "factorising D*D");
  EXPECT_EQ(seen.front().second, 0.0);
  double worst = 0;
  for (size_t i = 1; i < seen.size(); ++i) {
    EXPECT_GE(seen[i].second, seen[i - 1].second);
    EXPECT_LT(seen[i].second, 1.0);
    worst = std::max(worst, std::abs(seen[i].second - seen[i].first / total));
  }
  std::printf("  %zu reports in %.2f s; the fraction was at most %.2f off the share of the time\n", seen.size(), total,
              worst);
#ifndef SPIN_SANITIZED // instrumented code runs at other relative speeds than the libraries: only the order counts
  // Measured 0.17 alone on 2 cores and 0.39 with the rest of the suite running beside it (the time per vector
  // then changes under the estimate); the count of settled values this replaced was 0.6 off.
  EXPECT_LT(worst, 0.5);
#endif
}

TEST(DiracSpectrum, ReversedOrientationFlipsEverySign) {
  auto sphere = test::sphereMesh(8);
  Eigen::MatrixX3i flipped = sphere->F;
  flipped.col(1).swap(flipped.col(2));
  TriMesh reversed;
  ASSERT_TRUE(buildTriMesh(sphere->V, flipped, reversed).ok());
  // 13 = the clusters 0, 1, -2, 2, -3, 3 (1 + 2 + 1 + 3 + 2 + 4): no cluster is cut.
  const DiracSpectrum a = diracSpectrum(*sphere, 13), b = diracSpectrum(reversed, 13);
  ASSERT_TRUE(a.status.ok()) << a.status.message;
  ASSERT_TRUE(b.status.ok()) << b.status.message;
  std::vector<double> ea = a.eigenvalues, eb = b.eigenvalues;
  for (double& g : eb) g = -g;
  std::sort(ea.begin(), ea.end());
  std::sort(eb.begin(), eb.end());
  // The last one may differ where |gamma| ties across signs at the cut: compare all but the extremes.
  for (size_t i = 0; i < ea.size(); ++i) EXPECT_NEAR(ea[i], eb[i], 1e-6 * std::max(1.0, std::abs(ea[i]))) << i;
}

TEST(DiracSpectrum, RefusesOpenMeshes) {
  auto disk = test::diskMesh(6);
  EXPECT_EQ(diracSpectrum(*disk, 5).status.code, StatusCode::InvalidInput);
}

} // namespace
} // namespace spin
