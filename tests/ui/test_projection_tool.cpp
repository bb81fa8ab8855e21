// The Projection panel: a similar copy projects back onto itself, a stretch (not conformal) comes back more
// conformal than the target, the blend moves between the spin transformation and the similarities' surface
// without a solve, a mismatched target is refused, and Apply sets the fitted rho as one undoable edit.

#include "tools/projection_tool.h"
#include "ui_test_util.h"

#include <Eigen/Geometry>

namespace spin::app {
namespace {

using namespace spin::app::testing;

/// The sphere's OBJ with its positions mapped by `map`.
void writeDeformed(const std::string& from, const std::string& to,
                   const std::function<Eigen::Vector3d(Eigen::Vector3d)>& map) {
  ObjModel model;
  ASSERT_TRUE(readObj(from, model).ok());
  std::vector<Eigen::Vector3d> positions = model.positions;
  for (Eigen::Vector3d& p : positions) p = map(p);
  ASSERT_TRUE(writeObj(to, model, positions).ok());
}

struct ProjectionFixture : ::testing::Test {
  void SetUp() override {
    dir = tmpDir(::testing::UnitTest::GetInstance()->current_test_info()->name());
    writeAssets(dir, 12);
    editor = std::make_unique<Editor>(testSettings("", false));
    ASSERT_TRUE(editor->openMesh(dir + "/sphere.obj").ok());
    tool = editor->tool<ProjectionTool>();
  }
  std::string dir;
  std::unique_ptr<Editor> editor;
  ProjectionTool* tool = nullptr;
};

TEST_F(ProjectionFixture, ASimilarCopyProjectsBackOntoItself) {
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  writeDeformed(dir + "/sphere.obj", dir + "/copy.obj",
                [&](Eigen::Vector3d p) { return Eigen::Vector3d(1.7 * (R * p) + Eigen::Vector3d(3, -1, 2)); });
  ASSERT_TRUE(tool->loadTarget(dir + "/copy.obj").ok());
  EXPECT_NEAR(tool->targetQMean(), 1.0, 1e-9);
  ASSERT_TRUE(tool->project(0.0).ok());
  ASSERT_TRUE(waitUntilIdle(*editor));
  editor->tick();
  ASSERT_TRUE(tool->projected()) << editor->lastSolveError();
  EXPECT_LT(tool->distance(), 1e-8);
  EXPECT_LT(editor->lastSolve().result.qMean - 1.0, 1e-8);
  const Eigen::MatrixX3d& target = *editor->document().target;
  EXPECT_LT((editor->document().deformed - target).cwiseAbs().maxCoeff(), 1e-7 * 1.7);
}

TEST_F(ProjectionFixture, AStretchComesBackMoreConformalAndTheBlendMovesWithoutASolve) {
  writeDeformed(dir + "/sphere.obj", dir + "/stretched.obj",
                [](Eigen::Vector3d p) { return Eigen::Vector3d(1.4 * p.x(), p.y(), 0.8 * p.z()); });
  ASSERT_TRUE(tool->loadTarget(dir + "/stretched.obj").ok());
  EXPECT_GT(tool->targetQMean(), 1.15);
  ASSERT_TRUE(tool->project(0.0).ok());
  ASSERT_TRUE(waitUntilIdle(*editor));
  editor->tick();
  ASSERT_TRUE(tool->projected());
  const double q0 = tool->resultQMean(), d0 = tool->distance();
  EXPECT_LT(q0, 1.0 + 0.5 * (tool->targetQMean() - 1.0));
  EXPECT_GT(d0, 1e-3);
  // Blend 1: the similarities' own surface: nearer the target, less conformal. No new solve: a reconstruction.
  tool->setBlend(1.0);
  ASSERT_TRUE(waitUntilIdle(*editor));
  editor->tick();
  EXPECT_EQ(editor->lastSolve().kind, SolveSummary::Kind::Reconstruction);
  EXPECT_LT(tool->distance(), d0);
  EXPECT_GT(tool->resultQMean(), q0);
  tool->setBlend(0.5);
  ASSERT_TRUE(waitUntilIdle(*editor));
  editor->tick();
  EXPECT_GT(tool->resultQMean(), q0);
  EXPECT_LT(tool->distance(), d0);

  const Eigen::VectorXd rho = editor->document().rho;
  ASSERT_TRUE(tool->applyRho().ok());
  EXPECT_NE(editor->document().rho, rho);
  ASSERT_TRUE(waitUntilIdle(*editor));
  EXPECT_EQ(editor->lastSolve().kind, SolveSummary::Kind::Solve);
  EXPECT_NEAR(editor->lastSolve().result.qMean, q0, 1e-6); // the spin transformation of the fitted rho
  ASSERT_TRUE(editor->undo());
  EXPECT_EQ(editor->document().rho, rho);
}

TEST_F(ProjectionFixture, AMeshWithOtherFacesIsRefused) {
  fs::create_directories(dir + "/other");
  writeAssets(dir + "/other", 10);
  const Status s = tool->loadTarget(dir + "/other/sphere.obj");
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message.find("needs a deformation of sphere.obj"), std::string::npos) << s.message;
  EXPECT_FALSE(tool->hasTarget());
}

TEST_F(ProjectionFixture, TheScriptProjectsAndExpectsItsNumbers) {
  writeDeformed(dir + "/sphere.obj", dir + "/stretched.obj",
                [](Eigen::Vector3d p) { return Eigen::Vector3d(1.3 * p.x(), p.y(), p.z()); });
  ASSERT_EQ(runScript(*editor,
                      "project stretched.obj 0.25\nexpect target-qmean > 1.1\nexpect qmean < 1.1\n"
                      "expect projection-distance < 0.1\nexport projected.obj\nproject-apply\nwait\n"
                      "expect undo-depth == 1\n",
                      dir, "p.txt"),
            "");
  EXPECT_TRUE(fs::exists(dir + "/projected.obj"));
}

} // namespace
} // namespace spin::app
