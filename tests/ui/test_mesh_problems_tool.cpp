// The Mesh problems panel: a mesh with problems opens and draws but neither paints nor solves; every problem is
// listed and a click outlines its faces and frames them; the repair is one undoable step (undo and redo swap the
// whole mesh, rho and mask come back), a session keeps the repair's options and makes it again on the file; a
// mesh of two parts solves part by part, and a stroke paints across parts.

#include "tools/brush_tool.h"
#include "tools/mesh_problems_tool.h"
#include "ui_test_util.h"

#include <chrono>
#include <filesystem>
#include <thread>

namespace spin::app {
namespace {

using namespace spin::app::testing;
namespace fs = std::filesystem;
const std::string kData = std::string(SPIN_SOURCE_DIR) + "/tests/data";

struct ProblemsFixture : ::testing::Test {
  void SetUp() override {
    dir = tmpDir(::testing::UnitTest::GetInstance()->current_test_info()->name());
    editor = std::make_unique<Editor>(testSettings("", true));
    tool = editor->tool<MeshProblemsTool>();
    ASSERT_TRUE(tool);
  }
  const Document& doc() const { return editor->document(); }
  std::string dir;
  std::unique_ptr<Editor> editor;
  MeshProblemsTool* tool = nullptr;
};

TEST_F(ProblemsFixture, AMeshWithProblemsOpensDrawsAndWaitsForARepair) {
  HeadlessImGui imgui;
  ASSERT_TRUE(editor->openMesh(kData + "/flipped_part.obj").ok());
  ASSERT_TRUE(doc().loaded());
  EXPECT_FALSE(doc().mesh->solvable());
  EXPECT_EQ(doc().mesh->problems.count(ProblemKind::InconsistentOrientation), 16);
  for (int i = 0; i < 3; ++i) headlessFrame(*editor, true); // the panel draws with its list
  EXPECT_EQ(editor->requestSolve(), 0u);                    // refused with a message
  EXPECT_FALSE(editor->solving());
  EXPECT_FALSE(editor->tool<BrushTool>()->paintAtSurface(Eigen::Vector3d(0.5, 0.5, 0))); // the brush waits too
  EXPECT_EQ(doc().rho.cwiseAbs().maxCoeff(), 0.0);

  // A click on an example: its faces outlined in red, the camera on them.
  const render::OrbitCamera before = editor->viewport().camera;
  ASSERT_TRUE(tool->show(0, 0));
  render::DrawOptions o;
  tool->decorate(o);
  ASSERT_TRUE(o.lines);
  EXPECT_EQ(o.lines->size(), 6u); // the two triangles of the edge, three sides each
  EXPECT_LT(editor->viewport().camera.distance, before.distance);
  EXPECT_FALSE(tool->show(0, 99));

  // Repair: one undoable step; undo gives the mesh as read back, redo the repaired one.
  ASSERT_TRUE(editor->repairMesh(RepairOptions()).ok());
  EXPECT_TRUE(doc().mesh->solvable());
  EXPECT_EQ(doc().repairReport.flippedFaces, 32);
  EXPECT_TRUE(editor->unsavedChanges());
  ASSERT_TRUE(waitForSolve(*editor));
  EXPECT_TRUE(doc().hasDeformed);
  tool->decorate(o = render::DrawOptions());
  EXPECT_FALSE(o.lines); // the outline belonged to the old mesh
  ASSERT_TRUE(editor->tool<BrushTool>()->paintAtSurface(Eigen::Vector3d(0.5, 0.5, 0)));
  editor->tool<BrushTool>()->endStroke();
  const Eigen::VectorXd painted = doc().rho;
  EXPECT_GT(painted.cwiseAbs().maxCoeff(), 0.0);
  ASSERT_TRUE(editor->undo()); // the stroke
  ASSERT_TRUE(editor->undo()); // the repair
  EXPECT_FALSE(doc().mesh->solvable());
  EXPECT_FALSE(doc().repair.has_value());
  ASSERT_TRUE(editor->redo());
  EXPECT_TRUE(doc().mesh->solvable());
  ASSERT_TRUE(editor->redo());
  EXPECT_EQ(doc().rho, painted);

  // The session keeps the repair: reopened, the file is repaired again and rho fits its faces.
  ASSERT_TRUE(editor->saveSession(dir + "/fixed.spinpaint").ok());
  auto other = std::make_unique<Editor>(testSettings("", false));
  ASSERT_TRUE(other->open(dir + "/fixed.spinpaint").ok());
  EXPECT_TRUE(other->document().mesh->solvable());
  ASSERT_TRUE(other->document().repair.has_value());
  EXPECT_EQ(other->document().rho, painted);
}

// The dialog's repair runs on the loading thread like an open: the document stays until it is ready.
TEST_F(ProblemsFixture, TheDialogsRepairRunsInTheBackground) {
  ASSERT_TRUE(editor->openMesh(kData + "/bowtie.obj").ok());
  ASSERT_TRUE(editor->repairMesh(RepairOptions(), true).ok());
  EXPECT_TRUE(editor->loading());
  EXPECT_FALSE(doc().mesh->solvable()); // not yet
  for (int i = 0; i < 20000 && editor->loading(); ++i) {
    editor->tick();
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  ASSERT_FALSE(editor->loading());
  EXPECT_TRUE(doc().mesh->solvable());
  EXPECT_EQ(doc().repairReport.splitVertices, 1);
  EXPECT_EQ(doc().mesh->nComponents, 2);
  EXPECT_EQ(doc().history.undoDepth(), 1u);
}

TEST_F(ProblemsFixture, TheRepairScriptAndItsQuantities) {
  const std::string err = runScript(*editor,
                                    "open " + kData +
                                        "/zero_area.obj\n"
                                        "expect solvable == 0\nexpect problems == 4\nexpect parts == 3\n"
                                        "repair\nexpect solvable == 1\nexpect problems == 0\nexpect faces == 200\n"
                                        "expect parts == 1\nwait\nexpect converged == 1\n"
                                        "undo\nexpect faces == 203\n"
                                        "open " +
                                        kData +
                                        "/two_parts.obj\nexpect parts == 2\n"
                                        "repair largest-part\nexpect parts == 1\n",
                                    dir);
  EXPECT_EQ(err, "");
  std::vector<ScriptCommand> commands;
  EXPECT_FALSE(parseScriptText("repair sideways\n", "bad.txt", editor->scriptTable(), commands).ok());
  EXPECT_FALSE(parseScriptText("repair min-part-faces -3\n", "bad.txt", editor->scriptTable(), commands).ok());
}

TEST_F(ProblemsFixture, TwoPartsSolvePartByPartAndAStrokePaintsBoth) {
  ASSERT_TRUE(editor->openMesh(kData + "/two_parts.obj").ok());
  EXPECT_TRUE(doc().mesh->solvable());
  EXPECT_EQ(doc().mesh->nComponents, 2);
  // One stroke from the top of the left sphere to the top of the right one.
  ASSERT_EQ(
      runScript(*editor, "brush radius 0.3 strength 0.5\nstroke surface -1.2 1 0  0 1.2 0  1.2 0.8 0\nwait\n", dir),
      "");
  double painted[2] = {0, 0};
  for (int f = 0; f < doc().mesh->nFaces(); ++f) painted[doc().mesh->faceComponent[f]] += std::abs(doc().rho[f]);
  EXPECT_GT(painted[0], 0.0);
  EXPECT_GT(painted[1], 0.0);
  ASSERT_TRUE(doc().hasDeformed);
  EXPECT_EQ(editor->lastSolve().result.parts.size(), 2u);
}

} // namespace
} // namespace spin::app
