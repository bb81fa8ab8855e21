// The editor in a real window under Xvfb: open -> solve -> view switch -> screenshot, checking that the pixels
// change as they should. Skipped (with a message) where xvfb-run is missing.

#include <gtest/gtest.h>
#include <stb_image.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <sys/wait.h>

namespace {

namespace fs = std::filesystem;
const std::string kDir = std::string(SPIN_TEST_TMP_DIR) + "/editor_window";
const std::string kDemo = std::string(SPIN_SOURCE_DIR) + "/assets/demo";

struct Shot {
  int w = 0, h = 0;
  std::vector<unsigned char> rgb;
  const unsigned char* at(int x, int y) const { return &rgb[(static_cast<size_t>(y) * w + x) * 3]; }
};

int runEditor(const std::string& args) {
  const std::string cmd = "xvfb-run -a -s '-screen 0 1280x800x24' env LIBGL_ALWAYS_SOFTWARE=1 " +
                          std::string(SPIN_EDITOR) + " --no-recent --size 1000x600 " + args + " > " + kDir +
                          "/log.txt 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

Shot load(const std::string& path) {
  Shot s;
  int c = 0;
  unsigned char* p = stbi_load(path.c_str(), &s.w, &s.h, &c, 3);
  if (p) s.rgb.assign(p, p + static_cast<size_t>(s.w) * s.h * 3), stbi_image_free(p);
  return s;
}

// Pixels of the central viewport that differ between two shots by more than a small amount.
int changedPixels(const Shot& a, const Shot& b) {
  int n = 0;
  for (int y = a.h / 5; y < a.h * 4 / 5; ++y)
    for (int x = a.w / 3; x < a.w * 2 / 3; ++x) {
      const unsigned char *p = a.at(x, y), *q = b.at(x, y);
      n += std::abs(p[0] - q[0]) + std::abs(p[1] - q[1]) + std::abs(p[2] - q[2]) > 24;
    }
  return n;
}

// Orange checker pixels (r well above b) in the central viewport.
int orangePixels(const Shot& s) {
  int n = 0;
  for (int y = s.h / 5; y < s.h * 4 / 5; ++y)
    for (int x = s.w / 3; x < s.w * 2 / 3; ++x) n += s.at(x, y)[0] > s.at(x, y)[2] + 80;
  return n;
}

TEST(EditorWindow, OpenSolveSwitchViewScreenshot) {
  if (std::system("command -v xvfb-run > /dev/null 2>&1") != 0) GTEST_SKIP() << "xvfb-run is not installed";
  fs::remove_all(kDir);
  fs::create_directories(kDir);
  const std::string mesh = kDemo + "/demo.obj", rho = kDemo + "/demo_rho.png";
  // 1. Open: the textured demo, the original surface.
  ASSERT_EQ(runEditor(mesh + " --view texture --screenshot " + kDir + "/open.png --frames 5"), 0);
  // 2. Solve: the deformed surface replaces it.
  ASSERT_EQ(runEditor(mesh + " --rho-image " + rho + " --solve --view texture --screenshot " + kDir + "/solved.png"),
            0);
  // 3. Switch the view to the checker.
  ASSERT_EQ(runEditor(mesh + " --rho-image " + rho + " --solve --view checker --screenshot " + kDir + "/checker.png"),
            0);
  const Shot open = load(kDir + "/open.png"), solved = load(kDir + "/solved.png"),
             checker = load(kDir + "/checker.png");
  ASSERT_GT(open.w, 0) << "no screenshot";
  ASSERT_EQ(open.w, solved.w);
  ASSERT_EQ(open.w, checker.w);
  // Not blank: the texture (blue-green graticule) covers the middle of the viewport.
  int textured = 0;
  for (int y = open.h / 3; y < open.h * 2 / 3; ++y)
    for (int x = open.w * 2 / 5; x < open.w * 3 / 5; ++x) textured += open.at(x, y)[2] > open.at(x, y)[0] + 30;
  EXPECT_GT(textured, open.w * open.h / 60);
  EXPECT_GT(changedPixels(open, solved), 2000); // the solve moved the surface
  EXPECT_LT(orangePixels(solved), 50);          // still the texture view
  EXPECT_GT(orangePixels(checker), 5000);       // the checker view shows its orange squares
  // A bad mesh fails with a message and a non-zero exit, without a crash.
  {
    FILE* f = std::fopen((kDir + "/bad.obj").c_str(), "w");
    std::fputs("v 0 0 0\nf 1 2 3\n", f);
    std::fclose(f);
  }
  EXPECT_EQ(runEditor(kDir + "/bad.obj --screenshot " + kDir + "/bad.png --frames 3"), 1);
}

} // namespace
