// The Boundary tool in a real window under Xvfb: a scripted drag of a handle on the textured demo cap shows live
// previews during the drag and the converged surface after it, with the new edges meeting their targets in the
// exact mode (and reported in the soft one); and the paper's boundary figures, run in the editor from the scripts
// `spinpaint-cli validate` writes, give the numbers the CLI measured. Skipped where xvfb-run is missing.

#include "window_test_util.h"

#include <gtest/gtest.h>
#include <stb_image.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
const std::string kDir = std::string(SPIN_TEST_TMP_DIR) + "/boundary_window";
const std::string kDemo = std::string(SPIN_SOURCE_DIR) + "/assets/demo";

using spin::test::readText;

int runEditor(const std::string& script, const std::string& folder) {
  return spin::test::runInXvfb("cd '" + folder + "' && env LIBGL_ALWAYS_SOFTWARE=1 " + std::string(SPIN_EDITOR) +
                                   " --no-recent --no-autosave --size 1200x760 --script '" + script + "'",
                               script + ".log");
}

struct Image {
  int w = 0, h = 0;
  std::vector<unsigned char> rgb;
};

Image load(const std::string& path) {
  Image img;
  int c = 0;
  unsigned char* p = stbi_load(path.c_str(), &img.w, &img.h, &c, 3);
  if (p) img.rgb.assign(p, p + static_cast<std::size_t>(img.w) * img.h * 3), stbi_image_free(p);
  return img;
}

// Pixels that are not the background (its colour is the corner's).
int drawnPixels(const Image& img) {
  int n = 0;
  for (int i = 0; i < img.w * img.h; ++i) {
    int d = 0;
    for (int k = 0; k < 3; ++k) d += std::abs(img.rgb[3 * i + k] - img.rgb[k]);
    n += d > 30;
  }
  return n;
}

class BoundaryWindow : public spin::test::WindowTest {
protected:
  BoundaryWindow() : WindowTest(kDir) {}
};

TEST_F(BoundaryWindow, AScriptedDragShowsPreviewsThenTheConvergedSurface) {
  const std::string script = kDir + "/drag.txt";
  std::ofstream(script)
      << "open " << kDemo << "/demo_cap.obj\n"
      << "panel Boundary on\nboundary handles on\nboundary keep\nwait\n"
         "expect qmean < 1.000001\n" // kept tangents and rho = 0: the cap itself
         "boundary handle add 1 0 0\nboundary handle add -0.5 0 0.866\n"
         "boundary handle add -0.5 0 -0.866\nwait\nexpect boundary-handles == 3\n"
         "screenshot before.png\n"
         "boundary handle drag 1 twist " // the earlier 10-sample path, each step in three (in the surface: closable)
         "640 400 641 399 642 398 643 397 644 396.3 645 395.7 646 395 647.3 394 648.7 393 650 392 "
         "651 391.3 652 390.7 653 390 654 389.3 655 388.7 656 388 657.3 387 658.7 386 660 385 661 "
         "384.3 662 383.7 663 383 664 382.7 665 382.3 666 382 667.3 381.3 668.7 380.7 670 380\n"
         // A live preview landed during the drag, before the release's converged solve. The first one sets up and
         // factorises (the kept boundary at rho = 0 before it is the identity, answered without a factor), so how
         // many land is timing: under clang ASan 10 samples saw 1 twice in CI. 28 samples; at least one.
         "expect previews >= 1\n"
         "wait\nexpect converged == 1\nexpect qmax < 5\n"
         "expect boundary-edge-angle-max < 30\n" // soft: reported, not met exactly
         "screenshot after.png\nexport-tangents dragged.txt\nexport soft.obj\n"
         // Exact edges meet targets a closed rim can follow (turns of both signs: on the equator a
         // twist lifts the rim, and a lift of one sign cannot close).
         "boundary handle set 1 twist 10\nboundary handle set 2 twist -10\n"
         "boundary edges exact\nsolve\nwait\nexpect boundary-edge-angle-max < 0.05\n"
         "expect qmax < 5\nwindow-screenshot window.png\nundo\nundo\nundo\nwait\n"
         "expect boundary-handles == 3\nundo\nundo\nundo\nundo\nwait\nexpect qmean < 1.000001\n";
  ASSERT_EQ(runEditor(script, kDir), 0) << readText(script + ".log");
  const Image before = load(kDir + "/before.png"), after = load(kDir + "/after.png");
  ASSERT_GT(before.w, 0);
  ASSERT_EQ(before.w, after.w);
  EXPECT_GT(drawnPixels(before), before.w * before.h / 10); // the cap, not a blank frame
  int changed = 0;
  for (std::size_t i = 0; i < before.rgb.size(); i += 3) {
    int d = 0;
    for (int k = 0; k < 3; ++k) d += std::abs(before.rgb[i + k] - after.rgb[i + k]);
    changed += d > 40;
  }
  EXPECT_GT(changed, 2000) << "the drag did not move the surface";
  // The dragged targets: one line per boundary vertex of the cap (128), unit vectors.
  std::ifstream tangents(kDir + "/dragged.txt");
  int lines = 0;
  for (std::string line; std::getline(tangents, line);)
    if (!line.empty() && line[0] != '#') ++lines;
  EXPECT_EQ(lines, 128);
}

TEST_F(BoundaryWindow, ThePaperFiguresInTheEditorGiveTheCliNumbers) {
  const std::string dir = kDir + "/figures";
  fs::remove_all(dir);
  ASSERT_EQ(
      std::system((std::string(SPIN_CLI) + " validate --boundary-only -o " + dir + " > " + dir + ".log 2>&1").c_str()),
      0)
      << readText(dir + ".log");
  for (const char* figure : {"figure7", "figure16", "figure15", "figure17"}) {
    const std::string script = dir + "/" + figure + ".txt";
    ASSERT_TRUE(fs::exists(script)) << script;
    EXPECT_EQ(runEditor(script, dir), 0) << readText(script + ".log"); // the script's expects are the CLI's numbers
    const Image shot = load(dir + "/" + figure + ".png");
    EXPECT_GT(drawnPixels(shot), shot.w * shot.h / 20) << figure;
  }
}

} // namespace
