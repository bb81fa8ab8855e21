// The paper's tools in a real window under Xvfb, driven by scripts: the Filters panel's low-pass gives the rho
// of `spinpaint-cli filter` (to 1e-12 per face) and undo gives the rho file back byte for byte; bumps,
// projection, the Willmore flow and the Dirac spectrum run one after another on the demo with their
// expectations checked by the script, and the window shows their panels. Skipped where xvfb-run is missing.

#include "window_test_util.h"

#include <gtest/gtest.h>
#include <stb_image.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <vector>

namespace {

namespace fs = std::filesystem;
const std::string kDir = std::string(SPIN_TEST_TMP_DIR) + "/tools_window";
const std::string kDemo = std::string(SPIN_SOURCE_DIR) + "/assets/demo";

int run(const std::string& cmd) {
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

int runScript(const std::string& name, const std::string& text) {
  std::ofstream(kDir + "/" + name) << text;
  return spin::test::runInXvfb("env LIBGL_ALWAYS_SOFTWARE=1 " + std::string(SPIN_EDITOR) +
                                   " --no-recent --no-autosave --size 1200x760 --script " + kDir + "/" + name,
                               kDir + "/" + name + ".log");
}

using spin::test::readText;

std::vector<double> readNumbers(const std::string& path) {
  std::vector<double> v;
  std::ifstream in(path);
  for (double x; in >> x;) v.push_back(x);
  return v;
}

class ToolsWindow : public spin::test::WindowTest {
protected:
  ToolsWindow() : WindowTest(kDir) {}
};

TEST_F(ToolsWindow, TheLowPassIsTheCliFilterAndUndoGivesTheFileBack) {
  ASSERT_EQ(runScript("filter.txt", "open " + kDemo + "/demo.obj\nrho-image " + kDemo +
                                        "/demo_rho.png\nwait\nexport-rho before.txt\npanel Filters on\n"
                                        "filter lowpass 0.01\nwait\nexport-rho after.txt\nwindow-screenshot "
                                        "filtered.png\nundo\nexport-rho undone.txt\n"),
            0)
      << readText(kDir + "/filter.txt.log");
  ASSERT_EQ(run(std::string(SPIN_CLI) + " filter " + kDemo + "/demo.obj --rho-image " + kDemo +
                "/demo_rho.png --lowpass 0.01 -o " + kDir + "/cli.txt > /dev/null"),
            0);
  const std::vector<double> editor = readNumbers(kDir + "/after.txt"), cli = readNumbers(kDir + "/cli.txt");
  ASSERT_EQ(editor.size(), 12288u);
  ASSERT_EQ(cli.size(), editor.size());
  double worst = 0;
  for (std::size_t f = 0; f < cli.size(); ++f) worst = std::max(worst, std::abs(editor[f] - cli[f]));
  EXPECT_LT(worst, 1e-12);
  EXPECT_NE(readText(kDir + "/after.txt"), readText(kDir + "/before.txt"));
  EXPECT_EQ(readText(kDir + "/undone.txt"), readText(kDir + "/before.txt")); // byte for byte
  // The window drew: the panels and the surface, not a blank frame.
  int w = 0, h = 0, c = 0;
  unsigned char* p = stbi_load((kDir + "/filtered.png").c_str(), &w, &h, &c, 3);
  ASSERT_TRUE(p);
  int bright = 0;
  for (int i = 0; i < w * h; ++i) bright += p[3 * i] + p[3 * i + 1] + p[3 * i + 2] > 300;
  stbi_image_free(p);
  EXPECT_EQ(w, 1200);
  EXPECT_GT(bright, w * h / 50);
}

TEST_F(ToolsWindow, BumpsProjectionFlowAndSpectrumRunOnTheDemo) {
  // A displacement image and a stretched copy of the demo (the projection's target).
  ASSERT_EQ(run(std::string(SPIN_CLI) + " generate bumps-image --resolution 256 -o " + kDir + "/bumps.png"), 0);
  {
    std::ifstream in(kDemo + "/demo.obj");
    std::ofstream out(kDir + "/stretched.obj");
    for (std::string line; std::getline(in, line);) {
      double x, y, z;
      if (line.rfind("v ", 0) == 0 && std::sscanf(line.c_str(), "v %lf %lf %lf", &x, &y, &z) == 3) {
        out << "v " << 1.4 * x << " " << y << " " << 0.85 * z << "\n";
      } else if (line.rfind("mtllib", 0) != 0) {
        out << line << "\n";
      }
    }
  }
  const std::string script = "open " + kDemo +
                             "/demo.obj\n"
                             "bump bumps.png 0.05 add\nwait\nexpect converged == 1\nexpect qmean < 1.05\n"
                             "expect undo-depth == 1\n"
                             "project stretched.obj 0\nexpect target-qmean > 1.3\nexpect qmean < 1.01\n"
                             "expect projection-distance > 0.13\n" // the CLI: 0.1436, Q_mean 1.00495
                             "project stretched.obj 1\nexpect projection-distance < 0.12\n" // 0.1076, 1.1008
                             "expect qmean > 1.05\n"
                             "project-apply\nwait\nexpect undo-depth == 2\n"
                             "reset\nflow 2 0.25\nexpect undo-depth == 5\n"
                             "panel \"Dirac spectrum\" on\nspectrum 6\nspectrum-select 2 1\nwait\n"
                             "export-spectrum spectrum.json\nexport sphere.obj\nwindow-screenshot tools.png\n";
  ASSERT_EQ(runScript("tools.txt", script), 0) << readText(kDir + "/tools.txt.log");
  EXPECT_NE(readText(kDir + "/spectrum.json").find("\"quaternionic\""), std::string::npos);
  EXPECT_TRUE(fs::exists(kDir + "/sphere.obj"));
  EXPECT_TRUE(fs::exists(kDir + "/tools.png"));
}

} // namespace
