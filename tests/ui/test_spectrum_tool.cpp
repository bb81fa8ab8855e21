// The Dirac spectrum explorer: on an icosahedral sphere the eigenvalues sit near the integers with the smooth
// sphere's multiplicities, the background computation can be cancelled, a Dirac sphere is shown as a
// reconstruction (blend 0 gives the original surface back), and the exported JSON has the CLI's keys and the
// core's numbers.

#include "tools/spectrum_tool.h"
#include "ui_test_util.h"

#include "spin/mesh/geometry.h"

#include <nlohmann/json.hpp>

namespace spin::app {
namespace {

using namespace spin::app::testing;

void writeIcosphere(const std::string& path, int n) {
  Eigen::MatrixX3d V;
  Eigen::MatrixX3i F;
  icosahedralSphere(n, V, F);
  ASSERT_TRUE(test_support::writeTrianglesObj(path, V, F).ok());
}

TEST(SpectrumTool, EigenvaluesSitAtTheIntegersAndTheSpheresAreReconstructions) {
  const std::string dir = tmpDir("spectrum");
  writeIcosphere(dir + "/ico.obj", 8); // 1280 faces
  Editor editor(testSettings("", false));
  ASSERT_TRUE(editor.openMesh(dir + "/ico.obj").ok());
  SpectrumTool& tool = *editor.tool<SpectrumTool>();
  ASSERT_EQ(runScript(editor, "spectrum 13\nexport-spectrum spectrum.json\nspectrum-select 1 0\n", dir, "s.txt"), "");
  ASSERT_NE(tool.spectrum(), nullptr);
  // By |gamma|: 0 (the constants), 1 twice, then 2 three times and -2 once, then 3 four times and -3 twice
  // (multiplicity n + 1 at n, n - 1 at -n; K ends where |gamma| does, so no cluster is cut).
  const std::vector<int> expected = {0, 1, 1, 2, 2, 2, -2, 3, 3, 3, 3, -3, -3};
  const std::vector<double>& g = tool.spectrum()->eigenvalues;
  ASSERT_EQ(g.size(), 13u);
  std::vector<int> nearest;
  for (double x : g) nearest.push_back(static_cast<int>(std::lround(x)));
  std::vector<int> a = nearest, b = expected;
  std::sort(a.begin(), a.end());
  std::sort(b.begin(), b.end());
  EXPECT_EQ(a, b);
  for (double x : g) {
    if (std::lround(x) == 0) continue;
    EXPECT_LT(std::abs(x - std::round(x)) / std::abs(std::round(x)), 0.03) << x;
  }
  // Blend 0: lambda = 1, the original surface (placed in its own frame).
  EXPECT_EQ(editor.lastSolve().kind, SolveSummary::Kind::Reconstruction);
  EXPECT_LT((editor.document().deformed - editor.document().mesh->V).cwiseAbs().maxCoeff(), 1e-9);
  // The sphere itself: a different surface, conformal to the original.
  ASSERT_TRUE(tool.select(3, 1.0).ok());
  ASSERT_TRUE(waitUntilIdle(editor));
  EXPECT_GT((editor.document().deformed - editor.document().mesh->V).norm(), 1e-2);
  // A negative eigenvalue's sphere comes out inside out: mirrored, it encloses positive volume, the same
  // amount (a reflection); without the mirror its volume is negative.
  int negative = -1;
  for (size_t i = 1; i < g.size(); ++i)
    if (g[i] < 0) negative = static_cast<int>(i);
  ASSERT_GT(negative, 0);
  tool.setRightSideOut(false);
  ASSERT_TRUE(tool.select(negative, 1.0).ok());
  ASSERT_TRUE(waitUntilIdle(editor));
  const double inside = enclosedVolume(editor.document().deformed, editor.document().mesh->F);
  EXPECT_FALSE(tool.mirrored());
  EXPECT_LT(inside, 0);
  tool.setRightSideOut(true);
  ASSERT_TRUE(tool.select(negative, 1.0).ok());
  ASSERT_TRUE(waitUntilIdle(editor));
  EXPECT_TRUE(tool.mirrored());
  EXPECT_NEAR(enclosedVolume(editor.document().deformed, editor.document().mesh->F), -inside, 1e-9 * -inside);
  // A positive eigenvalue's sphere is right side out as computed.
  int positive = -1;
  for (size_t i = g.size() - 1; i >= 1; --i)
    if (g[i] > 1.5) positive = static_cast<int>(i);
  ASSERT_GT(positive, 0);
  ASSERT_TRUE(tool.select(positive, 1.0).ok());
  ASSERT_TRUE(waitUntilIdle(editor));
  EXPECT_FALSE(tool.mirrored());
  EXPECT_GT(enclosedVolume(editor.document().deformed, editor.document().mesh->F), 0);
  // The JSON: the CLI's keys, the core's numbers.
  std::ifstream in(dir + "/spectrum.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  for (const char* key :
       {"command", "input", "count", "eigenvalues", "quaternionic", "residuals", "solves", "seconds", "vertices",
        "faces", "edges", "boundary_loops", "genus", "components", "euler_characteristic", "has_uv"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["count"].get<int>(), 13);
  EXPECT_EQ(j["eigenvalues"].size(), 52u);
  const DiracSpectrum direct = diracSpectrum(*editor.document().mesh, 13);
  for (std::size_t k = 0; k < g.size(); ++k) EXPECT_EQ(j["quaternionic"][k].get<double>(), direct.eigenvalues[k]);
}

TEST(SpectrumTool, AComputationCanBeCancelledAndOpenMeshesAreRefused) {
  const std::string dir = tmpDir("spectrum-cancel");
  writeIcosphere(dir + "/ico.obj", 40); // 32000 faces: the 60 eigenvalues take 7.7 s (the CLI, alone)
  Editor editor(testSettings("", false));
  ASSERT_TRUE(editor.openMesh(dir + "/ico.obj").ok());
  SpectrumTool& tool = *editor.tool<SpectrumTool>();
  ASSERT_TRUE(tool.compute(60).ok());
  EXPECT_TRUE(tool.computing());
  EXPECT_FALSE(tool.jobText().empty());
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  const auto t0 = std::chrono::steady_clock::now();
  tool.cancel();
  while (tool.computing() && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(10)) {
    editor.tick();
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  EXPECT_FALSE(tool.computing());
  // Well below the computation's own time, with room for a loaded machine (at 11520 faces, whose computation
  // takes 2.7 s, a cancel took 2.5 s once with the whole suite beside it on two cores).
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 5.0);
  EXPECT_EQ(tool.spectrum(), nullptr);
  EXPECT_TRUE(tool.failed());

  writeAssets(dir, 6);
  std::ofstream(dir + "/cap.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  ASSERT_TRUE(editor.openMesh(dir + "/cap.obj").ok());
  const Status s = tool.compute(5);
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message.find("closed mesh"), std::string::npos);
}

} // namespace
} // namespace spin::app
