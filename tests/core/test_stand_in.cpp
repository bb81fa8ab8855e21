// The stand-in drawn while the view moves on a large mesh (stand_in.h): a smaller surface of the same
// shape and topology in the mesh's own vertex numbers; per-face values carried by area (their integral kept);
// each corner's UV the one its vertex has on the fine mesh, on the coarse face's side of a seam.

#include "spin/mesh/stand_in.h"

#include "spin/mesh/geometry.h"
#include "spin/mesh/primitives.h"

#include "test_util.h"

#include <atomic>
#include <cmath>
#include <set>

namespace spin {
namespace {

using test::cubeSphereMesh;
using test::diskMesh;

Eigen::Vector3d centroidOf(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, int f) {
  return (V.row(F(f, 0)) + V.row(F(f, 1)) + V.row(F(f, 2))).transpose() / 3.0;
}

TEST(StandIn, IsASmallerSurfaceOfTheSameShapeInTheMeshsVertexNumbers) {
  auto fine = cubeSphereMesh(48); // 27,648 faces
  StandIn s;
  ASSERT_TRUE(buildStandIn(*fine, 3000, s).ok());
  EXPECT_LE(s.nFaces(), 3000);
  EXPECT_GE(s.nFaces(), 2000);
  // Closed, genus 0: every edge in two faces, V - E + F = 2 over the vertices it uses.
  std::set<int> used;
  std::set<std::pair<int, int>> edges;
  for (int t = 0; t < s.nFaces(); ++t)
    for (int k = 0; k < 3; ++k) {
      const int a = s.F(t, k), b = s.F(t, (k + 1) % 3);
      ASSERT_GE(a, 0);
      ASSERT_LT(a, fine->nVertices());
      used.insert(a);
      edges.insert({std::min(a, b), std::max(a, b)});
    }
  EXPECT_EQ(static_cast<int>(used.size()) - static_cast<int>(edges.size()) + s.nFaces(), 2);
  EXPECT_EQ(2 * edges.size(), 3 * static_cast<size_t>(s.nFaces()));
  // Its area is close to the sphere's, and it faces the same way (outward normals).
  EXPECT_NEAR(faceAreas(fine->V, s.F).sum() / faceAreas(fine->V, fine->F).sum(), 1.0, 0.01);
  for (int t = 0; t < s.nFaces(); ++t) {
    const Eigen::Vector3d a = fine->V.row(s.F(t, 0)), b = fine->V.row(s.F(t, 1)), c = fine->V.row(s.F(t, 2));
    ASSERT_GT((b - a).cross(c - a).dot(a + b + c), 0) << "face " << t << " turned over";
  }
  EXPECT_TRUE(s.cornerUV.size() == 0); // the generated sphere has no UVs
  ASSERT_EQ(static_cast<int>(s.fineFace.size()), s.nFaces());
  for (int t = 0; t < s.nFaces(); ++t) {
    ASSERT_GE(s.fineFace[t], 0);
    // Under the coarse face: nearer its centroid than its shortest edge is long.
    double shortest = 1e9;
    for (int k = 0; k < 3; ++k)
      shortest = std::min(shortest, (fine->V.row(s.F(t, k)) - fine->V.row(s.F(t, (k + 1) % 3))).norm());
    ASSERT_LT((centroidOf(fine->V, fine->F, s.fineFace[t]) - centroidOf(fine->V, s.F, t)).norm(), shortest) << t;
  }
}

TEST(StandIn, CarriesPerFaceValuesByAreaKeepingTheirIntegral) {
  auto fine = cubeSphereMesh(48);
  StandIn s;
  ASSERT_TRUE(buildStandIn(*fine, 3000, s).ok());
  Eigen::VectorXd value(fine->nFaces());
  for (int f = 0; f < fine->nFaces(); ++f) value[f] = centroidOf(fine->V, fine->F, f).z(); // smooth: z
  const Eigen::VectorXd coarse = s.transfer.apply(value);
  ASSERT_EQ(coarse.size(), s.nFaces());
  const Eigen::VectorXd fineArea = faceAreas(fine->V, fine->F);
  EXPECT_NEAR(s.transfer.mappedArea.dot(coarse), fineArea.dot(value), 1e-9); // the integral
  // Each coarse face gets about the value at its own centroid (z varies by its size across a coarse face).
  for (int t = 0; t < s.nFaces(); ++t) ASSERT_NEAR(coarse[t], centroidOf(fine->V, s.F, t).z(), 0.06) << "face " << t;
  EXPECT_NEAR((s.transfer.apply(Eigen::VectorXd::Constant(fine->nFaces(), 0.7)).array() - 0.7).abs().maxCoeff(), 0,
              1e-12);
}

TEST(StandIn, CornersKeepTheirVerticesUVsAndFacesTakeTheirSideOfASeam) {
  // The unit square with UV = (x, y), plus 5 on the half x < 0.5 (a seam along x = 0.5: the sides differ by 5).
  auto fine = diskMesh(60);
  fine->hasUV = true;
  fine->cornerUV.resize(fine->nFaces(), 6);
  for (int f = 0; f < fine->nFaces(); ++f) {
    const double shift = centroidOf(fine->V, fine->F, f).x() < 0.5 ? 5.0 : 0.0;
    for (int k = 0; k < 3; ++k) {
      fine->cornerUV(f, 2 * k) = fine->V(fine->F(f, k), 0) + shift;
      fine->cornerUV(f, 2 * k + 1) = fine->V(fine->F(f, k), 1) + shift;
    }
  }
  StandIn s;
  ASSERT_TRUE(buildStandIn(*fine, fine->nFaces() / 8, s).ok());
  ASSERT_EQ(s.cornerUV.rows(), s.nFaces());
  for (int t = 0; t < s.nFaces(); ++t) {
    const Eigen::Vector3d c = centroidOf(fine->V, s.F, t);
    double lo = 1e9, hi = -1e9;
    for (int k = 0; k < 3; ++k) lo = std::min(lo, fine->V(s.F(t, k), 0)), hi = std::max(hi, fine->V(s.F(t, k), 0));
    ASSERT_FALSE(lo < 0.5 && hi > 0.5) << "face " << t << " crosses the seam"; // its vertices stay
    const double shift = c.x() < 0.5 ? 5.0 : 0.0;
    for (int k = 0; k < 3; ++k) {
      const int v = s.F(t, k);
      // A vertex on the seam has both sides' UVs: the coarse face gets the one of its side.
      ASSERT_NEAR(s.cornerUV(t, 2 * k), fine->V(v, 0) + shift, 1e-12) << "face " << t << " corner " << k;
      ASSERT_NEAR(s.cornerUV(t, 2 * k + 1), fine->V(v, 1) + shift, 1e-12);
    }
  }
}

TEST(StandIn, NoFaceMixesTwoLabels) {
  // The unit square, no UVs, labelled 0 left of x = 0.5 and 1 right of it (two materials).
  auto fine = diskMesh(60);
  std::vector<int> label(fine->nFaces());
  for (int f = 0; f < fine->nFaces(); ++f) label[f] = centroidOf(fine->V, fine->F, f).x() < 0.5 ? 0 : 1;
  StandIn s;
  ASSERT_TRUE(buildStandIn(*fine, fine->nFaces() / 8, s, CancelToken(), &label).ok());
  EXPECT_LT(s.nFaces(), fine->nFaces() / 4);
  for (int t = 0; t < s.nFaces(); ++t) {
    double lo = 1e9, hi = -1e9;
    for (int k = 0; k < 3; ++k) lo = std::min(lo, fine->V(s.F(t, k), 0)), hi = std::max(hi, fine->V(s.F(t, k), 0));
    ASSERT_FALSE(lo < 0.5 && hi > 0.5) << "face " << t << " mixes the labels";
    EXPECT_EQ(label[s.fineFace[t]], centroidOf(fine->V, s.F, t).x() < 0.5 ? 0 : 1) << t;
  }
  label.pop_back();
  EXPECT_EQ(buildStandIn(*fine, 500, s, CancelToken(), &label).code, StatusCode::InvalidInput);
}

TEST(StandIn, EachFaceMapsToACoarseFaceOfItsOwnPart) {
  // Two spheres passing through each other (centres 0.6 apart): every fine face's coarse face is of its part, so
  // a value per part is carried exactly, with no mixing where they cross.
  Eigen::MatrixX3d V1, V2;
  Eigen::MatrixX3i F1, F2;
  cubeSphere(24, V1, F1);
  cubeSphere(24, V2, F2);
  V2.col(0).array() += 0.6;
  Eigen::MatrixX3d V(V1.rows() + V2.rows(), 3);
  V << V1, V2;
  Eigen::MatrixX3i F(F1.rows() + F2.rows(), 3);
  F << F1, (F2.array() + static_cast<int>(V1.rows())).matrix();
  TriMesh fine;
  ASSERT_TRUE(buildTriMeshReporting(modelFromArrays(V, F), fine).ok()); // several parts allowed
  ASSERT_EQ(fine.nComponents, 2);
  ASSERT_TRUE(fine.solvable());
  StandIn s;
  ASSERT_TRUE(buildStandIn(fine, fine.nFaces() / 6, s).ok());
  const auto partOfVertex = [&](int v) { return v < V1.rows() ? 0 : 1; };
  for (int f = 0; f < fine.nFaces(); ++f)
    ASSERT_EQ(partOfVertex(s.F(s.transfer.target[f], 0)), fine.faceComponent[f] == fine.faceComponent[0] ? 0 : 1)
        << "fine face " << f << " maps to the other part";
  Eigen::VectorXd part(fine.nFaces());
  for (int f = 0; f < fine.nFaces(); ++f) part[f] = f < F1.rows() ? 0.0 : 1.0;
  const Eigen::VectorXd coarse = s.transfer.apply(part);
  for (int t = 0; t < s.nFaces(); ++t) ASSERT_EQ(coarse[t], partOfVertex(s.F(t, 0))) << "coarse face " << t;
}

TEST(StandIn, RefusesAMeshThatSeamsKeepFromDecimating) {
  // Every face its own UV chart: every vertex is on a seam, nothing collapses.
  auto fine = cubeSphereMesh(16);
  fine->hasUV = true;
  fine->cornerUV.resize(fine->nFaces(), 6);
  for (int f = 0; f < fine->nFaces(); ++f)
    for (int k = 0; k < 6; ++k) fine->cornerUV(f, k) = 0.001 * f + 0.1 * k;
  StandIn s;
  const Status st = buildStandIn(*fine, fine->nFaces() / 8, s);
  EXPECT_EQ(st.code, StatusCode::InvalidInput);
  EXPECT_NE(st.message.find("seams"), std::string::npos) << st.message;
}

TEST(StandIn, RefusesWhatItCannotBuildAndStopsWhenCancelled) {
  auto fine = cubeSphereMesh(16);
  StandIn s;
  EXPECT_EQ(buildStandIn(*fine, fine->nFaces(), s).code, StatusCode::InvalidInput);
  EXPECT_EQ(buildStandIn(*fine, 2, s).code, StatusCode::InvalidInput);
  std::atomic<std::uint64_t> latest{1};
  const CancelToken stale(&latest, 0);
  EXPECT_EQ(buildStandIn(*fine, 500, s, stale).code, StatusCode::Cancelled);
  EXPECT_EQ(s.nFaces(), 0); // nothing half-built is left in out
}

} // namespace
} // namespace spin
