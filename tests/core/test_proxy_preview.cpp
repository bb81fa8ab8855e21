// The multiresolution preview of large meshes (proxy_preview.h): the proxy is a faithful, smaller
// surface; rho's transfer keeps its integral; lambda's lift reproduces what the proxy's vertices carry; and the
// preview lands near the converged fine surface on a smooth bump.

#include "spin/solver/proxy_preview.h"

#include "spin/mesh/geometry.h"
#include "spin/solver/spin_solver.h"

#include "test_util.h"

#include <cmath>
#include <cstdint>
#include <cstdio>

namespace spin {
namespace {

using test::cubeSphereMesh;

// A smooth bump of rho around +z: what a soft brush paints.
Eigen::VectorXd bump(const TriMesh& mesh, double amount) {
  Eigen::VectorXd rho(mesh.nFaces());
  for (int f = 0; f < mesh.nFaces(); ++f) {
    const Eigen::Vector3d c =
        ((mesh.V.row(mesh.F(f, 0)) + mesh.V.row(mesh.F(f, 1)) + mesh.V.row(mesh.F(f, 2))) / 3.0).transpose();
    rho[f] = amount * std::exp(-(c.normalized() - Eigen::Vector3d(0, 0, 1)).squaredNorm() / 0.25);
  }
  return rho;
}

double relativeDistance(const Eigen::MatrixX3d& a, const Eigen::MatrixX3d& b) {
  const double diagonal = (a.colwise().maxCoeff() - a.colwise().minCoeff()).norm();
  return std::sqrt((a - b).rowwise().squaredNorm().mean()) / diagonal;
}

TEST(ProxyPreview, TheProxyIsASmallerSurfaceOfTheSameShape) {
  auto fine = cubeSphereMesh(48); // 27,648 faces
  ProxyPreview proxy(*fine, 3000);
  ASSERT_TRUE(proxy.status().ok()) << proxy.status().message;
  const TriMesh& p = proxy.proxy();
  EXPECT_LE(p.nFaces(), 3000);
  EXPECT_GE(p.nFaces(), 2000);
  EXPECT_TRUE(p.closed());
  EXPECT_EQ(p.genus, 0);
  // Its vertices are fine vertices, so on the unit sphere; its area is close to the sphere's.
  EXPECT_NEAR(p.V.rowwise().norm().minCoeff(), 1.0, 1e-12);
  EXPECT_NEAR(faceAreas(p.V, p.F).sum() / faceAreas(fine->V, fine->F).sum(), 1.0, 0.01);
}

TEST(ProxyPreview, RhoKeepsItsIntegralAndLambdaItsValuesAtTheProxyVertices) {
  auto fine = cubeSphereMesh(48);
  ProxyPreview proxy(*fine, 3000);
  ASSERT_TRUE(proxy.status().ok()) << proxy.status().message;
  const Eigen::VectorXd rho = bump(*fine, 2.0);
  const Eigen::VectorXd coarse = proxy.transferRho(rho);
  const double fineIntegral = faceAreas(fine->V, fine->F).dot(rho);
  const double coarseIntegral = faceAreas(proxy.proxy().V, proxy.proxy().F).dot(coarse);
  EXPECT_NEAR(coarseIntegral / fineIntegral, 1.0, 0.02);
  // A constant stays the constant.
  EXPECT_NEAR((proxy.transferRho(Eigen::VectorXd::Constant(fine->nFaces(), 0.7)).array() - 0.7).abs().maxCoeff(), 0,
              1e-12);
  // A field linear in the position is reproduced at the fine vertices up to the proxy's flatness error.
  const TriMesh& p = proxy.proxy();
  Eigen::MatrixX4d linear(p.nVertices(), 4);
  for (int v = 0; v < p.nVertices(); ++v) linear.row(v) << 1.0, p.V(v, 0), p.V(v, 1), 2.0 * p.V(v, 2);
  const Eigen::MatrixX4d lifted = proxy.liftLambda(linear);
  double worst = 0, longest = 0;
  for (int v = 0; v < fine->nVertices(); ++v) {
    // The nearest proxy point of a fine vertex: inside the sphere, in the direction of the vertex up to the
    // proxy's sagitta (its edge length squared / 8).
    const Eigen::RowVector3d q(lifted(v, 1), lifted(v, 2), lifted(v, 3) / 2.0);
    EXPECT_NEAR(lifted(v, 0), 1.0, 1e-12);
    worst = std::max(worst, (q.normalized() - fine->V.row(v)).norm());
  }
  for (int e = 0; e < p.nEdges(); ++e)
    longest = std::max(longest, (p.V.row(p.edges(e, 0)) - p.V.row(p.edges(e, 1))).norm());
  EXPECT_LT(worst, longest * longest / 4) << "longest proxy edge " << longest;
  // The proxy's own vertices get their own value.
  for (int v = 0; v < fine->nVertices(); ++v)
    if (fine->V.row(v) == p.V.row(0)) {
      EXPECT_NEAR((lifted.row(v) - linear.row(0)).norm(), 0, 1e-14);
    }
}

// The bound: on a 27,648-face sphere with a smooth bump of rho (height 3, width 0.5), a proxy of 4000 faces
// previews the converged surface to within 10 % of how far the bump moves it (measured 7.9 %), and the error
// falls with the proxy's size (1000 faces: 25 %; 16,000: 0.6 %; docs/performance.md).
TEST(ProxyPreview, APreviewOnTheProxyLandsNearTheConvergedSurfaceAndNearerWithAFinerProxy) {
  auto fine = cubeSphereMesh(48);
  SpinOptions o;
  const Eigen::VectorXd rho = bump(*fine, 3.0);
  SpinSolver reference(fine);
  const SpinResult converged = reference.solve(rho, o);
  ASSERT_TRUE(converged.converged);
  const double moved = relativeDistance(fine->V, converged.positions);
  EXPECT_GT(moved, 0.05);
  double off[2] = {0, 0};
  const int sizes[2] = {1000, 4000};
  for (int i = 0; i < 2; ++i) {
    SpinSolver solver(fine);
    ASSERT_TRUE(solver.setupStatus().ok());
    ASSERT_EQ(solver.prepareProxyPreview(0, sizes[i]), 1);
    EXPECT_EQ(solver.proxyPreviewParts(), 1);
    const std::uint64_t factorizations = factorizationCount();
    const SpinResult preview = solver.preview(rho, o);
    ASSERT_TRUE(preview.status.ok()) << preview.status.message;
    EXPECT_TRUE(preview.preview);
    EXPECT_EQ(factorizationCount() - factorizations, 1u); // the proxy's E only: nothing fine
    EXPECT_LT(preview.qMean, 1.05); // the lifted lambda, integrated, stays nearly conformal (converged: 1.013)
    off[i] = relativeDistance(converged.positions, preview.positions);
    std::printf("proxy of %d faces: the bump moved %.4f, the preview is %.5f off (%.1f %%), Q mean %.4f\n", sizes[i],
                moved, off[i], 100 * off[i] / moved, preview.qMean);
  }
  EXPECT_LT(off[1], 0.10 * moved);
  EXPECT_LT(off[1], 0.5 * off[0]);
}

// After a converged solve the proxy previews only the change: the solve's own rho gives its surface back, and a
// dab's preview is far nearer the dab's converged surface than the proxy's whole lambda, lifted, would be.
TEST(ProxyPreview, AfterASolveThePreviewIsOfTheChange) {
  auto fine = cubeSphereMesh(48);
  SpinOptions o;
  const Eigen::VectorXd rho0 = bump(*fine, 3.0);
  Eigen::VectorXd rho1 = rho0; // a dab at the equator
  for (int f = 0; f < fine->nFaces(); ++f) {
    const Eigen::Vector3d c = fine->V.row(fine->F(f, 0)).transpose();
    rho1[f] += 2.0 * std::exp(-(c - Eigen::Vector3d(1, 0, 0)).squaredNorm() / 0.05);
  }
  SpinSolver reference(fine);
  const SpinResult converged1 = reference.solve(rho1, o);
  ASSERT_TRUE(converged1.converged);

  SpinSolver plain(fine); // no fine solve yet: the proxy's lambda, lifted
  ASSERT_EQ(plain.prepareProxyPreview(0, 4000), 1);
  const double offPlain = relativeDistance(converged1.positions, plain.preview(rho1, o).positions);

  SpinSolver solver(fine);
  ASSERT_EQ(solver.prepareProxyPreview(0, 4000), 1);
  const SpinResult converged0 = solver.solve(rho0, o);
  ASSERT_TRUE(converged0.converged);
  const SpinResult again = solver.preview(rho0, o);
  ASSERT_TRUE(again.status.ok());
  EXPECT_LT(relativeDistance(converged0.positions, again.positions), 1e-9);
  const SpinResult preview = solver.preview(rho1, o);
  ASSERT_TRUE(preview.status.ok());
  const double offBased = relativeDistance(converged1.positions, preview.positions);
  const double change = relativeDistance(converged0.positions, converged1.positions);
  std::printf("a dab moving the surface %.4f: previewed %.5f off from the last solve, %.5f off from the lifted proxy\n",
              change, offBased, offPlain);
  EXPECT_GT(change, 0.005);
  EXPECT_LT(offBased, 0.3 * offPlain);
  EXPECT_LT(offBased, 0.2 * change);
}

// Previews that a proxy cannot serve keep the previous factor: a boundary condition, and meshes below the size.
TEST(ProxyPreview, SmallMeshesAndBoundaryConditionsKeepThePreviousFactor) {
  auto small = cubeSphereMesh(8);
  SpinSolver solver(small);
  EXPECT_EQ(solver.prepareProxyPreview(kProxyPreviewMinFaces, kProxyPreviewFaces), 0);
  EXPECT_EQ(solver.proxyPreviewParts(), 0);
  auto disk = test::diskMesh(40);
  SpinSolver diskSolver(disk);
  ASSERT_EQ(diskSolver.prepareProxyPreview(0, 800), 1);
  SpinOptions keep;
  keep.boundary = BoundaryCondition::Rotate;
  keep.rotateDegrees = 20;
  const Eigen::VectorXd rho = Eigen::VectorXd::Constant(disk->nFaces(), 1.0);
  const SpinResult solved = diskSolver.solve(rho, keep);
  ASSERT_TRUE(solved.status.ok()) << solved.status.message;
  const SpinResult preview = diskSolver.preview(rho, keep);
  ASSERT_TRUE(preview.status.ok());
  // The previous factor's preview of the rho just solved is that solve's surface.
  EXPECT_LT(relativeDistance(solved.positions, preview.positions), 1e-6);
}

// A proxy of a disk keeps its boundary loop; a mesh of several parts gets one proxy per large part.
TEST(ProxyPreview, ADiskKeepsItsBoundaryAndPartsGetAProxyEach) {
  auto disk = test::diskMesh(40);
  ProxyPreview proxy(*disk, 800);
  ASSERT_TRUE(proxy.status().ok()) << proxy.status().message;
  EXPECT_EQ(proxy.proxy().nBoundaryLoops(), 1);
  EXPECT_EQ(proxy.proxy().boundaryLoops[0].size(), disk->boundaryLoops[0].size()); // boundary vertices stay
  EXPECT_LE(proxy.proxy().nFaces(), 800 + 2);

  // Two spheres of 12,288 and 3072 faces in one model: with a limit of 5000 faces the larger part previews on a
  // proxy, the smaller one with its factor; the preview still moves both parts near their converged surfaces.
  ObjModel model;
  int base = 0, part = 0;
  for (int n : {32, 16}) {
    Eigen::MatrixX3d V;
    Eigen::MatrixX3i F;
    cubeSphere(n, V, F);
    for (int v = 0; v < V.rows(); ++v)
      model.positions.push_back(V.row(v).transpose() + Eigen::Vector3d(3.0 * part, 0, 0));
    for (int f = 0; f < F.rows(); ++f) {
      for (int k = 0; k < 3; ++k)
        model.cornerV.push_back(base + F(f, k)), model.cornerVT.push_back(-1), model.cornerVN.push_back(-1);
      model.polyStart.push_back(static_cast<int>(model.cornerV.size()));
      model.polyMaterial.push_back(-1);
      model.polyLine.push_back(0);
    }
    base += static_cast<int>(V.rows());
    ++part;
  }
  auto two = std::make_shared<TriMesh>();
  ASSERT_TRUE(buildTriMeshReporting(model, *two).ok());
  ASSERT_EQ(two->nComponents, 2);
  SpinSolver solver(two);
  ASSERT_TRUE(solver.setupStatus().ok()) << solver.setupStatus().message;
  EXPECT_EQ(solver.prepareProxyPreview(5000, 4000), 1);
  EXPECT_EQ(solver.proxyPreviewParts(), 1);
  SpinOptions o;
  Eigen::VectorXd rho = bump(*two, 3.0); // around +z of the first part; the second part's own bump:
  for (int f = 0; f < two->nFaces(); ++f) {
    const Eigen::Vector3d c = two->V.row(two->F(f, 0)).transpose() - Eigen::Vector3d(3, 0, 0);
    if (c.norm() < 1.5) rho[f] = 3.0 * std::exp(-(c.normalized() - Eigen::Vector3d(0, 0, 1)).squaredNorm() / 0.25);
  }
  // The last solve was of 0.8 times this rho: the large part previews on its proxy (4000 of 12,288 faces), the
  // small one with its previous factor; both land near their converged surfaces.
  ASSERT_TRUE(solver.solve(0.8 * rho, o).status.ok());
  const SpinResult preview = solver.preview(rho, o);
  ASSERT_TRUE(preview.status.ok()) << preview.status.message;
  SpinSolver reference(two);
  const SpinResult converged = reference.solve(rho, o);
  ASSERT_TRUE(converged.status.ok());
  const int n0 = 6 * 32 * 32 + 2, n1 = two->nVertices() - n0; // the first part's vertices come first
  const double moved0 = relativeDistance(two->V.topRows(n0), converged.positions.topRows(n0));
  const double off0 = relativeDistance(converged.positions.topRows(n0), preview.positions.topRows(n0));
  const double moved1 = relativeDistance(two->V.bottomRows(n1), converged.positions.bottomRows(n1));
  const double off1 = relativeDistance(converged.positions.bottomRows(n1), preview.positions.bottomRows(n1));
  std::printf("two parts: the proxy's part %.2g off of %.4f, the factor's part %.2g off of %.4f\n", off0, moved0, off1,
              moved1);
  EXPECT_GT(moved0, 0.02);
  EXPECT_LT(off0, 0.1 * moved0);
  EXPECT_LT(off1, 0.1 * moved1);
}

} // namespace
} // namespace spin
