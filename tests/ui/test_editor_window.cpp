// The editor in a real window under Xvfb: open -> solve -> view switch -> screenshot, checking that the pixels
// change as they should. Skipped (with a message) where xvfb-run is missing (WindowTest).

#include "spin/io/demo_assets.h"
#include "spin/io/image.h"
#include "spin/io/obj_io.h"
#include "window_test_util.h"

#include <Eigen/Geometry>
#include <gtest/gtest.h>
#include <stb_image.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <thread>

namespace {

namespace fs = std::filesystem;
const std::string kDir = std::string(SPIN_TEST_TMP_DIR) + "/editor_window";
const std::string kDemo = std::string(SPIN_SOURCE_DIR) + "/assets/demo";

struct Shot {
  int w = 0, h = 0;
  std::vector<unsigned char> rgb;
  const unsigned char* at(int x, int y) const { return &rgb[(static_cast<size_t>(y) * w + x) * 3]; }
};

using spin::test::readText;

class EditorWindow : public spin::test::WindowTest {};

int runEditor(const std::string& args, const std::string& env = "") {
  return spin::test::runInXvfb("env LIBGL_ALWAYS_SOFTWARE=1 " + env + " " + std::string(SPIN_EDITOR) +
                                   " --no-recent --size 1000x600 " + args,
                               kDir + "/log.txt");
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

TEST_F(EditorWindow, OpenSolveSwitchViewScreenshot) {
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

// The positions of every `v` of an OBJ.
Eigen::MatrixX3d positionsOf(const std::string& path) {
  spin::ObjModel model;
  EXPECT_TRUE(spin::readObj(path, model).ok()) << path;
  Eigen::MatrixX3d P(model.positions.size(), 3);
  for (std::size_t i = 0; i < model.positions.size(); ++i) P.row(static_cast<int>(i)) = model.positions[i].transpose();
  return P;
}

// `spinpaint --script`: a stroke along the surface of the demo, the solve, exports, undo, and a session that
// reopens to the same surface. The exported mesh changes where painted and, up to a similarity, stays put far
// away; undo restores rho exactly.
TEST_F(EditorWindow, ScriptedStrokesOnTheDemo) {
  const std::string dir = kDir + "/script";
  fs::remove_all(dir);
  fs::create_directories(dir);
  {
    std::ofstream(dir + "/paint.txt") << "# a ridge over the top of the demo sphere\n"
                                         "open \"" +
                                             kDemo +
                                             "/demo.obj\"\n"
                                             "brush radius 0.25 strength 0.4 spacing 0.25 falloff smooth\n"
                                             "export-rho before.txt\n"
                                             "stroke surface 0 0.85 0.5  0 1 0  0 0.85 -0.5\n"
                                             "wait\n"
                                             "expect converged == 1\n"
                                             "expect qmean < 1.1\n"
                                             "expect undo-depth == 1\n"
                                             "export painted.obj\n"
                                             "export-rho painted.txt\n"
                                             "save-session work.spinpaint\n"
                                             "undo\n"
                                             "wait\n"
                                             "export-rho undone.txt\n"
                                             "expect redo-depth == 1\n"
                                             "surface original\n"
                                             "brush mode lower\n"
                                             "stroke screen 480 290 530 300\n" // across the middle of the view
                                             "wait\n"
                                             "expect rho-min < -0.1\n"
                                             "expect rho-max == 0\n"
                                             "quit\n";
    std::ofstream(dir + "/reopen.txt") << "open work.spinpaint\nwait\nexpect converged == 1\nexport reopened.obj\n";
  }
  ASSERT_EQ(runEditor("--no-autosave --script " + dir + "/paint.txt"), 0) << readText(kDir + "/log.txt");
  EXPECT_EQ(readText(dir + "/undone.txt"), readText(dir + "/before.txt")); // undo restores rho exactly
  // The export is self-contained: its MTL and the texture beside it.
  EXPECT_NE(readText(dir + "/painted.mtl").find("map_Kd painted_demo_texture.png"), std::string::npos);
  EXPECT_EQ(readText(dir + "/painted_demo_texture.png"), readText(kDemo + "/demo_texture.png"));

  const Eigen::MatrixX3d original = positionsOf(kDemo + "/demo.obj"), painted = positionsOf(dir + "/painted.obj");
  ASSERT_EQ(original.rows(), painted.rows());
  ASSERT_GT(original.rows(), 1000);
  // Distance of each vertex from the stroke (the arc through (0, 1, 0) in the plane x = 0).
  std::vector<int> near, far;
  for (int i = 0; i < original.rows(); ++i) {
    const Eigen::Vector3d p = original.row(i).transpose();
    const double toPlane = std::abs(p.x()), alongArc = std::abs(std::atan2(p.z(), p.y()));
    const double d = p.y() > 0 && alongArc < 0.6 ? toPlane : 2.0;
    if (d < 0.1) near.push_back(i);
    if (p.y() < -0.3) far.push_back(i); // the far half: rho is 0 there
  }
  ASSERT_GT(near.size(), 20u);
  ASSERT_GT(far.size(), 1000u);
  // The best similarity of the far part (Umeyama) leaves it in place; the painted part moved off it.
  Eigen::Matrix3Xd a(3, far.size()), b(3, far.size());
  for (std::size_t k = 0; k < far.size(); ++k)
    a.col(static_cast<int>(k)) = original.row(far[k]).transpose(),
    b.col(static_cast<int>(k)) = painted.row(far[k]).transpose();
  const Eigen::Matrix4d T = Eigen::umeyama(a, b, true);
  const double scale = std::cbrt(T.topLeftCorner<3, 3>().determinant());
  auto misfit = [&](int i) {
    const Eigen::Vector3d p = original.row(i).transpose();
    return ((T.topLeftCorner<3, 3>() * p + T.topRightCorner<3, 1>()) - painted.row(i).transpose()).norm() / scale;
  };
  double farMax = 0, nearMean = 0;
  for (int i : far) farMax = std::max(farMax, misfit(i));
  for (int i : near) nearMean += misfit(i) / static_cast<double>(near.size());
  EXPECT_LT(farMax, 0.03);         // 3 % of the radius (measured 1.7 %): the far half keeps its shape
  EXPECT_GT(nearMean, 5 * farMax); // the painted part changed
  EXPECT_GT(nearMean, 0.03);
  std::printf("far misfit max %.4g, near misfit mean %.4g (radius 1)\n", farMax, nearMean);

  // The session reopens to the same surface.
  ASSERT_EQ(runEditor("--no-autosave --script " + dir + "/reopen.txt"), 0) << readText(kDir + "/log.txt");
  const Eigen::MatrixX3d reopened = positionsOf(dir + "/reopened.obj");
  ASSERT_EQ(reopened.rows(), painted.rows());
  EXPECT_LT((reopened - painted).cwiseAbs().maxCoeff(), 1e-7);
}

// The command line applies to what it opens: a rho image given with a mesh is part of opening it (no undo step,
// nothing unsaved), and --view and --side-by-side win over a session's own display.
TEST_F(EditorWindow, TheCommandLineAppliesToWhatItOpens) {
  const std::string dir = kDir + "/command_line";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir + "/first.txt") << "wait\nexpect undo-depth == 0\nexpect unsaved == 0\nexpect rho-nonzero > 1000\n"
                                       "save-session work.spinpaint\n";
  ASSERT_EQ(runEditor("--no-autosave --view texture --rho-image " + kDemo + "/demo_rho.png " + kDemo +
                      "/demo.obj --script " + dir + "/first.txt"),
            0)
      << readText(kDir + "/log.txt");
  ASSERT_NE(readText(dir + "/work.spinpaint").find("\"view\": \"texture\""), std::string::npos);
  std::ofstream(dir + "/second.txt") << "wait\nexpect unsaved == 0\nsave-session again.spinpaint\n";
  ASSERT_EQ(runEditor("--no-autosave --view checker --side-by-side " + dir + "/work.spinpaint --script " + dir +
                      "/second.txt"),
            0)
      << readText(kDir + "/log.txt");
  const std::string again = readText(dir + "/again.spinpaint");
  EXPECT_NE(again.find("\"view\": \"checker\""), std::string::npos) << again.substr(0, 2000);
  EXPECT_NE(again.find("\"surface\": 2"), std::string::npos);
}

// A bad script fails before the window opens (exit 2, FILE:LINE); a failing command or expectation exits 1 with
// its line.
TEST_F(EditorWindow, ScriptErrorsNameTheirLine) {
  const std::string dir = kDir + "/script_errors";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir + "/syntax.txt") << "open x.obj\nbrush radius fast\n";
  EXPECT_EQ(runEditor("--no-autosave --script " + dir + "/syntax.txt"), 2);
  EXPECT_NE(readText(kDir + "/log.txt").find("syntax.txt:2: radius is not a number"), std::string::npos)
      << readText(kDir + "/log.txt");
  std::ofstream(dir + "/expect.txt") << "open \"" + kDemo +
                                            "/demo.obj\"\nsolve\nwait\nexpect qmean > 2\nexport never.obj\n";
  EXPECT_EQ(runEditor("--no-autosave --script " + dir + "/expect.txt"), 1);
  EXPECT_NE(readText(kDir + "/log.txt").find("expect.txt:4: expect: qmean is 1"), std::string::npos)
      << readText(kDir + "/log.txt");
  EXPECT_FALSE(fs::exists(dir + "/never.obj")); // nothing after the failure ran
  std::ofstream(dir + "/missing.txt") << "open gone.obj\n";
  EXPECT_EQ(runEditor("--no-autosave --script " + dir + "/missing.txt"), 1);
  EXPECT_NE(readText(kDir + "/log.txt").find("missing.txt:1: open:"), std::string::npos) << readText(kDir + "/log.txt");
}

// Autosave survives a killed process: the editor paints, autosaves and is killed with SIGKILL; the next start
// with --recover brings back the same rho as unsaved work.
TEST_F(EditorWindow, AutosaveRecoveryAfterAKilledProcess) {
  const std::string dir = kDir + "/recovery";
  fs::remove_all(dir);
  fs::create_directories(dir + "/config");
  const std::string config = dir + "/config";
  std::string recovery; // recovery-PID.spinpaint: one per running editor
  std::ofstream(dir + "/paint.txt") << "open \"" + kDemo +
                                           "/demo.obj\"\n"
                                           "brush radius 0.3 strength 0.5\n"
                                           "stroke surface 1 0 0  0.8 0.6 0\n"
                                           "export-rho painted.txt\n"
                                           "sleep 600\n"; // autosaved after 1 s, killed while it sleeps
  std::ofstream(dir + "/check.txt") << "expect unsaved == 1\nexport-rho recovered.txt\nquit\n";
  const std::string pidFile = dir + "/pid";
  const std::string cmd = "(xvfb-run -a -s '-screen 0 1280x800x24' sh -c 'XDG_CONFIG_HOME=" + config +
                          " LIBGL_ALWAYS_SOFTWARE=1 \"" + std::string(SPIN_EDITOR) +
                          "\" --no-recent --size 1000x600 --autosave-seconds 1 --script " + dir +
                          "/paint.txt & echo $! > " + pidFile + "; wait' > " + dir + "/log.txt 2>&1 &)";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  const auto t0 = std::chrono::steady_clock::now();
  while (std::atoi(readText(pidFile).c_str()) <= 0 && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(60))
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  const int pid = std::atoi(readText(pidFile).c_str());
  ASSERT_GT(pid, 0);
  recovery = config + "/spinpaint/recovery-" + std::to_string(pid) + ".spinpaint";
  while (!(fs::exists(recovery) && fs::exists(dir + "/painted.txt")) &&
         std::chrono::steady_clock::now() - t0 < std::chrono::seconds(120))
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  ASSERT_TRUE(fs::exists(recovery)) << readText(dir + "/log.txt");
  ASSERT_EQ(::kill(pid, SIGKILL), 0);
  while (::kill(pid, 0) == 0 && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(150))
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ASSERT_TRUE(fs::exists(recovery)); // a crash leaves it
  ASSERT_EQ(runEditor("--recover --script " + dir + "/check.txt", "XDG_CONFIG_HOME=" + config), 0)
      << readText(kDir + "/log.txt");
  EXPECT_EQ(readText(dir + "/recovered.txt"), readText(dir + "/painted.txt"));
  // The recovered work became the new run's, whose clean exit removed it: nothing is offered again.
  EXPECT_FALSE(fs::exists(recovery));
  for (const auto& e : fs::directory_iterator(config + "/spinpaint"))
    EXPECT_NE(e.path().extension(), ".spinpaint") << e.path();
  EXPECT_NE(readText(dir + "/painted.txt").find_first_not_of("0\n"), std::string::npos); // something was painted
}

} // namespace

// Ctrl+Q during a set-up or a factorisation (neither can be interrupted inside CHOLMOD) must not wait for it:
// quitting finishes every file and ends the process without waiting for the solver, so a quit during the solve
// takes a small part of what waiting for the solve takes. Each run's own open is measured too (a run that only
// opens and quits) and taken off.
TEST_F(EditorWindow, QuittingDuringASolveDoesNotWaitForIt) {
  const std::string dir = kDir + "/quit";
  fs::remove_all(dir);
  fs::create_directories(dir);
  ASSERT_TRUE(spin::writeDemoAssets(dir, 140).ok()); // 235k faces: a set-up and solve of a few seconds
  const std::string args = "--no-autosave \"" + dir + "/demo.obj\" --rho-image \"" + dir + "/demo_rho.png\" --script ";
  const auto timed = [&](const std::string& name, const std::string& script) {
    std::ofstream(dir + "/" + name) << script;
    const auto t0 = std::chrono::steady_clock::now();
    EXPECT_EQ(runEditor(args + "\"" + dir + "/" + name + "\""), 0) << readText(kDir + "/log.txt");
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  const double open = timed("open.txt", "quit\n");
  const double quit = timed("quit.txt", "solve\nsleep 0.2\nquit\n") - 0.2;
  const double full = timed("full.txt", "solve\nwait\nexpect converged == 1\nquit\n");
  std::printf("  open and quit %.2f s; quit during the solve %.2f s; the solve waited for %.2f s\n", open, quit, full);
  ASSERT_GT(full - open, 1.0) << "the solve is too short to tell";
  // A script steps once a frame, and frames are paced while a solve runs (at most 0.25 s apart in a script).
  EXPECT_LT(quit - open, 0.5 * (full - open));
}
