// White-box tests of the eigen solver's Lanczos iteration (lanczosSmallest in spin/numerics/lanczos.h): the
// checks it leaves out far from convergence change nothing, and the estimate that decides them bounds E's
// residual from below.

#include "spin/mesh/primitives.h"
#include "spin/mesh/tri_mesh.h"
#include "spin/numerics/dirac.h"
#include "spin/numerics/lanczos.h"
#include "test_util.h"

#include <Eigen/CholmodSupport>
#include <gtest/gtest.h>

#include <cmath>
#include <utility>
#include <vector>

namespace {

using namespace spin;

struct PaintedSphere {
  TriMesh mesh;
  ComplexMatrix E; // upper triangle of E = A^H M_F A for two smooth bumps of rho
};

PaintedSphere paintedSphere(int N) {
  PaintedSphere s;
  s.mesh = *test_support::cubeSphereMesh(N);
  const Eigen::VectorXd rho = test::twoBumpRho(s.mesh);
  DiracAssembler assembler(s.mesh);
  s.E = assembler.pattern();
  assembler.assemble(rho, Eigen::VectorXd::Ones(s.mesh.nVertices()), DiracProduct::AhMA, s.E);
  return s;
}

TEST(Lanczos, ChecksLeftOutFarFromConvergenceChangeNothing) {
  const PaintedSphere s = paintedSphere(32); // 6,146 vertices
  Eigen::CholmodSupernodalLLT<ComplexMatrix, Eigen::Upper> factor;
  factor.cholmod().print = 0;
  factor.compute(s.E);
  ASSERT_EQ(factor.info(), Eigen::Success);
  int solves = 0;
  const Apply applyInverse = [&](const Eigen::VectorXcd& in, Eigen::VectorXcd& out) {
    out = factor.solve(in);
    ++solves;
  };
  const double diagScale = meanDiagonal(s.E);
  const Eigen::VectorXcd x0 = Eigen::VectorXcd::Ones(s.E.rows());

  for (double tol : {1e-4, 1e-8, 1e-10}) {
    SCOPED_TRACE(tol);
    std::vector<std::pair<double, double>> trace; // every step checked
    const EigenRun checked = lanczosSmallest(applyInverse, s.E, x0, tol, 50, diagScale, CancelToken(), &trace);
    solves = 0;
    const EigenRun fast = lanczosSmallest(applyInverse, s.E, x0, tol, 50, diagScale, CancelToken());
    ASSERT_TRUE(checked.converged);
    ASSERT_TRUE(fast.converged);
    EXPECT_EQ(fast.solves, checked.solves);
    EXPECT_EQ(solves, checked.solves);
    EXPECT_LT(fast.residual, tol);
    EXPECT_DOUBLE_EQ(fast.residual, checked.residual);
    EXPECT_DOUBLE_EQ(fast.gamma, checked.gamma);
    EXPECT_LT((fast.x - checked.x).norm(), 1e-12);
    ASSERT_EQ(static_cast<int>(trace.size()), checked.solves);
    // S's relative residual of the Ritz vector never exceeds E's: leaving a check out while it is above what
    // would be accepted cannot skip a converged step.
    int below = 0;
    for (const auto& [estimate, residual] : trace) {
      EXPECT_GE(residual, estimate);
      below += estimate < 2.0 * tol;
    }
    // ... and it is the estimate that decides: the checks left out are the steps whose estimate was far off.
    EXPECT_GE(checked.solves - below, 2) << "too few steps were far from convergence to test anything";
  }
}

} // namespace
