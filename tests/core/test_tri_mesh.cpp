// buildTriMesh: topology (edges, boundary loops, Euler characteristic, genus) and every refusal.

#include "spin/io/obj_io.h"
#include "spin/mesh/tri_mesh.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace spin {
namespace {

namespace fs = std::filesystem;

struct Arrays {
  Eigen::MatrixX3d V;
  Eigen::MatrixX3i F;
};

Arrays fromLists(const std::vector<Eigen::Vector3d>& v, const std::vector<Eigen::Vector3i>& f) {
  Arrays a;
  a.V.resize(static_cast<Eigen::Index>(v.size()), 3);
  a.F.resize(static_cast<Eigen::Index>(f.size()), 3);
  for (size_t i = 0; i < v.size(); ++i) a.V.row(i) = v[i].transpose();
  for (size_t i = 0; i < f.size(); ++i) a.F.row(i) = f[i].transpose();
  return a;
}

Arrays tetrahedron(Eigen::Vector3d offset = Eigen::Vector3d::Zero()) {
  return fromLists(
      {offset, offset + Eigen::Vector3d(1, 0, 0), offset + Eigen::Vector3d(0, 1, 0), offset + Eigen::Vector3d(0, 0, 1)},
      {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {2, 0, 3}});
}

Arrays icosahedron() {
  const double t = (1 + std::sqrt(5.0)) / 2;
  std::vector<Eigen::Vector3d> v = {{-1, t, 0},  {1, t, 0},  {-1, -t, 0}, {1, -t, 0}, {0, -1, t},  {0, 1, t},
                                    {0, -1, -t}, {0, 1, -t}, {t, 0, -1},  {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
  std::vector<Eigen::Vector3i> f = {{0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                                    {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
                                    {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  return fromLists(v, f);
}

// n x m quads split in two; the grid wraps around in u and/or v.
Arrays grid(int n, int m, bool wrapU, bool wrapV, bool torus) {
  const int nu = wrapU ? n : n + 1, nv = wrapV ? m : m + 1;
  std::vector<Eigen::Vector3d> v;
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const double u = static_cast<double>(i) / n, w = static_cast<double>(j) / m;
      if (torus) {
        const double a = 2 * M_PI * u, b = 2 * M_PI * w;
        v.emplace_back((2 + std::cos(b)) * std::cos(a), (2 + std::cos(b)) * std::sin(a), std::sin(b));
      } else if (wrapV) { // annulus: u is the radius, v the angle
        const double r = 1 + u, a = 2 * M_PI * w;
        v.emplace_back(r * std::cos(a), r * std::sin(a), 0);
      } else {
        v.emplace_back(u, w, 0);
      }
    }
  auto id = [&](int i, int j) { return (i % nu) * nv + (j % nv); };
  std::vector<Eigen::Vector3i> f;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) {
      const int a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
      f.emplace_back(a, b, c);
      f.emplace_back(a, c, d);
    }
  return fromLists(v, f);
}

Arrays join(const Arrays& a, const Arrays& b) {
  Arrays r;
  r.V.resize(a.V.rows() + b.V.rows(), 3);
  r.V << a.V, b.V;
  r.F.resize(a.F.rows() + b.F.rows(), 3);
  r.F << a.F, (b.F.array() + static_cast<int>(a.V.rows())).matrix();
  return r;
}

TriMesh build(const Arrays& a) {
  TriMesh m;
  const Status st = buildTriMesh(a.V, a.F, m);
  EXPECT_TRUE(st.ok()) << st.message;
  return m;
}

Status buildStatus(const Arrays& a) {
  TriMesh m;
  return buildTriMesh(a.V, a.F, m);
}

// The properties every built mesh must have, whatever its topology.
void expectConsistent(const TriMesh& m) {
  ASSERT_EQ(m.nComponents, 1);
  EXPECT_EQ(m.eulerCharacteristic, m.nVertices() - m.nEdges() + m.nFaces());
  EXPECT_EQ(2 * m.genus, 2 - m.nBoundaryLoops() - m.eulerCharacteristic);
  // Edges: i < j, strictly increasing, exactly the triangles' edges.
  std::set<std::pair<int, int>> fromFaces;
  std::multiset<std::pair<int, int>> directed;
  for (int f = 0; f < m.nFaces(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = m.F(f, k), b = m.F(f, (k + 1) % 3);
      fromFaces.insert({std::min(a, b), std::max(a, b)});
      directed.insert({a, b});
    }
  ASSERT_EQ(static_cast<size_t>(m.nEdges()), fromFaces.size());
  auto it = fromFaces.begin();
  for (int e = 0; e < m.nEdges(); ++e, ++it) {
    EXPECT_LT(m.edges(e, 0), m.edges(e, 1));
    EXPECT_EQ(std::make_pair(m.edges(e, 0), m.edges(e, 1)), *it);
  }
  // Boundary loops: every boundary vertex once; consecutive vertices are a boundary half-edge of a triangle,
  // traversed in the triangle's direction.
  std::vector<int> seen(m.nVertices(), 0);
  int nBoundary = 0;
  for (char b : m.isBoundaryVertex) nBoundary += b;
  int inLoops = 0;
  for (const std::vector<int>& loop : m.boundaryLoops) {
    ASSERT_GE(loop.size(), 3u);
    for (size_t i = 0; i < loop.size(); ++i) {
      const int a = loop[i], b = loop[(i + 1) % loop.size()];
      EXPECT_TRUE(m.isBoundaryVertex[a]);
      EXPECT_EQ(seen[a]++, 0);
      EXPECT_EQ(directed.count({a, b}), 1u) << a << "->" << b;
      EXPECT_EQ(directed.count({b, a}), 0u) << "boundary edge " << a << "-" << b << " has one triangle";
      ++inLoops;
    }
  }
  EXPECT_EQ(inLoops, nBoundary);
}

double signedArea(const TriMesh& m, const std::vector<int>& loop) {
  double s = 0;
  for (size_t i = 0; i < loop.size(); ++i) {
    const auto p = m.V.row(loop[i]), q = m.V.row(loop[(i + 1) % loop.size()]);
    s += p.x() * q.y() - q.x() * p.y();
  }
  return s / 2;
}

TEST(TriMeshTopology, Tetrahedron) {
  const TriMesh m = build(tetrahedron());
  expectConsistent(m);
  EXPECT_EQ(m.nVertices(), 4);
  EXPECT_EQ(m.nEdges(), 6);
  EXPECT_EQ(m.nFaces(), 4);
  EXPECT_EQ(m.eulerCharacteristic, 2);
  EXPECT_EQ(m.genus, 0);
  EXPECT_TRUE(m.closed());
  EXPECT_EQ(std::count(m.isBoundaryVertex.begin(), m.isBoundaryVertex.end(), 1), 0);
  EXPECT_FALSE(m.hasUV);
  EXPECT_EQ(m.cornerUV.size(), 0);
  EXPECT_EQ(m.vertexToObj, (std::vector<int>{0, 1, 2, 3}));
  EXPECT_EQ(m.faceToPolygon, (std::vector<int>{0, 1, 2, 3}));
}

TEST(TriMeshTopology, Icosahedron) {
  const TriMesh m = build(icosahedron());
  expectConsistent(m);
  EXPECT_EQ(m.nVertices(), 12);
  EXPECT_EQ(m.nEdges(), 30);
  EXPECT_EQ(m.nFaces(), 20);
  EXPECT_EQ(m.genus, 0);
  EXPECT_TRUE(m.closed());
}

TEST(TriMeshTopology, CubeOfQuadsFromObj) {
  const fs::path dir = fs::path(SPIN_TEST_TMP_DIR) / "tri_mesh";
  fs::create_directories(dir);
  const std::string path = (dir / "cube.obj").string();
  std::ofstream(path) << "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
                         "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n";
  ObjModel model;
  TriMesh m;
  const Status st = loadMesh(path, model, m);
  ASSERT_TRUE(st.ok()) << st.message;
  expectConsistent(m);
  EXPECT_EQ(m.nFaces(), 12);
  EXPECT_EQ(m.nEdges(), 18);
  EXPECT_EQ(m.genus, 0);
  EXPECT_TRUE(m.closed());
  // Outward orientation is kept: the signed volume is positive.
  double vol = 0;
  for (int f = 0; f < m.nFaces(); ++f) vol += m.V.row(m.F(f, 0)).dot(m.V.row(m.F(f, 1)).cross(m.V.row(m.F(f, 2)))) / 6;
  EXPECT_NEAR(vol, 1.0, 1e-12);
}

TEST(TriMeshTopology, TorusHasGenusOne) {
  const TriMesh m = build(grid(12, 8, true, true, true));
  expectConsistent(m);
  EXPECT_EQ(m.nVertices(), 96);
  EXPECT_EQ(m.nFaces(), 192);
  EXPECT_EQ(m.eulerCharacteristic, 0);
  EXPECT_EQ(m.genus, 1);
  EXPECT_TRUE(m.closed());
}

TEST(TriMeshTopology, OpenGridIsADiskWithOneLoop) {
  const int n = 5, k = 3;
  const TriMesh m = build(grid(n, k, false, false, false));
  expectConsistent(m);
  ASSERT_EQ(m.nBoundaryLoops(), 1);
  EXPECT_EQ(static_cast<int>(m.boundaryLoops[0].size()), 2 * (n + k));
  EXPECT_EQ(std::count(m.isBoundaryVertex.begin(), m.isBoundaryVertex.end(), 1), 2 * (n + k));
  EXPECT_EQ(m.eulerCharacteristic, 1);
  EXPECT_EQ(m.genus, 0);
  // Triangles face +z, so the outer loop runs counter-clockwise and encloses the whole grid.
  EXPECT_NEAR(signedArea(m, m.boundaryLoops[0]), 1.0, 1e-12);
}

TEST(TriMeshTopology, AnnulusHasTwoLoops) {
  const int sectors = 16;
  const TriMesh m = build(grid(2, sectors, false, true, false));
  expectConsistent(m);
  ASSERT_EQ(m.nBoundaryLoops(), 2);
  EXPECT_EQ(m.boundaryLoops[0].size(), static_cast<size_t>(sectors));
  EXPECT_EQ(m.boundaryLoops[1].size(), static_cast<size_t>(sectors));
  EXPECT_EQ(m.eulerCharacteristic, 0);
  EXPECT_EQ(m.genus, 0);
  // One loop counter-clockwise (outer), the other clockwise (the hole).
  const double a0 = signedArea(m, m.boundaryLoops[0]), a1 = signedArea(m, m.boundaryLoops[1]);
  EXPECT_LT(std::min(a0, a1), 0);
  EXPECT_GT(std::max(a0, a1), 0);
  EXPECT_GT(std::abs(std::max(a0, a1)), std::abs(std::min(a0, a1)));
}

TEST(TriMeshTopology, LargeTorusIsFine) {
  const TriMesh m = build(grid(300, 200, true, true, true)); // 120k triangles
  EXPECT_EQ(m.nFaces(), 120000);
  EXPECT_EQ(m.nEdges(), 180000);
  EXPECT_EQ(m.genus, 1);
}

TEST(TriMeshTopology, ThinButValidTriangleIsAccepted) {
  EXPECT_TRUE(buildStatus(fromLists({{0, 0, 0}, {1, 0, 0}, {0.5, 1e-5, 0}}, {{0, 1, 2}})).ok());
}

TEST(TriMeshTopology, UnusedVertexIsIgnoredEvenIfNotFinite) {
  Arrays a = tetrahedron();
  Arrays b;
  b.V.resize(5, 3);
  b.V << a.V.row(0), a.V.row(1), std::numeric_limits<double>::quiet_NaN(), 0, 0, a.V.row(2), a.V.row(3);
  b.F = a.F;
  for (int f = 0; f < 4; ++f)
    for (int k = 0; k < 3; ++k)
      if (b.F(f, k) >= 2) ++b.F(f, k);
  const TriMesh m = build(b);
  EXPECT_EQ(m.nVertices(), 4);
  EXPECT_EQ(m.objToVertex, (std::vector<int>{0, 1, -1, 2, 3}));
  EXPECT_EQ(m.vertexToObj, (std::vector<int>{0, 1, 3, 4}));
  EXPECT_EQ(m.F, a.F);
}

// === Refusals from arrays ("face N" / "vertex N", 1-based)

void expectRefused(const Arrays& a, const std::vector<std::string>& expect) {
  const Status st = buildStatus(a);
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.code, StatusCode::InvalidInput);
  for (const std::string& e : expect) EXPECT_NE(st.message.find(e), std::string::npos) << st.message;
}

TEST(TriMeshRefuses, NoFaces) {
  expectRefused(fromLists({{0, 0, 0}}, {}), {"no faces"});
}

TEST(TriMeshRefuses, IndexOutOfRange) {
  Arrays a = tetrahedron();
  a.F(2, 1) = 7;
  expectRefused(a, {"face 3", "vertex 8", "4 vertices"});
}

TEST(TriMeshRefuses, NonFiniteCoordinate) {
  Arrays a = tetrahedron();
  a.V(1, 2) = std::numeric_limits<double>::infinity();
  expectRefused(a, {"vertex 2", "non-finite"});
}

TEST(TriMeshRefuses, RepeatedVertex) {
  Arrays a = tetrahedron();
  a.F(3, 2) = a.F(3, 0);
  expectRefused(a, {"face 4", "repeats vertex 3"});
}

TEST(TriMeshRefuses, ZeroAreaFace) {
  expectRefused(fromLists({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}}, {{0, 1, 2}}), {"face 1", "zero-area (degenerate)"});
  expectRefused(fromLists({{0, 0, 0}, {1, 0, 0}, {0.5, 1e-13, 0}}, {{0, 1, 2}}), {"zero-area (degenerate)"});
  expectRefused(fromLists({{0, 0, 0}, {0, 0, 0}, {0, 0, 0}}, {{0, 1, 2}}), {"zero-area (degenerate)"});
}

TEST(TriMeshRefuses, NonManifoldEdge) {
  // Three triangles on the edge 1-2.
  expectRefused(fromLists({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}}, {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}}),
                {"non-manifold edge", "vertices 1 and 2", "3 faces", "faces 1, 2, 3"});
}

TEST(TriMeshRefuses, NonManifoldVertexTwoConesTouching) {
  // Two tetrahedra sharing only vertex 1 (the apex of both cones).
  Arrays a = tetrahedron();
  Arrays b = tetrahedron(Eigen::Vector3d(0, 0, 0));
  b.V.row(1) = Eigen::RowVector3d(-1, 0, 0);
  b.V.row(2) = Eigen::RowVector3d(0, -1, 0);
  b.V.row(3) = Eigen::RowVector3d(0, 0, -1);
  Arrays j = join(a, b);
  for (int f = 4; f < 8; ++f)
    for (int k = 0; k < 3; ++k)
      if (j.F(f, k) == 4) j.F(f, k) = 0;
  // Vertex 5 is now unused; the second tetra is mirrored, so flip its faces to stay outward.
  for (int f = 4; f < 8; ++f) std::swap(j.F(f, 1), j.F(f, 2));
  expectRefused(j, {"non-manifold vertex 1", "2 separate fans"});
}

TEST(TriMeshRefuses, NonManifoldVertexBowtie) {
  expectRefused(fromLists({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {-1, 0, 0}, {0, -1, 0}}, {{0, 1, 2}, {0, 3, 4}}),
                {"non-manifold vertex 1"});
}

TEST(TriMeshRefuses, InconsistentOrientation) {
  Arrays a = tetrahedron();
  std::swap(a.F(2, 0), a.F(2, 1)); // flip face 3
  expectRefused(a, {"inconsistent orientation", "face 3"});
}

TEST(TriMeshRefuses, SeveralComponents) {
  const Arrays two = join(tetrahedron(), tetrahedron(Eigen::Vector3d(5, 0, 0)));
  const Status st = buildStatus(two);
  EXPECT_EQ(st.code, StatusCode::InvalidInput);
  EXPECT_EQ(st.message, "the mesh has 2 connected components (sizes 4, 4 faces); SpinPaint solves one connected "
                        "surface: split the file or remove the extra parts");
  expectRefused(join(tetrahedron(), icosahedron()), {"2 connected components", "sizes 20, 4 faces"});
}

// === Refusals from OBJ files name the file and the line

std::string objPath(const std::string& text) {
  const fs::path dir = fs::path(SPIN_TEST_TMP_DIR) / "tri_mesh";
  fs::create_directories(dir);
  const std::string path =
      (dir / (std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + ".obj")).string();
  std::ofstream(path) << text;
  return path;
}

void expectObjRefused(const std::string& text, const std::vector<std::string>& expect) {
  const std::string path = objPath(text);
  ObjModel model;
  TriMesh mesh;
  const Status st = loadMesh(path, model, mesh);
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.code, StatusCode::InvalidInput);
  EXPECT_EQ(st.message.rfind(path, 0), 0u) << st.message;
  for (const std::string& e : expect) EXPECT_NE(st.message.find(e), std::string::npos) << st.message;
}

const char* kTetraV = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n"; // lines 1-4

TEST(TriMeshObjRefuses, NonFiniteNamesTheVertexLine) {
  expectObjRefused("v 0 0 0\nv 1 0 0\n# x\nv 0 -inf 0\nf 1 2 3\n", {":4:", "vertex 3", "non-finite"});
}

TEST(TriMeshObjRefuses, ZeroAreaNamesTheFaceLine) {
  expectObjRefused(std::string(kTetraV) + "v 2 0 0\nf 1 3 2\nf 1 2 4\nf 2 3 4\nf 3 1 4\nf 1 2 5\n",
                   {":10:", "zero-area (degenerate) face", "1, 2, 5"});
}

TEST(TriMeshObjRefuses, AQuadWhoseCornersAreCollinear) {
  expectObjRefused("v 0 0 0\nv 1 0 0\nv 2 0 0\nv 3 0 0\nf 1 2 3 4\n", {":5:", "zero-area (degenerate)"});
}

TEST(TriMeshObj, AQuadWithACornerOnAnEdgeIsCutWhereItHasArea) {
  // Corners 1, 2, 3 are collinear: the fan from corner 1 would make a triangle of no area; the triangulation
  // cuts off the corner at 1 instead, so both triangles have area and the quad is accepted.
  const std::string path = objPath("v 0 0 0\nv 1 0 0\nv 2 0 0\nv 0 1 0\nf 1 2 3 4\n");
  ObjModel model;
  TriMesh mesh;
  ASSERT_TRUE(loadMesh(path, model, mesh).ok());
  ASSERT_EQ(mesh.nFaces(), 2);
  double area = 0;
  for (int f = 0; f < 2; ++f) {
    const Eigen::Vector3d a = mesh.V.row(mesh.F(f, 0)), b = mesh.V.row(mesh.F(f, 1)), c = mesh.V.row(mesh.F(f, 2));
    const Eigen::Vector3d n = (b - a).cross(c - a);
    EXPECT_GT(n.z(), 1e-3) << "triangle " << f << " is flat or flipped";
    area += 0.5 * n.norm();
  }
  EXPECT_NEAR(area, 1.0, 1e-12);
}

TEST(TriMeshObjRefuses, RepeatedVertexInAPolygon) {
  expectObjRefused(std::string(kTetraV) + "f 1 2 1 3\n", {":5:", "repeats vertex 1"});
}

TEST(TriMeshObjRefuses, NonManifoldEdgeNamesTheLines) {
  expectObjRefused("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 -1 0\nv 0 0 1\nf 1 2 3\nf 2 1 4\n\nf 1 2 5\n",
                   {"non-manifold edge", "vertices 1 and 2", "lines 6, 7, 9"});
}

TEST(TriMeshObjRefuses, InconsistentOrientationNamesTwoLines) {
  expectObjRefused(std::string(kTetraV) + "f 1 3 2\nf 1 2 4\nf 3 2 4\nf 3 1 4\n",
                   {"inconsistent orientation", "line 7", "line 5"});
}

TEST(TriMeshObjRefuses, NonManifoldVertexNamesTheVertexLine) {
  expectObjRefused("v 0 0 0\nv 1 0 0\nv 0 1 0\nv -1 0 0\nv 0 -1 0\nf 1 2 3\nf 1 4 5\n",
                   {":1:", "non-manifold vertex 1", "line 6", "line 7"});
}

TEST(TriMeshObjRefuses, TwoComponents) {
  expectObjRefused(std::string(kTetraV) + "v 5 0 0\nv 6 0 0\nv 5 1 0\nf 1 3 2\nf 1 2 4\nf 2 3 4\nf 3 1 4\nf 5 6 7\n",
                   {"2 connected components", "sizes 4, 1 faces"});
}

} // namespace
} // namespace spin
