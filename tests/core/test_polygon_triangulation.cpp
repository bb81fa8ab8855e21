// Polygon triangulation: the triangles of concave, self-touching and non-planar polygons cover the polygon
// once, none flipped; and the mesh, the repair and the OBJ loader cut polygons the same way.

#include "spin/io/obj_io.h"
#include "spin/mesh/mesh_repair.h"
#include "spin/mesh/polygon_triangulation.h"
#include "spin/mesh/tri_mesh.h"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <string>
#include <vector>

namespace spin {
namespace {

namespace fs = std::filesystem;
using Outline = std::vector<Eigen::Vector2d>;

Outline lShape() {
  return {{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}};
}

Outline star() {
  Outline s;
  for (int k = 0; k < 10; ++k) {
    const double a = M_PI / 2 + k * M_PI / 5, r = k % 2 ? 0.38 : 1.0;
    s.push_back({r * std::cos(a), r * std::sin(a)});
  }
  return s;
}

// A base with four teeth: every fan from a corner leaves the polygon.
Outline comb() {
  Outline c = {{0, 0}, {7, 0}, {7, 3}};
  for (int t = 0; t < 3; ++t) {
    const double x = 6 - 2 * t;
    c.insert(c.end(), {{x, 3}, {x, 1}, {x - 1, 1}, {x - 1, 3}});
  }
  c.insert(c.end(), {{0, 3}});
  return c;
}

double signedArea(const Outline& p) {
  double a = 0;
  for (size_t k = 0; k < p.size(); ++k) {
    const auto &u = p[k], &w = p[(k + 1) % p.size()];
    a += u.x() * w.y() - u.y() * w.x();
  }
  return a / 2;
}

bool insideOutline(const Outline& p, const Eigen::Vector2d& q) {
  bool in = false;
  for (size_t i = 0, j = p.size() - 1; i < p.size(); j = i++)
    if ((p[i].y() > q.y()) != (p[j].y() > q.y()) &&
        q.x() < (p[j].x() - p[i].x()) * (q.y() - p[i].y()) / (p[j].y() - p[i].y()) + p[i].x())
      in = !in;
  return in;
}

// The outline placed in a tilted plane of 3D space, so the triangulation must find the plane itself.
std::vector<Eigen::Vector3d> placed(const Outline& p) {
  const Eigen::Matrix3d r = (Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized())).toRotationMatrix();
  std::vector<Eigen::Vector3d> x;
  for (const auto& q : p) x.push_back(r * Eigen::Vector3d(q.x(), q.y(), 0) + Eigen::Vector3d(5, -3, 2));
  return x;
}

Eigen::Vector3d planeNormal() {
  return Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix() * Eigen::Vector3d::UnitZ();
}

// Every triangle faces the polygon's way with area, lies inside the outline, and their areas add up to the
// outline's: together they cover it once.
void expectCovers(const Outline& outline, const std::vector<int>& ids = {}) {
  const auto x = placed(outline);
  std::vector<int> v(outline.size());
  std::iota(v.begin(), v.end(), 0);
  if (!ids.empty()) v = ids;
  PolygonTriangulator t;
  const auto& tris = t.triangulate(x, v.data(), static_cast<int>(v.size()));
  EXPECT_EQ(t.droppedCorners(), 0);
  const Eigen::Vector3d n = planeNormal();
  double area = 0;
  for (const auto& tri : tris) {
    const Eigen::Vector3d a = x[v[tri[0]]], b = x[v[tri[1]]], c = x[v[tri[2]]];
    const Eigen::Vector3d w = (b - a).cross(c - a);
    EXPECT_GT(w.dot(n), 1e-9) << "a flipped or flat triangle " << tri[0] << " " << tri[1] << " " << tri[2];
    area += 0.5 * w.norm();
    const Eigen::Vector2d centroid = (outline[v[tri[0]]] + outline[v[tri[1]]] + outline[v[tri[2]]]) / 3.0;
    EXPECT_TRUE(insideOutline(outline, centroid)) << "a triangle outside the polygon";
  }
  EXPECT_NEAR(area, std::abs(signedArea(outline)), 1e-12 * std::abs(signedArea(outline)) + 1e-12);
}

TEST(PolygonTriangulation, AnLShapeIsCoveredOnce) {
  expectCovers(lShape());
  PolygonTriangulator t;
  const auto x = placed(lShape());
  const std::vector<int> v = {0, 1, 2, 3, 4, 5};
  EXPECT_EQ(t.triangulate(x, v.data(), 6).size(), 4u);
}

TEST(PolygonTriangulation, AStarIsCoveredOnce) {
  expectCovers(star());
}

TEST(PolygonTriangulation, ACombIsCoveredOnce) {
  // The fan from corner 0 of this comb has triangles outside it: only a real triangulation passes.
  expectCovers(comb());
}

TEST(PolygonTriangulation, AClockwisePolygonKeepsItsOrientation) {
  Outline l = lShape();
  std::reverse(l.begin(), l.end());
  // Clockwise in the plane: the triangles face the other way, as the polygon does.
  const auto x = placed(l);
  std::vector<int> v(l.size());
  std::iota(v.begin(), v.end(), 0);
  PolygonTriangulator t;
  double area = 0;
  for (const auto& tri : t.triangulate(x, v.data(), static_cast<int>(v.size()))) {
    const Eigen::Vector3d w = (x[tri[1]] - x[tri[0]]).cross(x[tri[2]] - x[tri[0]]);
    EXPECT_LT(w.dot(planeNormal()), -1e-9);
    area += 0.5 * w.norm();
  }
  EXPECT_NEAR(area, 3.0, 1e-12);
}

TEST(PolygonTriangulation, APolygonThatTouchesItselfIsCutIntoItsLoops) {
  // Two unit squares that meet at X = (1, 1), written as one outline that passes X twice.
  const Outline corners = {{0, 0}, {1, 0}, {1, 1}, {2, 1}, {2, 2}, {1, 2}, {1, 1}, {0, 1}};
  const std::vector<int> ids = {0, 1, 2, 3, 4, 5, 2, 7};
  const auto x = placed(corners);
  PolygonTriangulator t;
  const auto& tris = t.triangulate(x, ids.data(), 8);
  EXPECT_EQ(t.loops(), 2);
  EXPECT_EQ(t.droppedCorners(), 0);
  ASSERT_EQ(tris.size(), 4u);
  double area = 0;
  for (const auto& tri : tris) {
    const Eigen::Vector3d w = (x[ids[tri[1]]] - x[ids[tri[0]]]).cross(x[ids[tri[2]]] - x[ids[tri[0]]]);
    EXPECT_GT(w.dot(planeNormal()), 1e-9);
    area += 0.5 * w.norm();
  }
  EXPECT_NEAR(area, 2.0, 1e-12);
  ASSERT_EQ(t.loopCorners().size(), 2u);
  EXPECT_EQ(t.loopCorners()[0].size() + t.loopCorners()[1].size(), 8u); // X is in both loops, its second corner in none
}

TEST(PolygonTriangulation, ASpurIsLeftOut) {
  // a b a c: the loop b a has no area.
  const std::vector<Eigen::Vector3d> x = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  const std::vector<int> v = {0, 1, 0, 2};
  PolygonTriangulator t;
  EXPECT_TRUE(t.triangulate(x, v.data(), 4).empty());
  EXPECT_EQ(t.droppedCorners(), 4);
}

TEST(PolygonTriangulation, ANonPlanarQuadGetsTwoTrianglesFacingItsNormal) {
  const std::vector<Eigen::Vector3d> x = {{0, 0, 0}, {1, 0, 0.2}, {1, 1, 0}, {0, 1, 0.3}};
  const std::vector<int> v = {0, 1, 2, 3};
  PolygonTriangulator t;
  const auto& tris = t.triangulate(x, v.data(), 4);
  ASSERT_EQ(tris.size(), 2u);
  for (const auto& tri : tris) {
    const Eigen::Vector3d w = (x[tri[1]] - x[tri[0]]).cross(x[tri[2]] - x[tri[0]]);
    EXPECT_GT(w.z(), 0.5 * w.norm());
  }
}

TEST(PolygonTriangulation, ConvexPolygonsAreFannedFromTheirFirstCorner) {
  const std::vector<Eigen::Vector3d> x = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  const std::vector<int> v = {0, 1, 2, 3};
  PolygonTriangulator t;
  const auto& tris = t.triangulate(x, v.data(), 4);
  ASSERT_EQ(tris.size(), 2u);
  EXPECT_EQ(tris[0], (std::array<int, 3>{0, 1, 2}));
  EXPECT_EQ(tris[1], (std::array<int, 3>{0, 2, 3}));
}

TEST(PolygonTriangulation, AHugeConcavePolygonGetsItsTrianglesInLinearWork) {
  // A comb of many teeth is past kMaxEarClipCorners: it is fanned (m - 2 triangles), never clipped.
  Outline c = {{0, 0}, {1e4, 0}};
  for (int k = 2000; k > 0; --k) c.insert(c.end(), {{5.0 * k, 3}, {5.0 * k - 2, 3}, {5.0 * k - 2, 1}});
  const auto x = placed(c);
  std::vector<int> v(c.size());
  std::iota(v.begin(), v.end(), 0);
  PolygonTriangulator t;
  EXPECT_EQ(t.triangulate(x, v.data(), static_cast<int>(v.size())).size(), c.size() - 2);
}

std::string writeObj(const std::string& name, const std::string& text) {
  const fs::path dir = fs::path(SPIN_TEST_TMP_DIR) / "polygon_triangulation";
  fs::create_directories(dir);
  const std::string path = (dir / name).string();
  std::ofstream(path) << text;
  return path;
}

TEST(PolygonTriangulation, TheMeshCutsAConcaveFaceKeepingItsUVsAndMaterial) {
  // The comb as one face with texture coordinates equal to its positions and a material.
  const Outline c = comb();
  std::string text = "mtllib none.mtl\n";
  for (const auto& q : c) text += "v " + std::to_string(q.x()) + " " + std::to_string(q.y()) + " 0\n";
  for (const auto& q : c) text += "vt " + std::to_string(q.x() / 7) + " " + std::to_string(q.y() / 3) + "\n";
  text += "usemtl teeth\nf";
  for (size_t k = 1; k <= c.size(); ++k) text += " " + std::to_string(k) + "/" + std::to_string(k);
  text += "\n";
  ObjModel model;
  TriMesh mesh;
  const Status st = loadMesh(writeObj("comb.obj", text), model, mesh);
  ASSERT_TRUE(st.ok()) << st.message;
  ASSERT_EQ(mesh.nFaces(), static_cast<int>(c.size()) - 2);
  ASSERT_TRUE(mesh.hasUV);
  double area = 0;
  for (int f = 0; f < mesh.nFaces(); ++f) {
    EXPECT_EQ(mesh.faceToPolygon[f], 0);
    const Eigen::Vector3d a = mesh.V.row(mesh.F(f, 0)), b = mesh.V.row(mesh.F(f, 1)), d = mesh.V.row(mesh.F(f, 2));
    EXPECT_GT((b - a).cross(d - a).z(), 1e-9) << "face " << f;
    area += 0.5 * (b - a).cross(d - a).norm();
    for (int j = 0; j < 3; ++j) {
      const Eigen::Vector3d p = mesh.V.row(mesh.F(f, j));
      EXPECT_NEAR(mesh.cornerUV(f, 2 * j), p.x() / 7, 1e-6);
      EXPECT_NEAR(mesh.cornerUV(f, 2 * j + 1), p.y() / 3, 1e-6);
    }
  }
  EXPECT_NEAR(area, signedArea(c), 1e-9);
  ASSERT_EQ(model.polyMaterial.size(), 1u);
  EXPECT_EQ(model.materialNames[model.polyMaterial[0]], "teeth");
}

TEST(PolygonTriangulation, TheRepairSplitsAFaceThatTouchesItselfInsteadOfDroppingIt) {
  // The two squares meeting at a vertex, as one face: the mesh takes both loops (the vertex where they meet is
  // then non-manifold, which the repair splits); nothing is dropped.
  const std::string text = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 2 1 0\nv 2 2 0\nv 1 2 0\nv 0 1 0\nf 1 2 3 4 5 6 3 7\n";
  ObjModel model;
  ASSERT_TRUE(readObj(writeObj("pinch.obj", text), model).ok());
  ObjModel fixed;
  RepairReport report;
  ASSERT_TRUE(repairModel(model, RepairOptions{}, fixed, report).ok());
  EXPECT_EQ(report.droppedRepeatedFaces, 0);
  EXPECT_EQ(report.splitRepeatedFaces, 1);
  EXPECT_EQ(fixed.nPolygons(), 2);
  TriMesh mesh;
  ASSERT_TRUE(buildTriMeshReporting(fixed, mesh).ok());
  EXPECT_TRUE(mesh.solvable());
  double area = 0;
  for (int f = 0; f < mesh.nFaces(); ++f) {
    const Eigen::Vector3d a = mesh.V.row(mesh.F(f, 0)), b = mesh.V.row(mesh.F(f, 1)), d = mesh.V.row(mesh.F(f, 2));
    EXPECT_GT((b - a).cross(d - a).z(), 0);
    area += 0.5 * (b - a).cross(d - a).norm();
  }
  EXPECT_NEAR(area, 2.0, 1e-12);
  EXPECT_EQ(mesh.nComponents, 2);
}

} // namespace
} // namespace spin
