// Mesh formats: the demo mesh written as PLY, STL, OFF and glb, by our writers and by the hand-written byte
// layouts here (which share no code with them), reads back to the same solve as the OBJ (STL after its weld):
// positions compared vertex by vertex after solving with the same rho.

#include "spin/base/file_read.h"
#include "spin/io/demo_assets.h"
#include "spin/io/mesh_io.h"
#include "spin/io/obj_io.h"
#include "spin/solver/spin_solver.h"

#include "format_bytes.h"
#include "test_util.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <tuple>
#include <unistd.h>

namespace spin {
namespace {

using Key = std::tuple<double, double, double>;

Key keyOf(const Eigen::Vector3d& p) {
  return {p.x(), p.y(), p.z()};
}

// A rho made from the geometry alone, so every format's face order gets the same field.
Eigen::VectorXd rhoOf(const TriMesh& m) {
  Eigen::VectorXd rho(m.nFaces());
  for (int f = 0; f < m.nFaces(); ++f) {
    const Eigen::Vector3d c = (m.V.row(m.F(f, 0)) + m.V.row(m.F(f, 1)) + m.V.row(m.F(f, 2))).transpose() / 3.0;
    rho[f] = 2.0 * std::exp(-8.0 * (c - Eigen::Vector3d(0, 0, 1)).squaredNorm()) -
             1.0 * std::exp(-8.0 * (c - Eigen::Vector3d(1, 0, 0)).squaredNorm());
  }
  return rho;
}

// The solved position of every input position.
std::map<Key, Eigen::Vector3d> solveOf(const ObjModel& model, int* faces = nullptr) {
  auto mesh = std::make_shared<TriMesh>();
  EXPECT_TRUE(buildTriMesh(model, *mesh).ok());
  if (faces) *faces = mesh->nFaces();
  SpinSolver solver(mesh);
  EXPECT_TRUE(solver.setupStatus().ok());
  const SpinResult r = solver.solve(rhoOf(*mesh), SpinOptions());
  EXPECT_TRUE(r.status.ok()) << r.status.message;
  std::map<Key, Eigen::Vector3d> out;
  for (int v = 0; v < mesh->nVertices(); ++v) out[keyOf(mesh->V.row(v).transpose())] = r.positions.row(v).transpose();
  return out;
}

class MeshFormats : public ::testing::Test {
protected:
  static void SetUpTestSuite() {
    dir_ = test::tmpDir("mesh_formats_" + std::to_string(getpid())); // ctest runs each test in a process of its own
    ASSERT_TRUE(writeDemoAssets(dir_, 12).ok());
    ObjModel demo;
    ASSERT_TRUE(readObj(dir_ + "/demo.obj", demo).ok());
    // Float positions, as STL and glTF hold them: every format then carries them exactly.
    for (std::size_t i = 0; i < demo.positions.size(); ++i)
      for (int c = 0; c < 3; ++c) {
        volatile float f = static_cast<float>(demo.positions[i][c]); // through memory: GCC 12 -O3 left the last
        // vertices unrounded when this loop was vectorised
        demo.positions[i][c] = f;
      }
    ASSERT_TRUE(writeObj(dir_ + "/base.obj", demo, demo.positions).ok());
    model_ = new ObjModel;
    ASSERT_TRUE(readMesh(dir_ + "/base.obj", *model_).ok());
    reference_ = new std::map<Key, Eigen::Vector3d>(solveOf(*model_, &faces_));
  }
  static void TearDownTestSuite() {
    delete model_;
    delete reference_;
  }

  static void expectSameSolve(const std::string& file) {
    SCOPED_TRACE(file);
    ObjModel m;
    const Status s = readMesh(file, m);
    ASSERT_TRUE(s.ok()) << s.message;
    int faces = 0;
    const auto solved = solveOf(m, &faces);
    EXPECT_EQ(faces, faces_);
    ASSERT_EQ(solved.size(), reference_->size());
    double worst = 0;
    for (const auto& [k, p] : solved) {
      const auto it = reference_->find(k);
      ASSERT_NE(it, reference_->end());
      worst = std::max(worst, (it->second - p).lpNorm<Eigen::Infinity>());
    }
    EXPECT_LE(worst, 1e-12);
  }

  static std::string dir_;
  static ObjModel* model_;
  static std::map<Key, Eigen::Vector3d>* reference_;
  static int faces_;
};

std::string MeshFormats::dir_;
ObjModel* MeshFormats::model_ = nullptr;
std::map<Key, Eigen::Vector3d>* MeshFormats::reference_ = nullptr;
int MeshFormats::faces_ = 0;

TEST_F(MeshFormats, OurPlyAndGlbSolveAsTheObj) {
  ASSERT_TRUE(writePly(dir_ + "/ours.ply", *model_, model_->positions).ok());
  ASSERT_TRUE(writeGlb(dir_ + "/ours.glb", *model_, model_->positions).ok());
  expectSameSolve(dir_ + "/ours.ply");
  expectSameSolve(dir_ + "/ours.glb");
  // The PLY keeps the UVs and the texture; the glb its material with the texture embedded.
  ObjModel ply, glb;
  ASSERT_TRUE(readMesh(dir_ + "/ours.ply", ply).ok());
  EXPECT_TRUE(ply.hasTexcoords());
  ASSERT_EQ(ply.diffuseTextures.size(), 1u);
  EXPECT_FALSE(ply.diffuseTextures[0].empty());
  ASSERT_TRUE(readMesh(dir_ + "/ours.glb", glb).ok());
  EXPECT_TRUE(glb.hasTexcoords());
  ASSERT_FALSE(glb.diffuseTextures.empty());
  EXPECT_FALSE(glb.diffuseTextures[0].empty());
  EXPECT_EQ(glb.positions.size(), model_->positions.size());
}

TEST_F(MeshFormats, IndependentWritersSolveAsTheObj) {
  using namespace test::bytes;
  const ObjModel& m = *model_;
  const std::vector<std::string> files = {
      writeFile(dir_ + "/ascii.ply", plyAscii(m, "s", "t")),
      writeFile(dir_ + "/little.ply", plyBinary(m, true)),
      writeFile(dir_ + "/big.ply", plyBinary(m, false)),
      writeFile(dir_ + "/binary.stl", stlBinary(m)),
      writeFile(dir_ + "/ascii.stl", stlAscii(m)),
      writeFile(dir_ + "/mesh.off", off(m)),
      writeFile(dir_ + "/hand.glb", glb(m, 2)),
      // the extension lies: the content decides
      writeFile(dir_ + "/named.obj", plyBinary(m, true)),
  };
  for (const std::string& f : files) expectSameSolve(f);
}

TEST_F(MeshFormats, PlyTextureCoordinateNames) {
  using namespace test::bytes;
  for (const auto& [s, t] :
       std::vector<std::pair<std::string, std::string>>{{"u", "v"}, {"texture_u", "texture_v"}, {"s", "t"}}) {
    ObjModel tri;
    tri.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    tri.texcoords = {{0, 0}, {1, 0}, {0, 1}};
    tri.polyStart = {0, 3};
    tri.cornerV = tri.cornerVT = {0, 1, 2};
    tri.cornerVN = {-1, -1, -1};
    const std::string file = writeFile(dir_ + "/uv_" + s + ".ply", plyAscii(tri, s, t, true));
    ObjModel m;
    ASSERT_TRUE(readMesh(file, m).ok()) << s;
    ASSERT_TRUE(m.hasTexcoords()) << s;
    EXPECT_EQ(m.texcoords[static_cast<std::size_t>(m.cornerVT[1])], Eigen::Vector2d(1, 0));
  }
}

TEST_F(MeshFormats, GlbPrimitivesAreMaterials) {
  ObjModel m;
  ASSERT_TRUE(readMesh(test::bytes::writeFile(dir_ + "/two.glb", test::bytes::glb(*model_, 2)), m).ok());
  EXPECT_EQ(m.materialNames.size(), 2u);
  ASSERT_TRUE(writeGlb(dir_ + "/two_out.glb", m, m.positions).ok());
  ObjModel back;
  ASSERT_TRUE(readMesh(dir_ + "/two_out.glb", back).ok());
  EXPECT_EQ(back.materialNames, m.materialNames);
  EXPECT_EQ(back.nPolygons(), m.nPolygons());
}

TEST_F(MeshFormats, PlyFaceValuesAndColors) {
  MeshWriteExtras extras;
  for (int p = 0; p < model_->nPolygons(); ++p) {
    extras.rho.push_back(0.01 * p);
    extras.qc.push_back(1.0 + 0.001 * p);
  }
  extras.colorBy = MeshWriteExtras::ColorBy::Rho;
  ASSERT_TRUE(writeMesh(dir_ + "/values.ply", *model_, model_->positions, extras).ok());
  std::string text;
  ASSERT_TRUE(readFileBounded(dir_ + "/values.ply", 1 << 30, text).ok());
  const std::string header = text.substr(0, text.find("end_header"));
  EXPECT_NE(header.find("property double rho"), std::string::npos);
  EXPECT_NE(header.find("property double Q"), std::string::npos);
  EXPECT_NE(header.find("property uchar red"), std::string::npos);
  expectSameSolve(dir_ + "/values.ply"); // the extra properties are skipped
  // STL is read, not written
  EXPECT_FALSE(writeMesh(dir_ + "/out.stl", *model_, model_->positions).ok());
}

} // namespace
} // namespace spin
