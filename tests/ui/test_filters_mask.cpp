// The Filters panel and the mask, headless: previews that Apply keeps as one undoable edit and Cancel takes back
// exactly, results equal to the core's filters, no refactorisation when only the amount moves, the mask keeping
// the faces outside it untouched, the mask in the history and in sessions.

#include "tools/brush_tool.h"
#include "tools/filters_tool.h"
#include "tools/mask_tool.h"
#include "tools/rho_source_tool.h"
#include "ui_test_util.h"

#include "spin/io/rho_source.h"
#include "spin/mesh/geometry.h"
#include "spin/solver/rho_filters.h"

namespace spin::app {
namespace {

using namespace spin::app::testing;

struct FilterFixture : ::testing::Test {
  void SetUp() override {
    dir = tmpDir(::testing::UnitTest::GetInstance()->current_test_info()->name());
    writeAssets(dir, 12);
    editor = std::make_unique<Editor>(testSettings("", /*autoSolve=*/false));
    ASSERT_TRUE(editor->openMesh(dir + "/sphere.obj").ok());
    ASSERT_TRUE(editor->tool<RhoSourceTool>()->loadImage(dir + "/rho.png", 5.0).ok());
    filters = editor->tool<FiltersTool>();
    mask = editor->tool<MaskTool>();
    ASSERT_NE(filters, nullptr);
    ASSERT_NE(mask, nullptr);
  }
  const Document& doc() const { return editor->document(); }
  std::string dir;
  std::unique_ptr<Editor> editor;
  FiltersTool* filters = nullptr;
  MaskTool* mask = nullptr;
};

FilterSettings lowPass(double time) {
  FilterSettings s;
  s.kind = FilterKind::LowPass;
  s.time = time;
  return s;
}

TEST_F(FilterFixture, LowPassPreviewEqualsTheCoreFilterAndApplyIsOneUndoStep) {
  const Eigen::VectorXd before = doc().rho;
  const std::size_t depth = editor->undoDepth();
  filters->preview(lowPass(0.02), /*live=*/true);
  EXPECT_TRUE(filters->previewing());
  ASSERT_TRUE(waitUntilIdle(*editor));
  RhoFilter reference(*doc().mesh);
  Eigen::VectorXd expected;
  ASSERT_TRUE(reference.lowPass(before, 0.02, expected).ok());
  EXPECT_EQ(doc().rho, expected); // the same arithmetic on the background thread
  // Heat diffusion keeps the area-weighted mean and lowers the Dirichlet energy.
  EXPECT_NEAR(areaWeightedMean(*doc().mesh, doc().rho), areaWeightedMean(*doc().mesh, before), 1e-12);
  EXPECT_LT(dirichletEnergy(*doc().mesh, doc().rho), 0.7 * dirichletEnergy(*doc().mesh, before));
  EXPECT_EQ(editor->undoDepth(), depth); // a preview is not in the history yet

  filters->apply();
  EXPECT_FALSE(filters->previewing());
  EXPECT_EQ(editor->undoDepth(), depth + 1);
  EXPECT_EQ(doc().rho, expected);
  ASSERT_TRUE(editor->undo());
  EXPECT_EQ(doc().rho, before); // exactly
}

TEST_F(FilterFixture, CancelRestoresRhoExactlyAndUndoDuringAPreviewCancelsIt) {
  const Eigen::VectorXd before = doc().rho;
  const bool dirty = doc().dirty;
  FilterSettings s;
  s.kind = FilterKind::Unsharp;
  s.time = 0.01;
  s.amount = 2.0;
  filters->preview(s, false);
  ASSERT_TRUE(waitUntilIdle(*editor));
  EXPECT_NE(doc().rho, before);
  filters->cancel();
  EXPECT_EQ(doc().rho, before);
  EXPECT_EQ(doc().dirty, dirty);

  s.kind = FilterKind::Invert;
  filters->preview(s, false);
  EXPECT_EQ(doc().rho, -before); // no low-pass needed: at once
  const std::size_t depth = editor->undoDepth();
  ASSERT_TRUE(editor->undo()); // takes the preview back, leaves the history alone
  EXPECT_FALSE(filters->previewing());
  EXPECT_EQ(doc().rho, before);
  EXPECT_EQ(editor->undoDepth(), depth);
}

// The amount of the unsharp mask moves without refactorising; a new T factorises once, and coming back to a T
// costs nothing (its low-pass is kept).
TEST_F(FilterFixture, MovingTheAmountNeverRefactorises) {
  const Eigen::VectorXd before = doc().rho;
  FilterSettings s;
  s.kind = FilterKind::Unsharp;
  s.time = 0.01;
  s.amount = 0.5;
  filters->preview(s, true);
  ASSERT_TRUE(waitUntilIdle(*editor));
  EXPECT_EQ(filters->factorizations(), 1);
  Eigen::VectorXd low;
  RhoFilter reference(*doc().mesh);
  ASSERT_TRUE(reference.lowPass(before, 0.01, low).ok());
  for (double amount : {1.0, 1.5, 3.0}) {
    s.amount = amount;
    filters->preview(s, true);
    EXPECT_FALSE(filters->computing()); // shown at once
    EXPECT_LT((doc().rho - (before + amount * (before - low))).cwiseAbs().maxCoeff(), 1e-12);
  }
  EXPECT_EQ(filters->factorizations(), 1);
  s.time = 0.02;
  filters->preview(s, true);
  ASSERT_TRUE(waitUntilIdle(*editor));
  EXPECT_EQ(filters->factorizations(), 2);
  s.time = 0.01;
  filters->preview(s, true);
  EXPECT_FALSE(filters->computing());
  EXPECT_LT((doc().rho - (before + 3.0 * (before - low))).cwiseAbs().maxCoeff(), 1e-12);
  filters->cancel();
  EXPECT_EQ(doc().rho, before);
}

TEST_F(FilterFixture, FiltersAndResetActOnlyInsideTheMask) {
  // Mask the northern half (z > 0) with a brushed edge: fill, then take the south away.
  mask->fill();
  Eigen::VectorXd m = doc().mask;
  const TriMesh& mesh = *doc().mesh;
  for (int f = 0; f < mesh.nFaces(); ++f) {
    const double z = (mesh.V(mesh.F(f, 0), 2) + mesh.V(mesh.F(f, 1), 2) + mesh.V(mesh.F(f, 2), 2)) / 3;
    m[f] = z > 0.2 ? 1.0 : z > 0 ? 0.5 : 0.0;
  }
  mask->clear();
  EXPECT_EQ(mask->maskedFaces(), 0);
  ASSERT_TRUE(editor->undo()); // the fill comes back
  EXPECT_EQ(mask->maskedFaces(), mesh.nFaces());
  mask->set(m); // the brush's job; here exactly as wanted
  const Eigen::VectorXd before = doc().rho;

  filters->preview(lowPass(0.05), false);
  ASSERT_TRUE(waitUntilIdle(*editor));
  filters->apply();
  Eigen::VectorXd low;
  RhoFilter reference(mesh);
  ASSERT_TRUE(reference.lowPass(before, 0.05, low).ok());
  int inside = 0;
  for (int f = 0; f < mesh.nFaces(); ++f) {
    EXPECT_NEAR(doc().rho[f], before[f] + m[f] * (low[f] - before[f]), 1e-12) << f;
    if (m[f] == 0) {
      EXPECT_EQ(doc().rho[f], before[f]) << f; // untouched outside
    }
    if (m[f] == 1 && std::abs(low[f] - before[f]) > 1e-3) ++inside;
  }
  EXPECT_GT(inside, 20); // and it did change inside

  const Eigen::VectorXd filtered = doc().rho;
  editor->tool<RhoSourceTool>()->reset(); // Reset with a mask: rho (1 - m)
  for (int f = 0; f < mesh.nFaces(); ++f) {
    EXPECT_EQ(doc().rho[f], filtered[f] * (1 - m[f]));
  }
  ASSERT_TRUE(editor->undo());
  EXPECT_EQ(doc().rho, filtered);
  EXPECT_EQ(doc().mask, m); // the mask stays through rho's edits and their undo
}

TEST_F(FilterFixture, TheMaskBrushPaintsAnUndoableMaskThatSessionsKeep) {
  editor->tool<BrushTool>()->brush().radius = 0.4;
  editor->tool<BrushTool>()->brush().strength = 1.0;
  editor->tool<BrushTool>()->brush().mode = BrushMode::Mask;
  const Eigen::VectorXd rho = doc().rho;
  ASSERT_TRUE(editor->tool<BrushTool>()->paintAtSurface(Eigen::Vector3d(0, 0, 1)));
  editor->tool<BrushTool>()->endStroke();
  const int painted = mask->maskedFaces();
  EXPECT_GT(painted, 5);
  EXPECT_LT(painted, doc().mesh->nFaces() / 2);
  EXPECT_EQ(doc().rho, rho); // the mask brush leaves rho alone
  EXPECT_LE(doc().mask.maxCoeff(), 1.0);
  EXPECT_GE(doc().mask.minCoeff(), 0.0);
  const Eigen::VectorXd m = doc().mask;
  ASSERT_TRUE(editor->saveSession(dir + "/masked.spinpaint").ok());
  ASSERT_TRUE(editor->undo());
  EXPECT_EQ(mask->maskedFaces(), 0);

  Editor reopened(testSettings("", false));
  ASSERT_TRUE(reopened.openSession(dir + "/masked.spinpaint").ok());
  EXPECT_EQ(reopened.document().mask, m); // exact doubles
  EXPECT_EQ(reopened.document().rho, rho);
}

// The acceptance of the Filters panel's script command: the same rho as `spinpaint-cli filter --lowpass`
// (here through the core filter it calls), and undo puts the rho file back byte for byte.
TEST_F(FilterFixture, ScriptedFilterMatchesTheCliFilterAndUndoRestoresTheFile) {
  ASSERT_EQ(runScript(*editor,
                      "export-rho before.txt\nfilter lowpass 0.01\nexport-rho after.txt\nundo\n"
                      "export-rho undone.txt\nfilter clamp -0.5 0.5\nexpect rho-max <= 0.5\n"
                      "expect rho-min >= -0.5\nfilter gain 2\nfilter invert\nexpect undo-depth == 4\n",
                      dir, "f.txt"),
            "");
  const auto read = [](const std::string& path) {
    std::ifstream in(path);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  EXPECT_EQ(read(dir + "/undone.txt"), read(dir + "/before.txt"));
  Eigen::VectorXd rho, filtered, expected;
  ASSERT_TRUE(rhoFromFile(dir + "/before.txt", doc().mesh->nFaces(), rho).ok());
  ASSERT_TRUE(rhoFromFile(dir + "/after.txt", doc().mesh->nFaces(), filtered).ok());
  RhoFilter reference(*doc().mesh);
  ASSERT_TRUE(reference.lowPass(rho, 0.01, expected).ok());
  EXPECT_LT((filtered - expected).cwiseAbs().maxCoeff(), 1e-12);
}

} // namespace
} // namespace spin::app
