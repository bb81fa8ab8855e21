// readObj: index forms, polygons, materials, file order, exact numbers, errors with line numbers.

#include "obj_test_util.h"
#include "spin/io/obj_io.h"
#include "spin/mesh/tri_mesh.h"

#include <gtest/gtest.h>

#include <sys/stat.h>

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

using namespace spin::objtest;

// A usemtl per face, every material naming the same texture: it is resolved once, and a missing one is said
// once with the count of the other materials that name it.
TEST(ObjRead, ManyMaterialsNamingOneTextureResolveItOnce) {
  const fs::path dir = testDir() / "many_materials";
  fs::create_directories(dir);
  std::string mtl, obj = "mtllib many.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\n";
  const int n = 2000;
  for (int k = 0; k < n; ++k) {
    mtl += "newmtl m" + std::to_string(k) + "\nmap_Kd " + (k % 2 ? "here.ppm" : "gone.ppm") + "\n";
    obj += "usemtl m" + std::to_string(k) + "\nf 1 2 4\n";
  }
  writeFile(dir / "many.mtl", mtl);
  writeFile(dir / "here.ppm", "P3\n1 1\n255\n255 0 0\n");
  ObjModel m;
  ASSERT_TRUE(readObj(writeFile(dir / "many.obj", obj), m).ok());
  ASSERT_EQ(m.materialNames.size(), static_cast<size_t>(n));
  for (int k = 0; k < n; ++k) EXPECT_EQ(m.diffuseTextures[k].empty(), k % 2 == 0) << k;
  ASSERT_EQ(m.warnings.size(), 1u);
  EXPECT_NE(m.warnings[0].find("'gone.ppm' of material 'm0' not found"), std::string::npos) << m.warnings[0];
  EXPECT_NE(m.warnings[0].find("and of 999 other materials"), std::string::npos) << m.warnings[0];
}

// A library is parsed in pieces of 1024 materials (a tinyobj material costs 2.7 kB): the pieces read as the
// whole does. Statements before the first newmtl, a name defined twice in different pieces (the first wins for
// usemtl), colours and textures on both sides of each cut.
TEST(ObjRead, ALibraryOfThousandsOfMaterialsReadsAsItsPiecesWould) {
  const fs::path dir = testDir() / "material_pieces";
  fs::create_directories(dir);
  const int n = 2600;
  std::string mtl = "# a library\nKd 0.5 0.5 0.5\n";
  std::string obj = "mtllib pieces.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\n";
  for (int k = 0; k < n; ++k) {
    const std::string name = k == 2100 ? "m5" : "m" + std::to_string(k); // m5 again, two pieces later
    mtl += "newmtl " + name + "\nKd " + std::to_string(k / double(n)) + " 0.25 0\nmap_Kd t" + std::to_string(k % 7) +
           ".ppm\n";
  }
  for (int k : {0, 5, 1023, 1024, 1025, 2047, 2048, 2599}) obj += "usemtl m" + std::to_string(k) + "\nf 1 2 3\n";
  writeFile(dir / "pieces.mtl", mtl);
  for (int t = 0; t < 7; ++t) writeFile(dir / ("t" + std::to_string(t) + ".ppm"), "P3\n1 1\n255\n255 0 0\n");
  ObjModel m;
  const Status st = readObj(writeFile(dir / "pieces.obj", obj), m);
  ASSERT_TRUE(st.ok()) << st.message;
  ASSERT_EQ(m.materialNames.size(), static_cast<size_t>(n));
  for (int k = 0; k < n; ++k) {
    EXPECT_EQ(m.materialNames[k], k == 2100 ? "m5" : "m" + std::to_string(k)) << k;
    EXPECT_NEAR(m.diffuseColors[k].x(), k / double(n), 1e-6) << k;
    EXPECT_EQ(m.diffuseColors[k].y(), 0.25) << k;
    EXPECT_EQ(fs::path(m.diffuseTextures[k]).filename(), "t" + std::to_string(k % 7) + ".ppm") << k;
  }
  const std::vector<int> used = {0, 5, 1023, 1024, 1025, 2047, 2048, 2599};
  ASSERT_EQ(m.polyMaterial.size(), used.size());
  for (size_t f = 0; f < used.size(); ++f) EXPECT_EQ(m.polyMaterial[f], used[f]) << f; // m5 is the first m5
  EXPECT_TRUE(m.warnings.empty()) << m.warnings[0];
}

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
  EXPECT_EQ(st.message, path + ": not found");
  st = readObj(dir.string(), m);
  EXPECT_EQ(st.code, StatusCode::InvalidInput);
  EXPECT_EQ(st.message, dir.string() + ": a folder, not a file");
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
  expectReadError("v 0 0 0\nv 1 abc 0\nv 0 1 0\nf 1 2 3\n", {":2:", "abc"});
}

TEST(ObjReadError, MissingCoordinate) {
  expectReadError("v 0 0 0\nv 1 0\nv 0 1 0\nf 1 2 3\n", {":2:", "3 coordinates"});
}

// Non-finite coordinates are refused when read, used or not (an unused one once failed the export at the end),
// and so are non-finite texture coordinates (a NaN became a pixel index in the rho image's sampling).
TEST(ObjRead, NonFiniteCoordinatesAreRefusedAtLoad) {
  const fs::path dir = testDir();
  ObjModel m;
  Status st = readObj(writeFile(dir / "nan.obj", "v 0 0 0\nv 1 nan 0\nv 0 1 inf\nf 1 2 3\n"), m);
  EXPECT_EQ(st.code, StatusCode::InvalidInput);
  EXPECT_NE(st.message.find("nan.obj:2: vertex 2 has a non-finite coordinate"), std::string::npos) << st.message;
  st = readObj(writeFile(dir / "unused_nan.obj", std::string(kTri3) + "v 1 1 nan\nf 1 2 3\n"), m);
  EXPECT_NE(st.message.find("unused_nan.obj:4:"), std::string::npos) << st.message;
  st = readObj(writeFile(dir / "vt_nan.obj", std::string(kTri3) + "vt 0 0\nvt nan 0\nvt 1 1\nf 1/1 2/2 3/3\n"), m);
  EXPECT_NE(st.message.find("vt_nan.obj:5: texture coordinate 2 is not finite"), std::string::npos) << st.message;
  // Finite but beyond 1e30: squares of lengths would overflow in the solver and floats in the renderer.
  st = readObj(writeFile(dir / "huge.obj", "v 1e308 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\n"), m);
  EXPECT_NE(st.message.find("huge.obj:1: vertex 1 has a coordinate beyond +-1e30"), std::string::npos) << st.message;
  st = readObj(writeFile(dir / "vt_huge.obj", std::string(kTri3) + "vt 0 -1e31\nf 1/1 2/1 3/1\n"), m);
  EXPECT_NE(st.message.find("vt_huge.obj:4:"), std::string::npos) << st.message;
  ASSERT_TRUE(readObj(writeFile(dir / "big.obj", "v 1e29 0 0\nv 0 1e29 0\nv 0 0 1e29\nf 1 2 3\n"), m).ok());
}

// Face indices are checked in 64 bits before anything narrows them: 2^32 + 1 is not 1.
TEST(ObjReadError, IndicesBeyondIntAreRefusedNotWrapped) {
  expectReadError(std::string(kTri3) + "f 4294967297 4294967299 4294967298\n", {":4:", "malformed face corner"});
  expectReadError(std::string(kTri3) + "f 1 2 99999999999999999999999\n", {":4:", "up to 2147483647"});
}

// A file without a face statement is refused before it is parsed (a huge file of vertices alone costs one pass
// over its text, not the parse); "f" in a comment or a longer keyword is not a face, an indented one is.
TEST(ObjRead, NoFacesIsRefusedBeforeTheParse) {
  const fs::path dir = testDir();
  const std::string path = writeFile(dir / "empty.obj", std::string(kTri3) + "l 1 2\n# f 1 2 3\nfo 1 2 3\ng f\nvf 1\n");
  ObjModel m;
  m.positions.resize(7); // left as it was
  Status st = readObj(path, m);
  EXPECT_EQ(st.code, StatusCode::InvalidInput);
  EXPECT_EQ(st.message, path + ": the file has no faces");
  EXPECT_EQ(m.positions.size(), 7u);
  TriMesh mesh;
  st = loadMesh(path, m, mesh);
  EXPECT_EQ(st.message, path + ": the file has no faces");
  writeFile(dir / "indented.obj", std::string(kTri3) + " \tf\t1 2 3\n");
  ASSERT_TRUE(readObj((dir / "indented.obj").string(), m).ok());
  EXPECT_EQ(m.nPolygons(), 1);
}

// Files that are not UTF-8 text say what they are; a UTF-8 byte-order mark is skipped (it once cost the first
// vertex and the file was refused with an index error). FIFOs and devices are not read (they would block or
// never end).
TEST(ObjRead, EncodingsAndFileKinds) {
  const fs::path dir = testDir();
  ObjModel m;
  const std::string bom = writeFile(dir / "bom.obj", "\xEF\xBB\xBF" + std::string(kTri3) + "f 1 2 3\n");
  ASSERT_TRUE(readObj(bom, m).ok());
  EXPECT_EQ(m.positions.size(), 3u);
  EXPECT_EQ(m.nPolygons(), 1);

  std::string utf16 = "\xFF\xFE";
  for (char c : std::string("v 0 0 0\n")) utf16 += std::string(1, c) + std::string(1, '\0');
  Status st = readObj(writeFile(dir / "utf16.obj", utf16), m);
  EXPECT_NE(st.message.find("UTF-16 is not supported: save as UTF-8"), std::string::npos) << st.message;
  utf16 = utf16.substr(2); // without its byte-order mark
  st = readObj(writeFile(dir / "utf16_nobom.obj", utf16), m);
  EXPECT_NE(st.message.find("UTF-16 is not supported"), std::string::npos) << st.message;

  std::string binary = std::string(kTri3) + "f 1 2 3\n";
  binary[20] = '\x01';
  st = readObj(writeFile(dir / "binary.obj", binary), m);
  EXPECT_NE(st.message.find("not a text OBJ: binary data at byte 20"), std::string::npos) << st.message;

  const std::string fifo = (dir / "fifo.obj").string();
  fs::remove(fifo);
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  st = readObj(fifo, m);
  EXPECT_NE(st.message.find("not a regular file"), std::string::npos) << st.message;
  st = readObj("/dev/zero", m);
  EXPECT_NE(st.message.find("not a regular file"), std::string::npos) << st.message;

  // A material library that is a FIFO is left out with a warning instead of blocking.
  const std::string fifoMtl = (dir / "fifo.mtl").string();
  fs::remove(fifoMtl);
  ASSERT_EQ(mkfifo(fifoMtl.c_str(), 0600), 0);
  const std::string withMtl =
      writeFile(dir / "fifo_mtl.obj", "mtllib fifo.mtl\n" + std::string(kTri3) + "usemtl a\nf 1 2 3\n");
  ASSERT_TRUE(readObj(withMtl, m).ok());
  EXPECT_EQ(m.nPolygons(), 1);
}

} // namespace
} // namespace spin
