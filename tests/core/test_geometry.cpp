// Geometric building blocks: the cotan Laplacian, quasi-conformal error, similarity fitting, generated meshes.

#include "spin/mesh/geometry.h"
#include "spin/mesh/primitives.h"
#include "test_util.h"

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <random>

namespace spin {
namespace {

TEST(Geometry, LaplacianIsSymmetricPsdWithConstantsInKernel) {
  auto mesh = test::sphereMesh(4);
  const Eigen::SparseMatrix<double> L = cotanLaplacian(*mesh);
  EXPECT_LT((L - Eigen::SparseMatrix<double>(L.transpose())).norm(), 1e-14 * L.norm());
  EXPECT_LT((L * Eigen::VectorXd::Ones(mesh->nVertices())).norm(), 1e-12 * L.norm());
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig{Eigen::MatrixXd(L)};
  EXPECT_GT(eig.eigenvalues()[0], -1e-12);
  EXPECT_GT(eig.eigenvalues()[1], 1e-3); // connected: a one-dimensional kernel
  // On the unit sphere, L x = 2 M x for the coordinate functions (eigenvalue 2 of the Laplace-Beltrami
  // operator): check it to discretisation accuracy.
  auto fine = test::sphereMesh(16);
  const Eigen::MatrixX3d LX = cotanLaplacian(*fine) * fine->V;
  const Eigen::VectorXd mass = vertexAreas(fine->V, fine->F);
  const Eigen::MatrixX3d MX = 2.0 * mass.asDiagonal() * fine->V;
  EXPECT_LT((LX - MX).norm() / MX.norm(), 0.01);
}

TEST(Geometry, QuasiConformalErrorOfKnownMaps) {
  auto disk = test::diskMesh(6);
  // A similarity has Q = 1 everywhere.
  Similarity s;
  s.scale = 2.5;
  s.rotation = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  s.translation = {1, -2, 3};
  const Eigen::VectorXd q1 = quasiConformalError(disk->V, s.apply(disk->V), disk->F);
  EXPECT_LT((q1.array() - 1.0).abs().maxCoeff(), 1e-12);
  // A stretch by 3 along x has Q = 3 on every face.
  Eigen::MatrixX3d stretched = disk->V;
  stretched.col(0) *= 3.0;
  const Eigen::VectorXd q3 = quasiConformalError(disk->V, stretched, disk->F);
  EXPECT_LT((q3.array() - 3.0).abs().maxCoeff(), 1e-12);
  const QuasiConformalStats st = quasiConformalStats(q3, faceAreas(disk->V, disk->F));
  EXPECT_NEAR(st.mean, 3.0, 1e-12);
  EXPECT_NEAR(st.max, 3.0, 1e-12);
}

// Against an independent reference: the singular values of the affine map, from Eigen's SVD of the 3x2 matrix
// taking each triangle's edges in an orthonormal frame of its plane to the deformed edges (in 3D), on random
// triangles of every shape (slivers, flips and collapses included).
TEST(Geometry, QuasiConformalErrorMatchesTheSvdOfEachTrianglesMap) {
  std::mt19937 rng(7);
  std::normal_distribution<double> n(0.0, 1.0);
  const int count = 2000;
  Eigen::MatrixX3d V(3 * count, 3), W(3 * count, 3);
  Eigen::MatrixX3i F(count, 3);
  for (int f = 0; f < count; ++f) {
    for (int c = 0; c < 3; ++c)
      for (int k = 0; k < 3; ++k) V(3 * f + c, k) = n(rng), W(3 * f + c, k) = n(rng);
    if (f % 10 == 1) W.row(3 * f + 2) = 0.5 * (W.row(3 * f) + W.row(3 * f + 1)) + 1e-3 * W.row(3 * f + 2); // sliver
    if (f % 10 == 2) W.row(3 * f + 2) = 2 * W.row(3 * f + 1) - W.row(3 * f);                               // collapsed
    if (f % 10 == 3) W.block(3 * f, 0, 3, 3) = -0.3 * V.block(3 * f, 0, 3, 3);                             // similarity
    F.row(f) << 3 * f, 3 * f + 1, 3 * f + 2;
  }
  const Eigen::VectorXd q = quasiConformalError(V, W, F);
  for (int f = 0; f < count; ++f) {
    const Eigen::Vector3d e1 = (V.row(3 * f + 1) - V.row(3 * f)).transpose();
    const Eigen::Vector3d e2 = (V.row(3 * f + 2) - V.row(3 * f)).transpose();
    const Eigen::Vector3d x = e1.normalized(), y = (e2 - e2.dot(x) * x).normalized();
    Eigen::Matrix2d S;
    S << e1.dot(x), e2.dot(x), e1.dot(y), e2.dot(y);
    Eigen::Matrix<double, 3, 2> D;
    D.col(0) = (W.row(3 * f + 1) - W.row(3 * f)).transpose();
    D.col(1) = (W.row(3 * f + 2) - W.row(3 * f)).transpose();
    const Eigen::Vector2d sv = Eigen::JacobiSVD<Eigen::Matrix<double, 3, 2>>(D * S.inverse()).singularValues();
    if (f % 10 == 2) {
      EXPECT_TRUE(std::isinf(q[f]) || q[f] > 1e12) << "face " << f << ": " << q[f];
    } else {
      EXPECT_NEAR(q[f], sv[0] / sv[1], 1e-9 * sv[0] / sv[1]) << "face " << f;
    }
    if (f % 10 == 3) {
      EXPECT_NEAR(q[f], 1.0, 1e-12) << "face " << f;
    }
  }
}

TEST(Geometry, BestSimilarityRecoversAKnownSimilarity) {
  auto mesh = test::sphereMesh(3);
  Similarity s;
  s.scale = 0.3;
  s.rotation = Eigen::AngleAxisd(2.0, Eigen::Vector3d(-1, 0.5, 2).normalized()).toRotationMatrix();
  s.translation = {5, 6, -7};
  const Eigen::MatrixX3d moved = s.apply(mesh->V);
  const Eigen::VectorXd w = vertexAreas(mesh->V, mesh->F);
  const Similarity fit = bestSimilarity(mesh->V, moved, w, false);
  EXPECT_NEAR(fit.scale, 0.3, 1e-12);
  EXPECT_LT((fit.rotation - s.rotation).norm(), 1e-12);
  EXPECT_LT((fit.apply(mesh->V) - moved).norm(), 1e-10);
  const Similarity byArea =
      bestSimilarity(mesh->V, moved, w, true, totalArea(mesh->V, mesh->F), totalArea(moved, mesh->F));
  EXPECT_NEAR(byArea.scale, 0.3, 1e-12);
  EXPECT_LT(similarityAlignedError(moved, mesh->V), 1e-12);
  Eigen::MatrixX3d bent = mesh->V;
  bent.col(2) *= 1.5;
  EXPECT_GT(similarityAlignedError(bent, mesh->V), 0.1);
}

TEST(Primitives, SpheresAreClosedOutwardAndSized) {
  Eigen::MatrixX3d V;
  Eigen::MatrixX3i F;
  icosahedralSphere(20, V, F);
  EXPECT_EQ(F.rows(), 8000);
  EXPECT_EQ(V.rows(), 4002);
  TriMesh m;
  ASSERT_TRUE(buildTriMesh(V, F, m).ok());
  EXPECT_TRUE(m.closed());
  EXPECT_EQ(m.genus, 0);
  EXPECT_NEAR(enclosedVolume(V, F), 4.0 / 3.0 * M_PI, 0.01); // positive: counter-clockwise seen from outside
  cubeSphere(10, V, F);
  EXPECT_EQ(V.rows(), 6 * 100 + 2);
  ASSERT_TRUE(buildTriMesh(V, F, m).ok());
  EXPECT_EQ(m.genus, 0);
  EXPECT_NEAR(enclosedVolume(V, F), 4.0 / 3.0 * M_PI, 0.1);
  const ObjModel uv = uvSphere(24, 12);
  ASSERT_TRUE(buildTriMesh(uv, m).ok());
  EXPECT_TRUE(m.hasUV);
  EXPECT_EQ(m.genus, 0);
  EXPECT_TRUE(m.closed());
  EXPECT_GT(enclosedVolume(m.V, m.F), 3.5);
}

TEST(Primitives, SquareGridIsTheUnitSquareFacingUpWithAlternatingDiagonals) {
  Eigen::MatrixX3d V;
  Eigen::MatrixX3i F;
  squareGrid(6, V, F);
  EXPECT_EQ(V.rows(), 49);
  EXPECT_EQ(F.rows(), 72);
  EXPECT_EQ(V.colwise().minCoeff(), Eigen::RowVector3d(0, 0, 0));
  EXPECT_EQ(V.colwise().maxCoeff(), Eigen::RowVector3d(1, 1, 0));
  TriMesh m;
  ASSERT_TRUE(buildTriMesh(V, F, m).ok());
  ASSERT_EQ(m.nBoundaryLoops(), 1);
  EXPECT_EQ(m.boundaryLoops[0].size(), 24u);
  EXPECT_EQ(m.genus, 0);
  EXPECT_NEAR(totalArea(V, F), 1.0, 1e-14);
  int rising = 0, falling = 0; // the quads' diagonals, by direction
  for (int f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
    EXPECT_GT((b - a).cross(c - a).z(), 0) << f; // counter-clockwise seen from +z
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d e = V.row(F(f, (k + 1) % 3)) - V.row(F(f, k));
      if (std::abs(e.x()) > 1e-12 && std::abs(e.y()) > 1e-12) (e.x() * e.y() > 0 ? rising : falling)++;
    }
  }
  EXPECT_EQ(rising, 36); // each of the 36 diagonals is in two faces: half the quads split each way
  EXPECT_EQ(falling, 36);
}

} // namespace
} // namespace spin

namespace spin {
namespace {
// The demo's atlas: every corner's texture coordinate maps back to its vertex's direction, and the
// stereographic charts make a checkerboard conformal (the UV map's quasi-conformal error is 1 up to the
// discretisation), with both discs keeping the surface's orientation.
TEST(Primitives, TexturedSphereAtlasIsConformal) {
  const ObjModel model = texturedSphere(16, "demo.mtl", "demo");
  TriMesh mesh;
  ASSERT_TRUE(buildTriMesh(model, mesh).ok());
  ASSERT_TRUE(mesh.hasUV);
  EXPECT_EQ(model.materialNames.size(), 1u);
  Eigen::MatrixX3d uvAsPositions(3 * mesh.nFaces(), 3), corners(3 * mesh.nFaces(), 3);
  Eigen::MatrixX3i F(mesh.nFaces(), 3);
  for (int f = 0; f < mesh.nFaces(); ++f)
    for (int c = 0; c < 3; ++c) {
      Eigen::Vector3d d;
      EXPECT_TRUE(stereographicAtlasDirection(mesh.cornerUV(f, 2 * c), mesh.cornerUV(f, 2 * c + 1), d));
      EXPECT_LT((d - mesh.V.row(mesh.F(f, c)).transpose()).norm(), 1e-12);
      uvAsPositions.row(3 * f + c) << mesh.cornerUV(f, 2 * c), mesh.cornerUV(f, 2 * c + 1), 0.0;
      corners.row(3 * f + c) = mesh.V.row(mesh.F(f, c));
      F(f, c) = 3 * f + c;
    }
  const Eigen::VectorXd q = quasiConformalError(corners, uvAsPositions, F);
  const QuasiConformalStats st = quasiConformalStats(q, faceAreas(corners, F));
  EXPECT_LT(st.mean, 1.05); // 1.038 at N = 16 (linear interpolation of a conformal map; halves with h)
  EXPECT_LT(st.max, 1.1);   // the cube-face charts this replaced had 1.22 and 1.56
  // Orientation: the UV triangles are counter-clockwise (positive signed area) like the surface's.
  for (int f = 0; f < mesh.nFaces(); ++f) {
    const Eigen::Vector2d a(mesh.cornerUV(f, 0), mesh.cornerUV(f, 1)), b(mesh.cornerUV(f, 2), mesh.cornerUV(f, 3)),
        c(mesh.cornerUV(f, 4), mesh.cornerUV(f, 5));
    const Eigen::Vector2d e1 = b - a, e2 = c - a;
    EXPECT_GT(e1.x() * e2.y() - e1.y() * e2.x(), 0) << f;
  }
}
} // namespace
} // namespace spin
