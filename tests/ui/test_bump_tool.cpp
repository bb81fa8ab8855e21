// Conformal bumps in the editor: the tool's rho is the core's (1/2) L g / M of the displacement image, add and
// replace preview live and apply as one undoable edit, and on a flat square with kept boundary tangents a bump
// of amplitude 0.1 rises by about 0.1 with almost no shear (the paper's Figure 20).

#include "tools/bump_tool.h"
#include "tools/rho_source_tool.h"
#include "ui_test_util.h"

#include "spin/io/rho_source.h"
#include "spin/solver/rho_filters.h"

#include <sstream>

namespace spin::app {
namespace {

using namespace spin::app::testing;

/// [0, 1]^2 in the z = 0 plane, n x n quads split in two, texture coordinates (x, y).
void writeSquare(const std::string& path, int n) {
  std::ostringstream obj;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) obj << "v " << double(i) / n << " " << double(j) / n << " 0\n";
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) obj << "vt " << double(i) / n << " " << double(j) / n << "\n";
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int a = j * (n + 1) + i + 1, b = a + 1, c = a + n + 1, d = c + 1;
      obj << "f " << a << "/" << a << " " << b << "/" << b << " " << d << "/" << d << "\n";
      obj << "f " << a << "/" << a << " " << d << "/" << d << " " << c << "/" << c << "\n";
    }
  std::ofstream(path) << obj.str();
}

/// A Gaussian bump of gray 1 at the image's centre on 0.
void writeBumpImage(const std::string& path) {
  GrayImage image;
  image.width = image.height = 128;
  image.values.resize(128 * 128);
  for (int y = 0; y < 128; ++y)
    for (int x = 0; x < 128; ++x) {
      const double dx = (x + 0.5) / 128 - 0.5, dy = (y + 0.5) / 128 - 0.5;
      image.values[y * 128 + x] = std::exp(-(dx * dx + dy * dy) / (2 * 0.1 * 0.1));
    }
  ASSERT_TRUE(writeGrayPng(path, image, 16).ok());
}

TEST(BumpTool, RhoIsTheConformalBumpOfTheImageAndAppliesAsOneUndoStep) {
  const std::string dir = tmpDir("bump");
  writeAssets(dir, 12);
  writeBumpImage(dir + "/bump.png");
  Editor editor(testSettings("", false));
  ASSERT_TRUE(editor.openMesh(dir + "/sphere.obj").ok());
  ASSERT_TRUE(editor.tool<RhoSourceTool>()->loadImage(dir + "/rho.png", 5.0).ok());
  BumpTool& bump = *editor.tool<BumpTool>();
  const Eigen::VectorXd painted = editor.document().rho;
  const std::size_t depth = editor.undoDepth();
  EXPECT_FALSE(bump.loadImage(dir + "/missing.png").ok());
  ASSERT_TRUE(bump.loadImage(dir + "/bump.png").ok());
  GrayImage image;
  ASSERT_TRUE(loadGrayImage(dir + "/bump.png", image).ok());
  const TriMesh& mesh = *editor.document().mesh;
  const Eigen::VectorXd expected = rhoFromDisplacement(mesh, displacementFromImage(mesh, image, 0.08));
  EXPECT_GT(expected.cwiseAbs().maxCoeff(), 0.1);

  bump.preview(0.08, /*add=*/false, /*live=*/true);
  EXPECT_LT((editor.document().rho - expected).cwiseAbs().maxCoeff(), 1e-12 * expected.cwiseAbs().maxCoeff());
  bump.preview(0.08, /*add=*/true, true);
  EXPECT_LT((editor.document().rho - painted - expected).cwiseAbs().maxCoeff(), 1e-12 * expected.cwiseAbs().maxCoeff());
  EXPECT_EQ(editor.undoDepth(), depth);
  bump.apply();
  EXPECT_EQ(editor.undoDepth(), depth + 1);
  ASSERT_TRUE(editor.undo());
  EXPECT_EQ(editor.document().rho, painted);
  bump.preview(0.2, true, true);
  bump.cancel();
  EXPECT_EQ(editor.document().rho, painted);
  waitForSolve(editor);
}

TEST(BumpTool, ABumpOnAFlatSquareRisesByItsAmplitudeConformally) {
  const std::string dir = tmpDir("bump-square");
  writeSquare(dir + "/square.obj", 32);
  writeBumpImage(dir + "/bump.png");
  Editor editor(testSettings("", false));
  ASSERT_TRUE(editor.openMesh(dir + "/square.obj").ok());
  // The paper's setting: boundary tangents kept.
  ASSERT_EQ(
      runScript(editor, "boundary keep\nbump bump.png 0.1 replace\nsolve\nwait\nexpect converged == 1\n", dir, "b.txt"),
      "");
  const Eigen::MatrixX3d& f = editor.document().deformed;
  // Height of the centre above the rim's mean plane (the kept tangents keep the rim flat).
  double rim = 0;
  int nRim = 0, centre = 0;
  const TriMesh& mesh = *editor.document().mesh;
  for (int v = 0; v < mesh.nVertices(); ++v) {
    if (mesh.isBoundaryVertex[v]) rim += f(v, 2), ++nRim;
    if ((mesh.V.row(v) - Eigen::RowVector3d(0.5, 0.5, 0)).norm() < 1e-9) centre = v;
  }
  const double height = std::abs(f(centre, 2) - rim / nRim);
  EXPECT_GT(height, 0.07);
  EXPECT_LT(height, 0.13);
  EXPECT_LT(editor.lastSolve().result.qMean, 1.01);
}

} // namespace
} // namespace spin::app
