// readObj / writeObj: index forms, polygons, materials, file order, round trip, errors with line numbers.

#include "spin/obj_io.h"
#include "spin/tri_mesh.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

namespace spin {
namespace {

namespace fs = std::filesystem;

// A fresh folder per test (tests may run in parallel processes).
fs::path testDir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path dir =
      fs::path(SPIN_TEST_TMP_DIR) / "obj_io" / (std::string(info->test_suite_name()) + "." + info->name());
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string writeFile(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary) << text;
  return path.string();
}

std::string readText(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string g17(double x) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

bool sameBits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

std::vector<int> corners(const ObjModel& m, int p) {
  return std::vector<int>(m.cornerV.begin() + m.polyStart[p], m.cornerV.begin() + m.polyStart[p + 1]);
}

std::string materialOf(const ObjModel& m, int p) {
  return m.polyMaterial[p] < 0 ? std::string("<none>") : m.materialNames[m.polyMaterial[p]];
}

// Unit cube as 6 outward (counter-clockwise seen from outside) quads.
const char* kCubeV = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n";
const char* kCubeF = "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n";

TEST(ObjRead, EveryIndexForm) {
  const fs::path dir = testDir();
  const std::string path = writeFile(dir / "forms.obj", "v 0 0 0\n"
                                                        "v 1 0 0\n"
                                                        "v 0 1 0\n"
                                                        "v 0 0 1\n"
                                                        "vt 0 0\n"
                                                        "vt 1 0\n"
                                                        "vt 0 1\n"
                                                        "vn 0 0 1\n"
                                                        "vn 0 0 -1\n"
                                                        "vn 1 0 0\n"
                                                        "f 1 2 3\n"
                                                        "f 1/1 3/3 4/2\n"
                                                        "f 1//2 4//2 2//2\n"
                                                        "f 2/1/3 4/2/3 3/3/3\n");
  ObjModel m;
  const Status st = readObj(path, m);
  ASSERT_TRUE(st.ok()) << st.message;
  EXPECT_EQ(m.sourcePath, path);
  ASSERT_EQ(m.positions.size(), 4u);
  EXPECT_EQ(m.texcoords.size(), 3u);
  ASSERT_EQ(m.normals.size(), 3u);
  EXPECT_EQ(m.normals[2], Eigen::Vector3d(1, 0, 0));
  EXPECT_EQ(m.texcoords[1], Eigen::Vector2d(1, 0));
  EXPECT_EQ(m.positionLine, (std::vector<int>{1, 2, 3, 4}));
  ASSERT_EQ(m.nPolygons(), 4);
  EXPECT_EQ(m.polyStart, (std::vector<int>{0, 3, 6, 9, 12}));
  EXPECT_EQ(m.polyLine, (std::vector<int>{11, 12, 13, 14}));
  EXPECT_EQ(m.cornerV, (std::vector<int>{0, 1, 2, 0, 2, 3, 0, 3, 1, 1, 3, 2}));
  EXPECT_EQ(m.cornerVT, (std::vector<int>{-1, -1, -1, 0, 2, 1, -1, -1, -1, 0, 1, 2}));
  EXPECT_EQ(m.cornerVN, (std::vector<int>{-1, -1, -1, -1, -1, -1, 1, 1, 1, 2, 2, 2}));
  EXPECT_EQ(m.polyMaterial, (std::vector<int>{-1, -1, -1, -1}));
  EXPECT_FALSE(m.hasTexcoords());
  EXPECT_TRUE(m.warnings.empty());
}

TEST(ObjRead, NegativeIndicesAreRelativeToTheLine) {
  const fs::path dir = testDir();
  const std::string path = writeFile(dir / "neg.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n"
                                                      "vt 0 0\nvt 1 0\nvt 0 1\n"
                                                      "f -3/-3 -2/-2 -1/-1\n"
                                                      "v 0 0 1\n"
                                                      "vn 1 0 0\n"
                                                      "f -4//-1 -1//-1 -3//-1\n");
  ObjModel m;
  const Status st = readObj(path, m);
  ASSERT_TRUE(st.ok()) << st.message;
  ASSERT_EQ(m.nPolygons(), 2);
  EXPECT_EQ(corners(m, 0), (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(corners(m, 1), (std::vector<int>{0, 3, 1}));
  EXPECT_EQ(m.cornerVT, (std::vector<int>{0, 1, 2, -1, -1, -1}));
  EXPECT_EQ(m.cornerVN, (std::vector<int>{-1, -1, -1, 0, 0, 0}));
}

TEST(ObjRead, QuadAndPentagonStayPolygonsAndAreFanTriangulated) {
  const fs::path dir = testDir();
  // Quad 1 2 3 4 and pentagon 2 5 6 7 3 sharing the edge 2-3, both counter-clockwise in the xy plane.
  const std::string path = writeFile(dir / "poly.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
                                                       "v 2 0 0\nv 2.5 0.5 0\nv 2 1 0\n"
                                                       "f 1 2 3 4\n"
                                                       "f 2 5 6 7 3\n");
  ObjModel m;
  TriMesh mesh;
  const Status st = loadMesh(path, m, mesh);
  ASSERT_TRUE(st.ok()) << st.message;
  EXPECT_EQ(m.nPolygons(), 2);
  EXPECT_EQ(m.polyStart, (std::vector<int>{0, 4, 9}));
  EXPECT_EQ(corners(m, 1), (std::vector<int>{1, 4, 5, 6, 2}));
  ASSERT_EQ(mesh.nFaces(), 5);
  EXPECT_EQ(mesh.faceToPolygon, (std::vector<int>{0, 0, 1, 1, 1}));
  const int expected[5][3] = {{0, 1, 2}, {0, 2, 3}, {1, 4, 5}, {1, 5, 6}, {1, 6, 2}};
  for (int f = 0; f < 5; ++f)
    for (int k = 0; k < 3; ++k) EXPECT_EQ(mesh.F(f, k), expected[f][k]) << "face " << f;
  EXPECT_EQ(mesh.nBoundaryLoops(), 1);
  EXPECT_EQ(mesh.genus, 0);
}

TEST(ObjRead, MaterialsAndTexturesResolveFromTheMtlFolder) {
  const fs::path dir = testDir();
  writeFile(dir / "mats" / "m.mtl", "newmtl red\nKd 1 0 0\nmap_Kd red.png\n\nnewmtl blue\nKd 0 0 1\n");
  writeFile(dir / "mats" / "red.png", "not really a png");
  const std::string path = writeFile(dir / "mesh.obj", "mtllib mats/m.mtl\n"
                                                       "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\n"
                                                       "usemtl red\n"
                                                       "f 1 2 3\n"
                                                       "usemtl blue\n"
                                                       "f 2 4 3\n");
  ObjModel m;
  const Status st = readObj(path, m);
  ASSERT_TRUE(st.ok()) << st.message;
  EXPECT_TRUE(m.warnings.empty()) << m.warnings.front();
  EXPECT_EQ(m.mtllibs, (std::vector<std::string>{"mats/m.mtl"}));
  ASSERT_EQ(m.nPolygons(), 2);
  EXPECT_EQ(materialOf(m, 0), "red");
  EXPECT_EQ(materialOf(m, 1), "blue");
  ASSERT_EQ(m.diffuseTextures.size(), m.materialNames.size());
  const std::string& tex = m.diffuseTextures[m.polyMaterial[0]];
  ASSERT_FALSE(tex.empty());
  EXPECT_TRUE(fs::equivalent(tex, dir / "mats" / "red.png")) << tex;
  EXPECT_EQ(m.diffuseTextures[m.polyMaterial[1]], "");
}

TEST(ObjRead, MissingLibraryTextureAndMaterialAreWarnings) {
  const fs::path dir = testDir();
  writeFile(dir / "present.mtl", "newmtl red\nmap_Kd nothere.png\n");
  const std::string path = writeFile(dir / "mesh.obj", "mtllib missing.mtl\n"
                                                       "mtllib present.mtl\n"
                                                       "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\n"
                                                       "usemtl ghost\n"
                                                       "f 1 2 3\n"
                                                       "usemtl red\n"
                                                       "f 2 4 3\n");
  ObjModel m;
  const Status st = readObj(path, m);
  ASSERT_TRUE(st.ok()) << st.message;
  std::string all;
  for (const std::string& w : m.warnings) all += w + "\n";
  EXPECT_NE(all.find("missing.mtl"), std::string::npos) << all;
  EXPECT_NE(all.find("mesh.obj:1:"), std::string::npos) << all;
  EXPECT_NE(all.find("nothere.png"), std::string::npos) << all;
  EXPECT_NE(all.find("ghost"), std::string::npos) << all;
  EXPECT_EQ(m.mtllibs, (std::vector<std::string>{"missing.mtl", "present.mtl"}));
  ASSERT_EQ(m.nPolygons(), 2);
  EXPECT_EQ(materialOf(m, 0), "ghost"); // kept so that writing keeps the name
  EXPECT_EQ(materialOf(m, 1), "red");
  EXPECT_EQ(m.diffuseTextures[m.polyMaterial[1]], "");
}

TEST(ObjRead, GroupsObjectsAndMaterialsKeepFileOrder) {
  const fs::path dir = testDir();
  writeFile(dir / "m.mtl", "newmtl a\nKd 1 0 0\nnewmtl b\nKd 0 1 0\n");
  const std::string text = "mtllib m.mtl\n"              // 1
                           "v 0 0 0\nv 1 0 0\nv 1 1 0\n" // 2-4
                           "v 0 1 0\nv 0 0 1\nv 1 0 1\n" // 5-7
                           "o first\n"                   // 8
                           "usemtl a\n"                  // 9
                           "f 1 2 3\n"                   // 10
                           "usemtl b\n"                  // 11
                           "f 2 3 4 5\n"                 // 12
                           "g g1\n"                      // 13
                           "f 3 4 5\n"                   // 14
                           "usemtl a\n"                  // 15
                           "f 4 5 6 1 2\n"               // 16
                           "o second\n"                  // 17
                           "f 5 6 1\n"                   // 18
                           "usemtl b\n"                  // 19
                           "g g2\n"                      // 20
                           "# a comment\n"               // 21
                           "f 6 1 2\n"                   // 22
                           "usemtl a\n"                  // 23
                           "f 1 3 5 6\n"                 // 24
                           "g g1\n"                      // 25
                           "f 2 4 6\n";                  // 26
  const std::string path = writeFile(dir / "groups.obj", text);
  ObjModel m;
  const Status st = readObj(path, m);
  ASSERT_TRUE(st.ok()) << st.message;
  ASSERT_EQ(m.nPolygons(), 8);
  EXPECT_EQ(m.polyLine, (std::vector<int>{10, 12, 14, 16, 18, 22, 24, 26}));
  const std::vector<std::vector<int>> expected = {{0, 1, 2}, {1, 2, 3, 4}, {2, 3, 4},    {3, 4, 5, 0, 1},
                                                  {4, 5, 0}, {5, 0, 1},    {0, 2, 4, 5}, {1, 3, 5}};
  for (int p = 0; p < 8; ++p) EXPECT_EQ(corners(m, p), expected[p]) << "polygon " << p;
  const std::vector<std::string> mats = {"a", "b", "b", "a", "a", "b", "a", "a"};
  for (int p = 0; p < 8; ++p) EXPECT_EQ(materialOf(m, p), mats[p]) << "polygon " << p;
  EXPECT_TRUE(m.warnings.empty());
}

TEST(ObjRead, SeamWeldsPositionsAndKeepsUVsPerCorner) {
  const fs::path dir = testDir();
  // Two triangles share vertices 2 and 3; the second one uses other texture coordinates for them (a seam).
  const std::string path = writeFile(dir / "seam.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\n"
                                                       "vt 0 0\nvt 0.5 0\nvt 0 0.5\n"
                                                       "vt 0.6 0.5\nvt 0.6 1\nvt 1 1\n"
                                                       "f 1/1 2/2 3/3\n"
                                                       "f 3/4 2/5 4/6\n");
  ObjModel m;
  TriMesh mesh;
  const Status st = loadMesh(path, m, mesh);
  ASSERT_TRUE(st.ok()) << st.message;
  EXPECT_TRUE(m.hasTexcoords());
  EXPECT_EQ(mesh.nVertices(), 4); // welded by `v`
  EXPECT_EQ(mesh.nEdges(), 5);    // the seam edge is one edge
  ASSERT_TRUE(mesh.hasUV);
  ASSERT_EQ(mesh.cornerUV.rows(), 2);
  ASSERT_EQ(mesh.cornerUV.cols(), 6);
  // Vertex 3 (index 2) has uv (0, 0.5) in the first triangle and (0.6, 0.5) in the second.
  EXPECT_EQ(mesh.F(0, 2), 2);
  EXPECT_EQ(mesh.F(1, 0), 2);
  EXPECT_EQ(mesh.cornerUV(0, 4), 0.0);
  EXPECT_EQ(mesh.cornerUV(0, 5), 0.5);
  EXPECT_EQ(mesh.cornerUV(1, 0), 0.6);
  EXPECT_EQ(mesh.cornerUV(1, 1), 0.5);
  EXPECT_EQ(mesh.cornerUV(1, 4), 1.0);
}

TEST(ObjRead, PolygonWithMoreThan255Corners) {
  const fs::path dir = testDir();
  const int n = 300;
  std::string text;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * M_PI * i / n;
    text += "v " + g17(std::cos(a)) + " " + g17(std::sin(a)) + " 0\n";
  }
  text += "f";
  for (int i = 1; i <= n; ++i) text += " " + std::to_string(i);
  text += "\n";
  ObjModel m;
  TriMesh mesh;
  const Status st = loadMesh(writeFile(dir / "big.obj", text), m, mesh);
  ASSERT_TRUE(st.ok()) << st.message;
  ASSERT_EQ(m.nPolygons(), 1);
  EXPECT_EQ(m.polyStart[1], n);
  for (int i = 0; i < n; ++i) EXPECT_EQ(m.cornerV[i], i);
  EXPECT_EQ(mesh.nFaces(), n - 2);
  ASSERT_EQ(mesh.nBoundaryLoops(), 1);
  EXPECT_EQ(static_cast<int>(mesh.boundaryLoops[0].size()), n);
}

TEST(ObjRead, LineNumbersWithCrLfAndCrEndings) {
  const fs::path dir = testDir();
  const std::string path =
      writeFile(dir / "crlf.obj", "v 0 0 0\r\nv 1 0 0\rv 0 1 0\n\r\n  f 1 2 3\r\n\tv 0 0 1\r\nf 1 2 9\r\n");
  ObjModel m;
  const Status st = readObj(path, m);
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.code, StatusCode::InvalidInput);
  EXPECT_NE(st.message.find("crlf.obj:7:"), std::string::npos) << st.message;

  const std::string good = writeFile(dir / "crlf2.obj", "v 0 0 0\r\nv 1 0 0\rv 0 1 0\n\r\n  f 1 2 3\r\n\tv 0 0 1");
  const Status st2 = readObj(good, m);
  ASSERT_TRUE(st2.ok()) << st2.message;
  EXPECT_EQ(m.positionLine, (std::vector<int>{1, 2, 3, 6}));
  EXPECT_EQ(m.polyLine, (std::vector<int>{5}));
}

TEST(ObjRead, CoordinatesAreParsedExactly) {
  const fs::path dir = testDir();
  const std::vector<double> xs = {0.1 + 0.2, 1.0 / 3.0, -0.0, 1e-300, 12345.678901234567, std::nextafter(1.0, 2.0),
                                  5e-324,    -2.5e17,   0.7};
  std::string text;
  for (size_t i = 0; i + 2 < xs.size(); i += 3)
    text += "v " + g17(xs[i]) + " " + g17(xs[i + 1]) + " " + g17(xs[i + 2]) + "\n";
  text += "vt " + g17(0.1 + 0.7) + " +" + g17(1.0 / 7.0) + "\nf 1/1 2/1 3/1\n";
  ObjModel m;
  const Status st = readObj(writeFile(dir / "exact.obj", text), m);
  ASSERT_TRUE(st.ok()) << st.message;
  ASSERT_EQ(m.positions.size(), 3u);
  for (size_t i = 0; i < xs.size(); ++i) EXPECT_TRUE(sameBits(m.positions[i / 3][i % 3], xs[i])) << i;
  EXPECT_TRUE(sameBits(m.texcoords[0].x(), 0.1 + 0.7));
  EXPECT_TRUE(sameBits(m.texcoords[0].y(), 1.0 / 7.0));
}

// A cube with per-corner UVs (seams), two materials and awkward coordinates.
struct CubeFile {
  std::string path;
  std::vector<Eigen::Vector3d> x;
};

CubeFile writeCube(const fs::path& dir, const std::string& name) {
  const double lo[3] = {-1.0 / 3.0, -0.0, 1e-300}, hi[3] = {0.1 + 0.2, 2.0 / 3.0, 12345.678901234567};
  CubeFile c;
  c.path = (dir / name).string();
  std::string text = "# cube\nmtllib cube.mtl\n";
  for (int i = 0; i < 8; ++i) {
    const int b[3] = {(i == 1 || i == 2 || i == 5 || i == 6), (i == 2 || i == 3 || i == 6 || i == 7), i >= 4};
    Eigen::Vector3d p;
    for (int k = 0; k < 3; ++k) p[k] = b[k] ? hi[k] : lo[k];
    c.x.push_back(p);
    text += "v " + g17(p.x()) + " " + g17(p.y()) + " " + g17(p.z()) + "\n";
  }
  for (int i = 0; i < 24; ++i) text += "vt " + g17(i / 24.0) + " " + g17(1.0 - i / 23.0) + "\n";
  const int quads[6][4] = {{1, 4, 3, 2}, {5, 6, 7, 8}, {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 4, 8, 7}, {4, 1, 5, 8}};
  for (int f = 0; f < 6; ++f) {
    if (f == 0) text += "usemtl red\n";
    if (f == 3) text += "usemtl blue\n";
    text += "f";
    for (int k = 0; k < 4; ++k) text += " " + std::to_string(quads[f][k]) + "/" + std::to_string(4 * f + k + 1);
    text += "\n";
  }
  writeFile(dir / "cube.mtl", "newmtl red\nmap_Kd red.png\nnewmtl blue\n");
  writeFile(dir / "red.png", "png");
  writeFile(c.path, text);
  return c;
}

TEST(ObjWrite, RoundTripKeepsOrderPositionsUVsFacesAndMaterials) {
  const fs::path dir = testDir();
  const CubeFile cube = writeCube(dir, "cube.obj");
  ObjModel a;
  Status st = readObj(cube.path, a);
  ASSERT_TRUE(st.ok()) << st.message;
  ASSERT_TRUE(a.hasTexcoords());
  for (int i = 0; i < 8; ++i)
    for (int k = 0; k < 3; ++k) ASSERT_TRUE(sameBits(a.positions[i][k], cube.x[i][k])) << i << " " << k;

  const std::string out = (dir / "out.obj").string();
  st = writeObj(out, a, a.positions);
  ASSERT_TRUE(st.ok()) << st.message;
  ObjModel b;
  st = readObj(out, b);
  ASSERT_TRUE(st.ok()) << st.message;
  EXPECT_TRUE(b.warnings.empty());
  ASSERT_EQ(b.positions.size(), a.positions.size());
  for (size_t i = 0; i < a.positions.size(); ++i)
    for (int k = 0; k < 3; ++k) EXPECT_TRUE(sameBits(a.positions[i][k], b.positions[i][k])) << i << " " << k;
  ASSERT_EQ(b.texcoords.size(), a.texcoords.size());
  for (size_t i = 0; i < a.texcoords.size(); ++i)
    for (int k = 0; k < 2; ++k) EXPECT_TRUE(sameBits(a.texcoords[i][k], b.texcoords[i][k])) << i;
  EXPECT_EQ(b.polyStart, a.polyStart);
  EXPECT_EQ(b.cornerV, a.cornerV);
  EXPECT_EQ(b.cornerVT, a.cornerVT);
  EXPECT_EQ(b.cornerVN, b.cornerV); // one normal per `v`
  ASSERT_EQ(b.nPolygons(), a.nPolygons());
  for (int p = 0; p < a.nPolygons(); ++p) EXPECT_EQ(materialOf(b, p), materialOf(a, p));
  EXPECT_EQ(materialOf(b, 0), "red");
  EXPECT_EQ(materialOf(b, 5), "blue");
  ASSERT_EQ(b.normals.size(), b.positions.size());
  for (const Eigen::Vector3d& n : b.normals) EXPECT_NEAR(n.norm(), 1.0, 1e-7);

  // Writing the re-read model again gives the same text (stable output).
  const std::string out2 = (dir / "out2.obj").string();
  ASSERT_TRUE(writeObj(out2, b, b.positions).ok());
  std::string t1 = readText(out), t2 = readText(out2);
  t1 = t1.substr(t1.find('\n', t1.find('\n') + 1)); // past the header (names the source)
  t2 = t2.substr(t2.find('\n', t2.find('\n') + 1));
  EXPECT_EQ(t1, t2);

  // Only the final files remain: no temporary left behind.
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    ++files;
    EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
  }
  EXPECT_EQ(files, 5); // cube.obj cube.mtl red.png out.obj out2.obj
}

void expectOutwardUnitNormals(const std::string& objText, const fs::path& dir) {
  const std::string in = writeFile(dir / "in.obj", objText);
  ObjModel a;
  ASSERT_TRUE(readObj(in, a).ok());
  // Deform a little: the written normals must follow the given positions, not the model's.
  std::vector<Eigen::Vector3d> x = a.positions;
  for (Eigen::Vector3d& p : x) p = 2.0 * p + Eigen::Vector3d(5, -3, 1);
  const std::string out = (dir / "out.obj").string();
  const Status st = writeObj(out, a, x);
  ASSERT_TRUE(st.ok()) << st.message;
  ObjModel b;
  ASSERT_TRUE(readObj(out, b).ok());
  ASSERT_EQ(b.normals.size(), x.size());
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : x) center += p / static_cast<double>(x.size());
  for (size_t i = 0; i < x.size(); ++i) {
    EXPECT_NEAR(b.normals[i].norm(), 1.0, 1e-7) << i;
    EXPECT_GT(b.normals[i].dot((x[i] - center).normalized()), 0.5) << i;
  }
}

TEST(ObjWrite, OneOutwardUnitNormalPerVertexOnCube) {
  expectOutwardUnitNormals(std::string(kCubeV) + kCubeF, testDir());
}

TEST(ObjWrite, OneOutwardUnitNormalPerVertexOnTetrahedron) {
  expectOutwardUnitNormals("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 2 3 4\nf 3 1 4\n", testDir());
}

TEST(ObjWrite, IntoAnotherFolderKeepsMaterialsResolvable) {
  const fs::path dir = testDir();
  writeFile(dir / "src" / "mats" / "my lib.mtl", "newmtl red\nmap_Kd red.png\n");
  writeFile(dir / "src" / "mats" / "red.png", "png");
  const std::string in = writeFile(dir / "src" / "mesh.obj", "mtllib mats/my\\ lib.mtl\n"
                                                             "v 0 0 0\nv 1 0 0\nv 0 1 0\n"
                                                             "usemtl red\nf 1 2 3\n");
  ObjModel a;
  Status st = readObj(in, a);
  ASSERT_TRUE(st.ok()) << st.message;
  ASSERT_EQ(a.mtllibs, (std::vector<std::string>{"mats/my lib.mtl"}));
  ASSERT_FALSE(a.diffuseTextures[a.polyMaterial[0]].empty());

  fs::create_directories(dir / "other" / "deep");
  const std::string out = (dir / "other" / "deep" / "out.obj").string();
  st = writeObj(out, a, a.positions);
  ASSERT_TRUE(st.ok()) << st.message;
  ObjModel b;
  st = readObj(out, b);
  ASSERT_TRUE(st.ok()) << st.message;
  EXPECT_TRUE(b.warnings.empty()) << b.warnings.front();
  EXPECT_EQ(b.mtllibs, (std::vector<std::string>{"../../src/mats/my lib.mtl"}));
  ASSERT_EQ(b.nPolygons(), 1);
  EXPECT_EQ(materialOf(b, 0), "red");
  const std::string& tex = b.diffuseTextures[b.polyMaterial[0]];
  ASSERT_FALSE(tex.empty());
  EXPECT_TRUE(fs::exists(tex));
  EXPECT_TRUE(fs::equivalent(tex, dir / "src" / "mats" / "red.png"));
}

// A self-contained export: the MTL and its images copied beside the OBJ, map statements (with options) pointing
// at the copies, other statements kept; an export into the model's own folder copies nothing.
TEST(ObjWrite, CopyMaterialsMakesTheExportSelfContained) {
  const fs::path dir = testDir();
  writeFile(dir / "src" / "mats" / "my lib.mtl",
            "# library\nnewmtl red\nKd 1 0 0\nmap_Kd red.png\nbump -bm 0.5 ../bumps/b.png\nmap_Ks gone.png\n");
  writeFile(dir / "src" / "mats" / "red.png", "red pixels");
  writeFile(dir / "src" / "bumps" / "b.png", "bump pixels");
  const std::string in = writeFile(dir / "src" / "mesh.obj", "mtllib mats/my\\ lib.mtl\n"
                                                             "v 0 0 0\nv 1 0 0\nv 0 1 0\n"
                                                             "usemtl red\nf 1 2 3\n");
  ObjModel a;
  ASSERT_TRUE(readObj(in, a).ok());
  fs::create_directories(dir / "export");
  const std::string out = (dir / "export" / "deformed.obj").string();
  ObjModel b;
  std::vector<std::string> warnings;
  Status st = copyMaterials(a, out, b, warnings);
  ASSERT_TRUE(st.ok()) << st.message;
  ASSERT_EQ(warnings.size(), 1u); // gone.png
  EXPECT_NE(warnings[0].find("gone.png"), std::string::npos);
  ASSERT_TRUE(writeObj(out, b, b.positions).ok());
  std::ifstream mtl(dir / "export" / "deformed.mtl");
  const std::string text((std::istreambuf_iterator<char>(mtl)), {});
  EXPECT_NE(text.find("Kd 1 0 0\nmap_Kd red.png\nbump -bm 0.5 b.png\n"), std::string::npos) << text;
  std::ifstream copy(dir / "export" / "red.png");
  EXPECT_EQ(std::string((std::istreambuf_iterator<char>(copy)), {}), "red pixels");
  EXPECT_TRUE(fs::exists(dir / "export" / "b.png"));
  ObjModel c;
  ASSERT_TRUE(readObj(out, c).ok());
  EXPECT_EQ(c.mtllibs, (std::vector<std::string>{"deformed.mtl"}));
  const std::string& tex = c.diffuseTextures[c.polyMaterial[0]];
  ASSERT_FALSE(tex.empty());
  EXPECT_TRUE(fs::equivalent(tex, dir / "export" / "red.png"));
  // Into the source folder: nothing copied, the model unchanged.
  ObjModel same;
  warnings.clear();
  ASSERT_TRUE(copyMaterials(a, (dir / "src" / "again.obj").string(), same, warnings).ok());
  EXPECT_EQ(same.mtllibs, a.mtllibs);
  EXPECT_FALSE(fs::exists(dir / "src" / "again.mtl"));
}

TEST(ObjWrite, GeneratedModelWritesMtllibAsIs) {
  const fs::path dir = testDir();
  ObjModel m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  m.polyStart = {0, 3};
  m.cornerV = {0, 1, 2};
  m.cornerVT = {-1, -1, -1};
  m.cornerVN = {-1, -1, -1};
  m.polyMaterial = {0};
  m.mtllibs = {"lib.mtl"};
  m.materialNames = {"skin"};
  m.diffuseTextures = {""};
  const std::string out = (dir / "gen.obj").string();
  const Status st = writeObj(out, m, m.positions);
  ASSERT_TRUE(st.ok()) << st.message;
  const std::string text = readText(out);
  EXPECT_NE(text.find("\nmtllib lib.mtl\n"), std::string::npos) << text;
  EXPECT_NE(text.find("\nusemtl skin\nf 1//1 2//2 3//3\n"), std::string::npos) << text;
  EXPECT_EQ(text.find("usemtl", text.find("usemtl") + 1), std::string::npos) << "one usemtl only";
}

TEST(ObjWrite, UnusedVerticesKeepTheirLine) {
  const fs::path dir = testDir();
  const std::string in = writeFile(dir / "unused.obj", "v 0 0 0\nv 1 0 0\nv 9 9 9\nv 0 1 0\nv 0 0 1\n"
                                                       "f 1 4 2\nf 1 2 5\nf 2 4 5\nf 4 1 5\n");
  ObjModel a;
  TriMesh mesh;
  Status st = loadMesh(in, a, mesh);
  ASSERT_TRUE(st.ok()) << st.message;
  EXPECT_EQ(mesh.nVertices(), 4);
  EXPECT_EQ(mesh.objToVertex, (std::vector<int>{0, 1, -1, 2, 3}));
  EXPECT_EQ(mesh.vertexToObj, (std::vector<int>{0, 1, 3, 4}));
  EXPECT_EQ(mesh.V.row(2), Eigen::RowVector3d(0, 1, 0));

  const std::string out = (dir / "out.obj").string();
  st = writeObj(out, a, a.positions);
  ASSERT_TRUE(st.ok()) << st.message;
  ObjModel b;
  ASSERT_TRUE(readObj(out, b).ok());
  ASSERT_EQ(b.positions.size(), 5u);
  EXPECT_EQ(b.positions[2], Eigen::Vector3d(9, 9, 9));
  EXPECT_EQ(b.normals[2], Eigen::Vector3d(0, 0, 1)); // unused: placeholder normal
  EXPECT_EQ(b.cornerV, a.cornerV);
}

TEST(ObjWrite, FailuresLeaveNoFile) {
  const fs::path dir = testDir();
  ObjModel a;
  ASSERT_TRUE(readObj(writeFile(dir / "t.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"), a).ok());

  const fs::path missing = dir / "no" / "such" / "folder";
  Status st = writeObj((missing / "out.obj").string(), a, a.positions);
  EXPECT_EQ(st.code, StatusCode::IoError);
  EXPECT_NE(st.message.find("out.obj"), std::string::npos) << st.message;
  EXPECT_FALSE(fs::exists(dir / "no"));

  std::vector<Eigen::Vector3d> wrong(a.positions.begin(), a.positions.end() - 1);
  st = writeObj((dir / "short.obj").string(), a, wrong);
  EXPECT_EQ(st.code, StatusCode::InvalidInput);
  EXPECT_FALSE(fs::exists(dir / "short.obj"));

  std::vector<Eigen::Vector3d> bad = a.positions;
  bad[1].y() = std::numeric_limits<double>::quiet_NaN();
  st = writeObj((dir / "nan.obj").string(), a, bad);
  EXPECT_EQ(st.code, StatusCode::InvalidInput);
  EXPECT_FALSE(fs::exists(dir / "nan.obj"));

  // A folder in the way of the final name: the rename fails and the temporary is removed.
  fs::create_directories(dir / "taken.obj" / "x");
  st = writeObj((dir / "taken.obj").string(), a, a.positions);
  EXPECT_EQ(st.code, StatusCode::IoError);
  for (const auto& e : fs::directory_iterator(dir))
    EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();

  // Overwriting an existing file replaces it.
  const std::string out = (dir / "over.obj").string();
  writeFile(out, "old contents\n");
  ASSERT_TRUE(writeObj(out, a, a.positions).ok());
  ObjModel b;
  ASSERT_TRUE(readObj(out, b).ok());
  EXPECT_EQ(b.nPolygons(), 1);
}

// readObj must fail with InvalidInput and a message containing every piece of `expect`.
void expectReadError(const std::string& text, const std::vector<std::string>& expect) {
  const fs::path dir = fs::path(SPIN_TEST_TMP_DIR) / "obj_io" / "errors";
  fs::create_directories(dir);
  const std::string path =
      writeFile(dir / (std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + ".obj"), text);
  ObjModel m;
  const Status st = readObj(path, m);
  ASSERT_FALSE(st.ok()) << text;
  EXPECT_EQ(st.code, StatusCode::InvalidInput);
  for (const std::string& e : expect) EXPECT_NE(st.message.find(e), std::string::npos) << st.message;
}

const char* kTri3 = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";

TEST(ObjReadError, MissingFile) {
  const fs::path dir = testDir();
  ObjModel m;
  const std::string path = (dir / "nothing.obj").string();
  Status st = readObj(path, m);
  EXPECT_EQ(st.code, StatusCode::InvalidInput);
  EXPECT_NE(st.message.find(path + ": cannot open file ("), std::string::npos) << st.message;
  st = readObj(dir.string(), m);
  EXPECT_EQ(st.code, StatusCode::InvalidInput);
  EXPECT_NE(st.message.find("cannot open file"), std::string::npos) << st.message;
}

TEST(ObjReadError, VertexIndexOutOfRange) {
  expectReadError(std::string(kTri3) + "# c\nf 1 2 120\n",
                  {"VertexIndexOutOfRange.obj:5:", "vertex 120", "3 vertices"});
}

TEST(ObjReadError, NegativeIndexBeforeTheStart) {
  expectReadError(std::string(kTri3) + "f 1 2 -4\n", {":4:", "vertex -4", "relative", "3 vertices"});
}

TEST(ObjReadError, NegativeIndexJustBeforeTheStart) {
  // Resolves to -1, which tinyobj also uses for "absent": must not pass as a corner without vt.
  expectReadError(std::string(kTri3) + "vt 0 0\nvt 1 0\nf 1/1 2/2 3/-3\n", {":6:", "texture coordinate -3"});
}

TEST(ObjReadError, TexcoordIndexOutOfRange) {
  expectReadError(std::string(kTri3) + "vt 0 0\nf 1/1 2/2 3/1\n",
                  {":5:", "texture coordinate 2", "1 texture coordinate"});
}

TEST(ObjReadError, NormalIndexOutOfRange) {
  expectReadError(std::string(kTri3) + "vn 0 0 1\nf 1//1 2//1 3//4\n", {":5:", "normal 4", "1 normal"});
}

TEST(ObjReadError, FaceWithTwoCorners) {
  expectReadError(std::string(kTri3) + "f 1 2 3\nf 1 2\n", {":5:", "fewer than 3 corners"});
}

TEST(ObjReadError, ZeroIndex) {
  expectReadError(std::string(kTri3) + "f 0 1 2\n", {":4:", "index 0"});
}

TEST(ObjReadError, MalformedCorner) {
  expectReadError(std::string(kTri3) + "f 1/1/1/1 2 3\n", {":4:", "1/1/1/1"});
}

TEST(ObjReadError, MalformedCoordinate) {
  expectReadError("v 0 0 0\nv 1 abc 0\n", {":2:", "abc"});
}

TEST(ObjReadError, MissingCoordinate) {
  expectReadError("v 0 0 0\nv 1 0\n", {":2:", "3 coordinates"});
}

TEST(ObjRead, NanIsReadAndRefusedByTheMesh) {
  const fs::path dir = testDir();
  const std::string path = writeFile(dir / "nan.obj", "v 0 0 0\nv 1 nan 0\nv 0 1 inf\nf 1 2 3\n");
  ObjModel m;
  ASSERT_TRUE(readObj(path, m).ok());
  EXPECT_TRUE(std::isnan(m.positions[1].y()));
  EXPECT_TRUE(std::isinf(m.positions[2].z()));
  TriMesh mesh;
  const Status st = buildTriMesh(m, mesh);
  EXPECT_EQ(st.code, StatusCode::InvalidInput);
  EXPECT_NE(st.message.find("nan.obj:2:"), std::string::npos) << st.message;
  EXPECT_NE(st.message.find("non-finite"), std::string::npos) << st.message;
}

TEST(ObjRead, NoFacesIsReadButNotAMesh) {
  const fs::path dir = testDir();
  const std::string path = writeFile(dir / "empty.obj", std::string(kTri3) + "l 1 2\n");
  ObjModel m;
  ASSERT_TRUE(readObj(path, m).ok());
  EXPECT_EQ(m.nPolygons(), 0);
  TriMesh mesh;
  const Status st = loadMesh(path, m, mesh);
  EXPECT_EQ(st.code, StatusCode::InvalidInput);
  EXPECT_EQ(st.message, path + ": the file has no faces");
}

} // namespace
} // namespace spin
