// The Willmore flow panel: on a cap (a disk) each step lowers the Willmore energy, t = 1 reaches a minimal
// (here flat) surface, every step is one undo entry, the sequence exports, and "minimal surface in one step"
// removes the mean curvature at once; the script runs the steps and waits.

#include "tools/flow_tool.h"
#include "ui_test_util.h"

#include "spin/solver/willmore.h"

namespace spin::app {
namespace {

using namespace spin::app::testing;

/// The part z > zMin of the icosahedral unit sphere, as an OBJ (with the sphere's other vertices, unused).
void writeCap(const std::string& path, int n, double zMin) {
  Eigen::MatrixX3d V;
  Eigen::MatrixX3i F;
  icosahedralSphere(n, V, F);
  ASSERT_TRUE(test_support::writeTrianglesObj(path, V, test_support::facesAbove(V, F, zMin)).ok());
}

TEST(FlowTool, EachStepLowersTheWillmoreEnergyToAMinimalSurface) {
  const std::string dir = tmpDir("flow");
  writeCap(dir + "/cap.obj", 16, 0.3);
  Editor editor(testSettings("", false));
  ASSERT_TRUE(editor.openMesh(dir + "/cap.obj").ok());
  FlowTool& flow = *editor.tool<FlowTool>();
  const double w0 = flow.currentEnergy();
  EXPECT_GT(w0, 1.0);
  flow.dt = 0.25;
  flow.play(); // steps after each solve, to t = 1
  for (int i = 0; i < 100000 && flow.busy(); ++i) {
    editor.pollSolver();
    editor.tick();
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  ASSERT_EQ(flow.energies().size(), 5u) << editor.lastSolveError();
  for (std::size_t k = 1; k < flow.energies().size(); ++k) EXPECT_LT(flow.energies()[k], flow.energies()[k - 1]);
  EXPECT_NEAR(flow.energies().front(), w0, 1e-12);
  EXPECT_LT(flow.energies().back(), 1e-3 * w0); // t = 1: flat
  EXPECT_LT(editor.lastSolve().result.qMean, 1.03);
  EXPECT_EQ(editor.undoDepth(), 4u);
  ASSERT_TRUE(flow.exportSequence(dir + "/step").ok());
  for (const char* f : {"/step_001.obj", "/step_004.obj"}) EXPECT_TRUE(fs::exists(dir + f)) << f;
  EXPECT_FALSE(fs::exists(dir + "/step_005.obj"));
  ObjModel last;
  ASSERT_TRUE(readObj(dir + "/step_004.obj", last).ok());
  // Undo walks back one step at a time.
  ASSERT_TRUE(editor.undo());
  ASSERT_TRUE(waitForSolve(editor));
  EXPECT_NEAR(flow.currentEnergy(), flow.energies()[3], 1e-6 * w0);
}

TEST(FlowTool, TheScriptRunsStepsAndTheMinimalSurfaceTakesOne) {
  const std::string dir = tmpDir("flow-script");
  writeCap(dir + "/cap.obj", 12, 0.2);
  Editor editor(testSettings("", false));
  ASSERT_TRUE(editor.openMesh(dir + "/cap.obj").ok());
  const double w0 = editor.tool<FlowTool>()->currentEnergy();
  ASSERT_EQ(runScript(editor,
                      "flow 2 0.3\nexpect undo-depth == 2\nexpect willmore < " + std::to_string(0.6 * w0) + "\n", dir),
            "");
  editor.tool<FlowTool>()->minimalSurface();
  ASSERT_TRUE(waitUntilIdle(editor));
  editor.tick();
  EXPECT_LT(editor.tool<FlowTool>()->currentEnergy(), 1e-3 * w0);
  EXPECT_EQ(editor.undoDepth(), 3u);
}

} // namespace
} // namespace spin::app
