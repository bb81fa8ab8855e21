// writeObj and copyMaterials: round trips (order, positions, UVs, faces, materials), outward unit normals,
// materials that stay resolvable from another folder, self-contained exports, and no file on a failure.

#include "obj_test_util.h"
#include "spin/io/obj_io.h"
#include "spin/mesh/tri_mesh.h"

#include <gtest/gtest.h>
#include <stb_image_write.h>

#include <algorithm>
#include <fstream>

namespace spin {
namespace {

using namespace spin::objtest;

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

// A tiny real PNG (the export copies only files that decode as images).
std::string writePng(const fs::path& path, unsigned char shade) {
  fs::create_directories(path.parent_path());
  const unsigned char pixels[12] = {shade, 0, 0, shade, 0, 0, 0, shade, 0, 0, shade, 0};
  EXPECT_NE(stbi_write_png(path.string().c_str(), 2, 2, 3, pixels, 6), 0);
  return path.string();
}

std::string fileText(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), {});
}

// A self-contained export: its own MTL (Kd, map_Kd) and each drawn texture copied beside the OBJ under a name of
// the export's; read back, every material draws the same image. Textures named as Windows tools write them (.\,
// backslashes), with spaces, or in another folder all come along.
TEST(ObjWrite, CopyMaterialsMakesTheExportSelfContained) {
  const fs::path dir = testDir();
  writeFile(dir / "src" / "mats" / "my lib.mtl", "# library\nnewmtl red\nKd 1 0 0\nmap_Kd .\\Red Tex.png\n"
                                                 "newmtl blue\nKd 0 0 1\nmap_Kd ..\\tex\\blue.png\n"
                                                 "newmtl plain\nKd 0 1 0\nnewmtl lost\nmap_Kd gone.png\n");
  writePng(dir / "src" / "mats" / "Red Tex.png", 200);
  writePng(dir / "src" / "tex" / "blue.png", 100);
  const std::string in = writeFile(dir / "src" / "mesh.obj", "mtllib mats/my\\ lib.mtl\n"
                                                             "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\n"
                                                             "usemtl red\nf 1 2 3\nusemtl blue\nf 2 4 3\n"
                                                             "usemtl plain\nf 1 3 4\nusemtl lost\nf 1 2 4\n");
  ObjModel a;
  ASSERT_TRUE(readObj(in, a).ok());
  ASSERT_FALSE(a.diffuseTextures[a.polyMaterial[0]].empty()) << "the reader resolves .\\Red Tex.png";
  ASSERT_FALSE(a.diffuseTextures[a.polyMaterial[1]].empty()) << "the reader resolves ..\\tex\\blue.png";
  fs::create_directories(dir / "export");
  const std::string out = (dir / "export" / "deformed.obj").string();
  ObjModel b;
  std::vector<std::string> warnings;
  Status st = copyMaterials(a, out, b, warnings);
  ASSERT_TRUE(st.ok()) << st.message;
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("material 'lost'"), std::string::npos) << warnings[0];
  EXPECT_NE(warnings[0].find("gone.png"), std::string::npos) << warnings[0];
  ASSERT_TRUE(writeObj(out, b, b.positions).ok());
  const std::string mtl = fileText(dir / "export" / "deformed.mtl");
  EXPECT_NE(mtl.find("newmtl red\nKd 1 0 0\nmap_Kd deformed_Red_Tex.png\n"), std::string::npos) << mtl;
  EXPECT_NE(mtl.find("newmtl blue\nKd 0 0 1\nmap_Kd deformed_blue.png\n"), std::string::npos) << mtl;
  EXPECT_NE(mtl.find("newmtl plain\nKd 0 1 0\n"), std::string::npos) << mtl;
  EXPECT_EQ(fileText(dir / "export" / "deformed_Red_Tex.png"), fileText(dir / "src" / "mats" / "Red Tex.png"));
  // The header names the mesh it came from, not the output.
  EXPECT_EQ(readText(out).rfind("# Written by SpinPaint from mesh.obj\n", 0), 0u) << readText(out).substr(0, 80);
  ObjModel c;
  ASSERT_TRUE(readObj(out, c).ok());
  EXPECT_EQ(c.mtllibs, (std::vector<std::string>{"deformed.mtl"}));
  EXPECT_TRUE(fs::equivalent(c.diffuseTextures[c.polyMaterial[0]], dir / "export" / "deformed_Red_Tex.png"));
  EXPECT_TRUE(fs::equivalent(c.diffuseTextures[c.polyMaterial[1]], dir / "export" / "deformed_blue.png"));
  EXPECT_TRUE(c.diffuseTextures[c.polyMaterial[2]].empty());
  // Exported again: the copies are reused, nothing is added.
  warnings.clear();
  ASSERT_TRUE(copyMaterials(a, out, b, warnings).ok());
  EXPECT_FALSE(fs::exists(dir / "export" / "deformed_Red_Tex-2.png"));
}

// Hostile and colliding names: a material library that names /etc/passwd (or any file that is not an image) as a
// texture, or a library that is not a material library at all, gets nothing copied; a file already in the folder
// under the copy's name, with other contents, is never replaced; nothing is written outside the export's folder.
TEST(ObjWrite, CopyMaterialsCopiesOnlyImagesAndReplacesNothing) {
  const fs::path dir = testDir();
  writeFile(dir / "src" / "m.mtl", "newmtl a\nmap_Kd /etc/passwd\nnewmtl b\nmap_Kd notes.png\n"
                                   "newmtl c\nmap_Kd ../../../../tmp/x.png\nnewmtl d\nmap_Kd d.png\n");
  writeFile(dir / "src" / "notes.png", "not an image");
  writePng(dir / "src" / "d.png", 50);
  const std::string in = writeFile(dir / "src" / "mesh.obj", "mtllib m.mtl\nmtllib /proc/self/environ\n"
                                                             "v 0 0 0\nv 1 0 0\nv 0 1 0\n"
                                                             "usemtl a\nf 1 2 3\nusemtl b\nf 1 2 3\n"
                                                             "usemtl c\nf 1 2 3\nusemtl d\nf 1 2 3\n");
  ObjModel a;
  ASSERT_TRUE(readObj(in, a).ok());
  fs::create_directories(dir / "export");
  writeFile(dir / "export" / "out_d.png", "the user's own file");
  const std::string out = (dir / "export" / "out.obj").string();
  ObjModel b;
  std::vector<std::string> warnings;
  ASSERT_TRUE(copyMaterials(a, out, b, warnings).ok());
  std::vector<std::string> written;
  for (const auto& e : fs::directory_iterator(dir / "export")) written.push_back(e.path().filename().string());
  std::sort(written.begin(), written.end());
  EXPECT_EQ(written, (std::vector<std::string>{"out.mtl", "out_d-2.png", "out_d.png"}));
  EXPECT_EQ(fileText(dir / "export" / "out_d.png"), "the user's own file");
  EXPECT_EQ(fileText(dir / "export" / "out_d-2.png"), fileText(dir / "src" / "d.png"));
  const std::string mtl = fileText(dir / "export" / "out.mtl");
  EXPECT_EQ(mtl.find("passwd"), std::string::npos) << mtl;
  EXPECT_EQ(mtl.find("environ"), std::string::npos) << mtl;
  EXPECT_NE(mtl.find("map_Kd out_d-2.png\n"), std::string::npos) << mtl;
  bool passwd = false, notes = false;
  for (const std::string& w : warnings) {
    passwd |= w.find("material 'a'") != std::string::npos && w.find("/etc/passwd") != std::string::npos;
    notes |= w.find("material 'b'") != std::string::npos && w.find("notes.png") != std::string::npos;
  }
  EXPECT_TRUE(passwd && notes) << ::testing::PrintToString(warnings);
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

} // namespace
} // namespace spin
