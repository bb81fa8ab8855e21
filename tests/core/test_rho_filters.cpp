// rho filters over the surface (Sec. 7.1, Figure 13) and conformal bumps (Figure 20).

#include "spin/mesh/geometry.h"
#include "spin/solver/rho_filters.h"
#include "spin/solver/spin_solver.h"
#include "test_util.h"

#include <Eigen/Dense>
#include <random>

namespace spin {
namespace {

Eigen::VectorXd noisyRho(const TriMesh& mesh, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g;
  Eigen::VectorXd rho = test::bumpRho(mesh, {0, 0, 1}, 2.0, 0.5);
  for (int f = 0; f < rho.size(); ++f) rho[f] += 0.5 * g(rng);
  return rho;
}

TEST(RhoFilters, FaceLaplacianIsSymmetricPsdWithConstantsInKernel) {
  auto mesh = test::sphereMesh(4);
  const Eigen::SparseMatrix<double> L = faceLaplacian(*mesh);
  EXPECT_LT((L - Eigen::SparseMatrix<double>(L.transpose())).norm(), 1e-14 * L.norm());
  EXPECT_LT((L * Eigen::VectorXd::Ones(mesh->nFaces())).norm(), 1e-12 * L.norm());
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig{Eigen::MatrixXd(L)};
  EXPECT_GT(eig.eigenvalues()[0], -1e-10);
  EXPECT_GT(eig.eigenvalues()[1], 1e-6);
}

TEST(RhoFilters, LowPassIsLinearKeepsTheMeanAndLowersTheEnergy) {
  auto mesh = test::sphereMesh(8);
  RhoFilter filter(*mesh);
  const Eigen::VectorXd a = noisyRho(*mesh, 1), b = noisyRho(*mesh, 2);
  Eigen::VectorXd la, lb, lab;
  ASSERT_TRUE(filter.lowPass(a, 0.01, la).ok());
  ASSERT_TRUE(filter.lowPass(b, 0.01, lb).ok());
  ASSERT_TRUE(filter.lowPass(2.0 * a - 3.0 * b, 0.01, lab).ok());
  EXPECT_LT((lab - (2.0 * la - 3.0 * lb)).norm(), 1e-10 * lab.norm());
  EXPECT_NEAR(areaWeightedMean(*mesh, la), areaWeightedMean(*mesh, a), 1e-12);
  // The Dirichlet energy falls with the time, and a long time leaves the mean.
  double previous = dirichletEnergy(*mesh, a);
  for (double t : {0.001, 0.01, 0.1, 1.0}) {
    Eigen::VectorXd l;
    ASSERT_TRUE(filter.lowPass(a, t, l).ok());
    const double e = dirichletEnergy(*mesh, l);
    EXPECT_LT(e, previous) << t;
    previous = e;
  }
  Eigen::VectorXd flat;
  ASSERT_TRUE(filter.lowPass(a, 100.0, flat).ok());
  EXPECT_LT((flat.array() - areaWeightedMean(*mesh, a)).abs().maxCoeff(), 1e-2);
  Eigen::VectorXd same;
  ASSERT_TRUE(filter.lowPass(a, 0.0, same).ok());
  EXPECT_EQ(same, a);
  EXPECT_EQ(filter.lowPass(a, -1.0, same).code, StatusCode::InvalidInput);
  EXPECT_EQ(filter.lowPass(Eigen::VectorXd::Zero(3), 1.0, same).code, StatusCode::InvalidInput);
}

TEST(RhoFilters, HighPassAndUnsharpMask) {
  auto mesh = test::sphereMesh(8);
  RhoFilter filter(*mesh);
  Eigen::VectorXd out;
  ASSERT_TRUE(filter.highPass(Eigen::VectorXd::Constant(mesh->nFaces(), 3.5), 0.05, out).ok());
  EXPECT_LT(out.cwiseAbs().maxCoeff(), 1e-10); // a constant has no detail
  const Eigen::VectorXd a = noisyRho(*mesh, 3);
  ASSERT_TRUE(filter.highPass(a, 0.05, out).ok());
  EXPECT_NEAR(areaWeightedMean(*mesh, out), 0.0, 1e-12);
  // Unsharp masking keeps the mean and raises the energy; amount 0 is the identity.
  ASSERT_TRUE(filter.unsharpMask(a, 1.5, 0.05, out).ok());
  EXPECT_NEAR(areaWeightedMean(*mesh, out), areaWeightedMean(*mesh, a), 1e-12);
  EXPECT_GT(dirichletEnergy(*mesh, out), dirichletEnergy(*mesh, a));
  ASSERT_TRUE(filter.unsharpMask(a, 0.0, 0.05, out).ok());
  EXPECT_LT((out - a).norm(), 1e-14 * a.norm());
}

// Figure 20: a normal offset by g shears the texture; the spin transformation by rhoFromDisplacement(g) makes a
// bump of about the same height, several times more conformally. (Kept boundary tangents: with the free
// boundary the smallest eigenvalue of a disk is not isolated, see docs/method.md.)
TEST(RhoFilters, ConformalBumpsBeatTheNormalOffset) {
  auto square = test::diskMesh(64);
  Eigen::VectorXd g(square->nVertices());
  int centre = 0;
  for (int v = 0; v < square->nVertices(); ++v) {
    const double dx = square->V(v, 0) - 0.5, dy = square->V(v, 1) - 0.5;
    g[v] = 0.1 * std::exp(-(dx * dx + dy * dy) / 0.02);
    if (g[v] > g[centre]) centre = v;
  }
  Eigen::MatrixX3d offset = square->V;
  offset.col(2) += g; // the square's normal is +z
  const QuasiConformalStats qOffset =
      quasiConformalStats(quasiConformalError(square->V, offset, square->F), faceAreas(square->V, square->F));
  SpinSolver solver(square);
  SpinOptions o;
  o.boundary = BoundaryCondition::Keep;
  const SpinResult r = solver.solve(rhoFromDisplacement(*square, g), o);
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  double rim = 0;
  int nRim = 0;
  for (int v = 0; v < square->nVertices(); ++v)
    if (square->isBoundaryVertex[v]) rim += r.positions(v, 2), ++nRim;
  const double rise = r.positions(centre, 2) - rim / nRim;
  std::printf("  normal offset Q_mean %.4f; spin Q_mean %.4f, rise %.4f for g = %.2f\n", qOffset.mean, r.qMean, rise,
              g[centre]);
  EXPECT_LT(r.qMean - 1.0, 0.25 * (qOffset.mean - 1.0));
  EXPECT_NEAR(rise, g[centre], 0.15 * g[centre]); // a bump of the same height, on the same side (measured +9 %)
  // rho = (1/2) L g / M is the first-order mean curvature change of the offset: as the amplitude goes to 0 the
  // rise tends to g itself, the error shrinking with the amplitude (a factor 0.1 here).
  const SpinResult small = solver.solve(rhoFromDisplacement(*square, 0.1 * g), o);
  ASSERT_TRUE(small.status.ok()) << small.status.message;
  rim = 0;
  for (int v = 0; v < square->nVertices(); ++v)
    if (square->isBoundaryVertex[v]) rim += small.positions(v, 2);
  const double smallRise = small.positions(centre, 2) - rim / nRim;
  const double error = std::abs(rise / g[centre] - 1), smallError = std::abs(smallRise / (0.1 * g[centre]) - 1);
  std::printf("  rise / g - 1: %.4f at g = %.2f, %.4f at g = %.3f\n", error, g[centre], smallError, 0.1 * g[centre]);
  EXPECT_LT(smallError, 0.02);
  EXPECT_LT(smallError, 0.5 * error);
}

} // namespace
} // namespace spin
