// The solve pipeline: rho = 0 is the identity up to a similarity for every variant, the eigen residual meets the
// tolerance, Lanczos agrees with a dense eigensolver, warm starts and previews behave, cancellation works, and
// the result converges to a conformal map under refinement (Sec. 6.3, Figure 12).

#include "spin/base/memory.h"
#include "spin/mesh/geometry.h"
#include "spin/numerics/dirac.h"
#include "spin/solver/spin_solver.h"
#include "test_util.h"

#include <Eigen/Dense>
#include <atomic>
#include <cmath>

namespace spin {
namespace {

double relativeDifference(const Eigen::MatrixX3d& a, const Eigen::MatrixX3d& b) {
  const double radius = (b.rowwise() - b.colwise().mean()).rowwise().norm().maxCoeff();
  return (a - b).rowwise().norm().maxCoeff() / radius;
}

TEST(SpinSolver, ZeroRhoGivesBackTheInputForEveryVariant) {
  for (auto mesh : {test::sphereMesh(6), test::diskMesh(12)}) {
    SpinSolver solver(mesh);
    ASSERT_TRUE(solver.setupStatus().ok()) << solver.setupStatus().message;
    for (const VariantInfo& info : variantTable()) {
      const EigenVariant v = info.id;
      // SpinXForm's fixed three steps are for closed meshes (as SpinXForm itself): on a free-boundary disk the
      // near-kernel of E (discrete holomorphic functions) leaves them short of the constant solution.
      if (v == EigenVariant::SpinXForm && !mesh->closed()) continue;
      SpinOptions o;
      o.variant = v;
      const SpinResult r = solver.solve(Eigen::VectorXd::Zero(mesh->nFaces()), o);
      ASSERT_TRUE(r.status.ok()) << variantName(v) << ": " << r.status.message;
      EXPECT_LT(relativeDifference(r.positions, mesh->V), 1e-9) << variantName(v);
      EXPECT_LT(r.qMean - 1.0, 1e-9) << variantName(v);
      // Unit placement: a similar copy of the input.
      o.placement = Placement::Unit;
      const SpinResult u = solver.solve(Eigen::VectorXd::Zero(mesh->nFaces()), o);
      ASSERT_TRUE(u.status.ok());
      EXPECT_LT(similarityAlignedError(u.positions, mesh->V), 1e-9) << variantName(v);
      EXPECT_NEAR(u.positions.rowwise().norm().maxCoeff(), 1.0, 1e-12);
      EXPECT_LT(u.positions.colwise().mean().norm(), 1e-12);
    }
  }
}

// Nothing to do, nothing done: rho = 0 with the free or the kept boundary is the identity, returned
// bit for bit without a set-up or a factorisation; its Unit placement is the solver's own; anything else (a
// nonzero rho anywhere, a turned boundary) is solved.
// A mesh whose factor would not fit in the memory the machine has is refused before the factor is allocated,
// with the figures, instead of the process being killed halfway; with the memory there, the same mesh solves.
TEST(SpinSolver, AFactorThatDoesNotFitInMemoryIsRefusedWithItsSize) {
  struct Override {
    explicit Override(std::uint64_t bytes) { setAvailableMemoryOverride(bytes); }
    ~Override() { setAvailableMemoryOverride(0); }
  };
  auto mesh = test::sphereMesh(12);
  {
    const Override tight(64 * 1024);
    SpinSolver solver(mesh);
    const Status& s = solver.setupStatus();
    EXPECT_EQ(s.code, StatusCode::FactorizationFailed);
    EXPECT_NE(s.message.find("not enough memory to solve this mesh: the factor of E needs "), std::string::npos)
        << s.message;
    EXPECT_NE(s.message.find("and 64.0 KB (65536 bytes) are available"), std::string::npos) << s.message;
    EXPECT_FALSE(solver.solve(Eigen::VectorXd::Constant(mesh->nFaces(), 1.0), SpinOptions()).status.ok());
  }
  SpinSolver solver(mesh);
  ASSERT_TRUE(solver.setupStatus().ok()) << solver.setupStatus().message;
  EXPECT_TRUE(solver.solve(Eigen::VectorXd::Constant(mesh->nFaces(), 0.5), SpinOptions()).status.ok());
}

TEST(SpinSolver, ZeroRhoIsTheIdentityWithoutAFactorisation) {
  auto sphere = test::sphereMesh(6);
  auto disk = test::diskMesh(8);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(sphere->nFaces());
  SpinOptions o;
  EXPECT_TRUE(isIdentityRequest(*sphere, zero, o));
  Eigen::VectorXd negativeZero = zero;
  negativeZero[3] = -0.0;
  EXPECT_TRUE(isIdentityRequest(*sphere, negativeZero, o));
  Eigen::VectorXd one = zero;
  one[sphere->nFaces() - 1] = 1e-300;
  EXPECT_FALSE(isIdentityRequest(*sphere, one, o));
  EXPECT_FALSE(isIdentityRequest(*sphere, Eigen::VectorXd::Zero(3), o));
  SpinOptions turned;
  turned.boundary = BoundaryCondition::Rotate;
  turned.rotateDegrees = 10;
  EXPECT_FALSE(isIdentityRequest(*disk, Eigen::VectorXd::Zero(disk->nFaces()), turned));
  SpinOptions keep;
  keep.boundary = BoundaryCondition::Keep;
  EXPECT_TRUE(isIdentityRequest(*disk, Eigen::VectorXd::Zero(disk->nFaces()), keep));

  const std::uint64_t before = factorizationCount();
  const SpinResult r = identityResult(*sphere, o);
  EXPECT_EQ(factorizationCount(), before);
  ASSERT_TRUE(r.status.ok());
  EXPECT_EQ(r.positions, sphere->V); // bit for bit
  EXPECT_TRUE(r.converged);
  EXPECT_EQ(r.qMean, 1.0);
  EXPECT_EQ(r.qcPerFace.size(), sphere->nFaces());
  EXPECT_EQ(r.lambda.col(0), Eigen::VectorXd::Ones(sphere->nVertices()));

  // The solver's answer to the same request is the same surface (to its tolerance), after factorisations.
  SpinSolver solver(sphere);
  SpinOptions unit;
  unit.placement = Placement::Unit;
  const SpinResult solved = solver.solve(zero, unit);
  EXPECT_GT(factorizationCount(), before); // the Laplacian and E at least: the counter counts
  const SpinResult fast = identityResult(*sphere, unit);
  EXPECT_LT((fast.positions - solved.positions).cwiseAbs().maxCoeff(), 1e-9);
}

// A constant rho on a closed surface with the standard variant: lambda = 1 is an exact eigenvector of E for every
// constant, and the solve from its start lambda = 1 ends there; the identity is that answer, eigenvalue included,
// without a factorisation. Not for an open surface, the other variants, or a rho that is not one constant.
TEST(SpinSolver, ConstantRhoOnAClosedSurfaceIsTheIdentity) {
  auto sphere = test::sphereMesh(6);
  SpinOptions o;
  SpinSolver solver(sphere);
  for (double c : {0.5, -3.0, 20.0}) {
    SCOPED_TRACE(c);
    const Eigen::VectorXd rho = Eigen::VectorXd::Constant(sphere->nFaces(), c);
    ASSERT_TRUE(isIdentityRequest(*sphere, rho, o));
    const std::uint64_t before = factorizationCount();
    const SpinResult fast = identityResult(*sphere, o, c);
    EXPECT_EQ(factorizationCount(), before);
    ASSERT_TRUE(fast.status.ok());
    EXPECT_EQ(fast.positions, sphere->V);
    const SpinResult solved = solver.solve(rho, o);
    ASSERT_TRUE(solved.status.ok()) << solved.status.message;
    EXPECT_EQ(solved.iterations, 1);
    EXPECT_NEAR(fast.eigenvalue, solved.eigenvalue, 1e-9 * solved.eigenvalue);
    // The solve places its surface by the Poisson step: the same shape up to a similarity.
    SpinOptions unit = o;
    unit.placement = Placement::Unit;
    const SpinResult placed = solver.solve(rho, unit);
    EXPECT_LT((identityResult(*sphere, unit, c).positions - placed.positions).cwiseAbs().maxCoeff(), 1e-9);
  }
  const Eigen::VectorXd two = Eigen::VectorXd::Constant(sphere->nFaces(), 2.0);
  SpinOptions generalized;
  generalized.variant = EigenVariant::Generalized;
  EXPECT_FALSE(isIdentityRequest(*sphere, two, generalized));
  SpinOptions spinxform;
  spinxform.variant = EigenVariant::SpinXForm;
  EXPECT_FALSE(isIdentityRequest(*sphere, two, spinxform));
  EXPECT_TRUE(isIdentityRequest(*sphere, Eigen::VectorXd::Zero(sphere->nFaces()), spinxform));
  Eigen::VectorXd almost = two;
  almost[7] = std::nextafter(2.0, 3.0);
  EXPECT_FALSE(isIdentityRequest(*sphere, almost, o));
  EXPECT_FALSE(isIdentityRequest(*sphere, Eigen::VectorXd::Constant(sphere->nFaces(), NAN), o));
  auto disk = test::diskMesh(8);
  EXPECT_FALSE(isIdentityRequest(*disk, Eigen::VectorXd::Constant(disk->nFaces(), 2.0), o));
}

TEST(SpinSolver, ResidualBelowToleranceAndMatchesDenseEigensolver) {
  auto mesh = test::sphereMesh(4);
  const Eigen::VectorXd rho = test::bumpRho(*mesh, {0, 0, 1}, 3.0, 0.5);
  SpinSolver solver(mesh);
  SpinOptions o;
  const SpinResult r = solver.solve(rho, o);
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  EXPECT_TRUE(r.converged);
  EXPECT_LT(r.eigenResidual, o.tolerance);

  // Dense reference: smallest eigenvalue of E = V A^H M_F A V, V = M_V^{-1/2} rescaled to mean 1.
  Eigen::VectorXd scale = vertexAreas(mesh->V, mesh->F).cwiseSqrt().cwiseInverse();
  scale /= scale.mean();
  DiracAssembler assembler(*mesh);
  ComplexMatrix E = assembler.pattern();
  assembler.assemble(rho, scale, DiracProduct::AhMA, E);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXcd> eig(
      Eigen::MatrixXcd(ComplexMatrix(E.selfadjointView<Eigen::Upper>())));
  EXPECT_NEAR(r.eigenvalue, eig.eigenvalues()[0], 1e-9 * std::abs(eig.eigenvalues()[0]));
  // And the returned lambda is the eigenvector: E (lambda / V) = gamma (lambda / V).
  Eigen::VectorXcd x = toComplexForm(r.lambda);
  for (int v = 0; v < mesh->nVertices(); ++v) x.segment<2>(2 * v) /= scale[v];
  const double res = (hermitianProduct(E, x) - r.eigenvalue * x).norm() / (r.eigenvalue * x.norm());
  EXPECT_LT(res, 1e-9);
  // A bump of rho changes the shape: the result is not a similar copy of the sphere.
  EXPECT_GT(similarityAlignedError(r.positions, mesh->V), 1e-2);
  EXPECT_LT(r.poissonResidual, 1e-8);
}

TEST(SpinSolver, GeneralizedSolvesEquationSix) {
  auto mesh = test::sphereMesh(5);
  const Eigen::VectorXd rho = test::bumpRho(*mesh, {1, 0, 0}, 2.0, 0.6);
  SpinSolver solver(mesh);
  SpinOptions o;
  o.variant = EigenVariant::Generalized;
  o.maxIterations = 400;
  const SpinResult r = solver.solve(rho, o);
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  EXPECT_LT(r.eigenResidual, o.tolerance);
  // Check Eq. 6 independently in the real form: A^T M A l = gamma B^T M A l.
  const int nF = mesh->nFaces();
  Eigen::SparseMatrix<double> P(4 * nF, 4 * nF);
  std::vector<Eigen::Triplet<double>> tp;
  for (int i = 0; i < 4 * nF; ++i) tp.emplace_back(i, i, rho[i / 4]);
  P.setFromTriplets(tp.begin(), tp.end());
  const Eigen::SparseMatrix<double> A = diracReal(*mesh) - P * averagingReal(*mesh);
  const Eigen::SparseMatrix<double> M = faceMassReal(*mesh);
  Eigen::VectorXd l(4 * mesh->nVertices());
  for (int v = 0; v < mesh->nVertices(); ++v) l.segment<4>(4 * v) = r.lambda.row(v).transpose();
  const Eigen::VectorXd lhs = Eigen::SparseMatrix<double>(A.transpose()) * (M * (A * l));
  const Eigen::VectorXd rhs = Eigen::SparseMatrix<double>(averagingReal(*mesh).transpose()) * (M * (A * l));
  EXPECT_LT((lhs - r.eigenvalue * rhs).norm() / (std::abs(r.eigenvalue) * rhs.norm()), 1e-8);
  // The standard problem's result is close (Sec. 5.5: "we can often solve" Eq. 7 instead).
  SpinOptions s;
  const SpinResult rs = solver.solve(rho, s);
  EXPECT_LT(relativeDifference(rs.positions, r.positions), 0.05);
}

TEST(SpinSolver, WarmStartAndPreview) {
  auto mesh = test::sphereMesh(8);
  const Eigen::VectorXd rho = test::bumpRho(*mesh, {0, 0, 1}, 3.0, 0.5);
  SpinSolver solver(mesh);
  SpinOptions o;
  const SpinResult cold = solver.solve(rho, o);
  ASSERT_TRUE(cold.status.ok());
  // A small change of rho (a brush dab): the warm start needs fewer solves than the cold one.
  Eigen::VectorXd rho2 = rho + test::bumpRho(*mesh, {1, 0, 0}, 0.3, 0.2);
  const SpinResult warm = solver.solve(rho2, o);
  ASSERT_TRUE(warm.status.ok());
  solver.resetWarmStart();
  const SpinResult cold2 = solver.solve(rho2, o);
  ASSERT_TRUE(cold2.status.ok());
  std::printf("  solves: cold %d, warm %d (same rho)\n", cold2.iterations, warm.iterations);
  EXPECT_LE(warm.iterations, cold2.iterations);
  EXPECT_LT(relativeDifference(warm.positions, cold2.positions), 1e-6);
  // Solving the same rho again from its own lambda: one solve confirms it.
  const SpinResult again = solver.solve(rho2, o);
  ASSERT_TRUE(again.status.ok());
  EXPECT_EQ(again.iterations, 1);
  EXPECT_LT(relativeDifference(again.positions, cold2.positions), 1e-9);

  // Preview with the previous factor lands close to the converged result of the new rho.
  Eigen::VectorXd rho3 = rho2 + test::bumpRho(*mesh, {0, 1, 0}, 0.3, 0.2);
  const SpinResult preview = solver.preview(rho3, o);
  ASSERT_TRUE(preview.status.ok()) << preview.status.message;
  EXPECT_TRUE(preview.preview);
  EXPECT_EQ(preview.iterations, o.previewIterations);
  const SpinResult exact = solver.solve(rho3, o);
  ASSERT_TRUE(exact.status.ok());
  EXPECT_LT(relativeDifference(preview.positions, exact.positions), 5e-3);
  EXPECT_LT(preview.eigenResidual, 1e-2);
}

// The first stroke after opening: the factor is of rho = 0, whose E is singular (the constants); a preview
// must still move the surface to (nearly) the converged result, not stay at the input.
TEST(SpinSolver, PreviewFromTheFactorOfRhoZeroFollowsTheNewRho) {
  auto mesh = test::sphereMesh(12);
  SpinSolver solver(mesh);
  SpinOptions o;
  const SpinResult identity = solver.solve(Eigen::VectorXd::Zero(mesh->nFaces()), o);
  ASSERT_TRUE(identity.status.ok());
  const Eigen::VectorXd rho = test::bumpRho(*mesh, {0, 0, 1}, 1.0, 0.4);
  const SpinResult preview = solver.preview(rho, o);
  ASSERT_TRUE(preview.status.ok()) << preview.status.message;
  SpinSolver fresh(mesh);
  const SpinResult exact = fresh.solve(rho, o);
  ASSERT_TRUE(exact.status.ok());
  const double moved = relativeDifference(exact.positions, mesh->V),
               off = relativeDifference(preview.positions, exact.positions);
  std::printf("  preview after rho = 0: %.2e off the converged result, which moved %.2e\n", off, moved);
  EXPECT_GT(moved, 1e-2);
  EXPECT_LT(off, 0.15 * moved); // a large change at once (20 % of the size): most of the way (measured 9 %)
  // More steps get closer.
  o.previewIterations = 4;
  solver.solve(Eigen::VectorXd::Zero(mesh->nFaces()), o);
  const double off4 = relativeDifference(solver.preview(rho, o).positions, exact.positions);
  std::printf("  with 4 steps: %.2e\n", off4);
  EXPECT_LT(off4, 0.5 * off);
}

TEST(SpinSolver, StaleTokenCancels) {
  auto mesh = test::sphereMesh(4);
  SpinSolver solver(mesh);
  std::atomic<std::uint64_t> latest{2};
  const SpinResult r = solver.solve(test::bumpRho(*mesh, {0, 0, 1}, 2.0, 0.5), SpinOptions{}, CancelToken(&latest, 1));
  EXPECT_EQ(r.status.code, StatusCode::Cancelled);
  const SpinResult ok = solver.solve(test::bumpRho(*mesh, {0, 0, 1}, 2.0, 0.5), SpinOptions{}, CancelToken(&latest, 2));
  EXPECT_TRUE(ok.status.ok());
}

TEST(SpinSolver, BadRhoIsRejected) {
  auto mesh = test::sphereMesh(2);
  SpinSolver solver(mesh);
  EXPECT_EQ(solver.solve(Eigen::VectorXd::Zero(3), SpinOptions{}).status.code, StatusCode::InvalidInput);
  Eigen::VectorXd rho = Eigen::VectorXd::Zero(mesh->nFaces());
  rho[0] = std::nan("");
  EXPECT_EQ(solver.solve(rho, SpinOptions{}).status.code, StatusCode::InvalidInput);
}

// Figure 12: with a smooth bump, Q_mean - 1 falls linearly with the mean edge length.
TEST(SpinSolver, ConvergesToConformalUnderRefinement) {
  std::vector<double> logH, logQ;
  for (int n : {4, 8, 16, 32}) {
    auto mesh = test::sphereMesh(n);
    const Eigen::VectorXd rho = test::bumpRho(*mesh, {0, 0, 1}, 4.0, 0.6);
    SpinSolver solver(mesh);
    const SpinResult r = solver.solve(rho, SpinOptions{});
    ASSERT_TRUE(r.status.ok()) << r.status.message;
    double h = 0;
    for (int e = 0; e < mesh->nEdges(); ++e)
      h += (mesh->V.row(mesh->edges(e, 0)) - mesh->V.row(mesh->edges(e, 1))).norm();
    h /= mesh->nEdges();
    logH.push_back(std::log(h));
    logQ.push_back(std::log(r.qMean - 1.0));
    std::printf("  n = %2d  h = %.4f  Q_mean - 1 = %.3e\n", n, h, r.qMean - 1.0);
  }
  // Least-squares slope of log(Q_mean - 1) against log(h).
  const int m = static_cast<int>(logH.size());
  double mx = 0, my = 0;
  for (int i = 0; i < m; ++i) mx += logH[i] / m, my += logQ[i] / m;
  double sxy = 0, sxx = 0;
  for (int i = 0; i < m; ++i) sxy += (logH[i] - mx) * (logQ[i] - my), sxx += (logH[i] - mx) * (logH[i] - mx);
  const double slope = sxy / sxx;
  std::printf("  fitted slope %.3f\n", slope);
  EXPECT_GE(slope, 0.9);
}

} // namespace
} // namespace spin
