// Real files in a real window under Xvfb: a model of two parts and two materials (one textured, one Kd only)
// is drawn with both and solves part by part; its export copies the texture and keeps both materials; a mesh with
// problems opens, draws, reports them, and after `repair` solves and exports an OBJ that says what was repaired.
// Skipped where xvfb-run is missing.

#include "window_test_util.h"

#include "spin/io/obj_io.h"

#include <gtest/gtest.h>
#include <stb_image.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;
const std::string kDir = std::string(SPIN_TEST_TMP_DIR) + "/problems_window";
const std::string kData = std::string(SPIN_SOURCE_DIR) + "/tests/data";

int runEditor(const std::string& script) {
  return spin::test::runInXvfb("cd '" + kDir + "' && env LIBGL_ALWAYS_SOFTWARE=1 " + std::string(SPIN_EDITOR) +
                                   " --no-recent --no-autosave --size 1000x700 --script '" + script + "'",
                               script + ".log");
}

using spin::test::readText;

class ProblemsWindow : public spin::test::WindowTest {
protected:
  ProblemsWindow() : WindowTest(kDir) {}
};

TEST_F(ProblemsWindow, TwoMaterialsDrawSolveAndExport) {
  const std::string script = kDir + "/two.txt";
  fs::remove_all(kDir + "/out");
  fs::create_directories(kDir + "/out");
  std::ofstream(script) << "open " << kData << "/two_parts.obj\nexpect parts == 2\nexpect solvable == 1\n"
                        << "surface original\nview texture\ncamera azimuth 0 elevation 0\nframe\n"
                        << "screenshot two.png 400x300\nsolve\nwait\nexpect converged == 1\nexport out/two.obj\n";
  ASSERT_EQ(runEditor(script), 0) << readText(script + ".log");
  int w = 0, h = 0, c = 0;
  unsigned char* p = stbi_load((kDir + "/two.png").c_str(), &w, &h, &c, 3);
  ASSERT_TRUE(p);
  int red = 0, yellow = 0, blue = 0;
  for (int i = 0; i < w * h; ++i) {
    const unsigned char* q = p + 3 * i;
    red += q[0] > 120 && q[1] < 60 && q[2] < 60;
    yellow += q[0] > 120 && q[1] > 100 && q[2] < 60;
    blue += q[2] > 120 && q[0] < 80 && q[2] > q[1] + 40;
  }
  stbi_image_free(p);
  EXPECT_GT(red, 200);
  EXPECT_GT(yellow, 200);
  EXPECT_GT(blue, 1000);
  // The export: the texture copied beside it, both materials and their Kd kept.
  spin::ObjModel out;
  ASSERT_TRUE(spin::readObj(kDir + "/out/two.obj", out).ok());
  ASSERT_EQ(out.materialNames.size(), 2u);
  EXPECT_FALSE(out.diffuseTextures[0].empty());
  EXPECT_EQ(fs::path(out.diffuseTextures[0]).parent_path(), fs::path(kDir + "/out"));
  EXPECT_TRUE(fs::is_regular_file(out.diffuseTextures[0]));
  EXPECT_NEAR(out.diffuseColors[1].z(), 0.9, 1e-9);
}

TEST_F(ProblemsWindow, AMeshWithProblemsOpensAndRepairs) {
  const std::string script = kDir + "/repair.txt";
  std::ofstream(script) << "open " << kData << "/zero_area.obj\nexpect solvable == 0\nexpect problems == 4\n"
                        << "panel \"Mesh problems\" on\nwindow-screenshot problems.png\n"
                        << "repair\nexpect solvable == 1\nwait\nexpect converged == 1\nexport repaired.obj\n"
                        << "undo\nexpect problems == 4\n";
  ASSERT_EQ(runEditor(script), 0) << readText(script + ".log");
  EXPECT_NE(readText(kDir + "/repaired.obj").find("# Repaired by SpinPaint:"), std::string::npos);
  EXPECT_NE(readText(kDir + "/repaired.obj").find("dropped 2 zero-area triangles"), std::string::npos);
  EXPECT_TRUE(fs::is_regular_file(kDir + "/problems.png"));
}

} // namespace
