// The editor's sessions without a window: a saved session reopens to the same result, a malformed one changes
// nothing, and the autosave's recovery files survive a crash and a second editor.
#include "file_dialog.h"
#include "script.h"
#include "tools/brush_tool.h"
#include "tools/rho_source_tool.h"
#include "ui_test_util.h"

#include <sys/wait.h>
#include <unistd.h>

#include "spin/io/demo_assets.h"
#include "spin/io/obj_io.h"
#include "spin/io/rho_source.h"
#include "spin/mesh/primitives.h"

#include <gtest/gtest.h>
#include <imgui.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <thread>

namespace spin::app {
namespace {

namespace fs = std::filesystem;
using namespace spin::app::testing;

// Sessions: what was painted, the gain, the brush, the solver and the camera come back exactly, and the solve
// of the reopened session gives the same surface. Malformed sessions get a message and change nothing.
TEST(Editor, SessionRoundTripRestoresTheSameResult) {
  const std::string dir = tmpDir("session");
  writeAssets(dir);
  Eigen::VectorXd rho;
  Eigen::MatrixX3d deformed;
  {
    Editor editor(testSettings());
    ASSERT_TRUE(editor.openMesh(dir + "/sphere.obj").ok());
    editor.tool<BrushTool>()->brush().radius = 0.4;
    editor.tool<BrushTool>()->brush().strength = 1.25;
    editor.tool<BrushTool>()->brush().falloff = Falloff::Linear;
    editor.tool<BrushTool>()->brush().mirror[1] = true;
    ASSERT_TRUE(editor.tool<BrushTool>()->paintAtSurface(Eigen::Vector3d(0, 0, 1)));
    ASSERT_TRUE(editor.tool<BrushTool>()->paintAtSurface(Eigen::Vector3d(0.3, 0, 0.95)));
    editor.tool<BrushTool>()->endStroke();
    ASSERT_TRUE(editor.tool<RhoSourceTool>()->setGain(1.5).ok());
    editor.camera().azimuth = 71.5f;
    editor.solveOptions().tolerance = 1e-11;
    editor.solveOptions().boundaryTangent = BoundaryTangent::Outgoing; // the boundary's settings too
    editor.solveOptions().exactBoundaryEdges = true;
    editor.solveOptions().boundaryEdgeWeight = 7.0;
    ASSERT_TRUE(waitForSolve(editor));
    ASSERT_TRUE(editor.document().hasDeformed);
    EXPECT_TRUE(editor.unsavedChanges());
    EXPECT_EQ(editor.windowTitle().rfind("* ", 0), 0u); // the title says so
    ASSERT_TRUE(editor.saveSession(dir + "/work.spinpaint").ok());
    EXPECT_FALSE(editor.unsavedChanges());
    rho = editor.document().rho;
    deformed = editor.document().deformed;
    EXPECT_GT(rho.maxCoeff(), 0.5);
  }
  Editor editor(testSettings());
  ASSERT_TRUE(editor.openSession(dir + "/work.spinpaint").ok());
  EXPECT_EQ(editor.document().rho, rho); // exact doubles
  EXPECT_EQ(editor.rhoGain(), 1.5);
  EXPECT_EQ(editor.tool<BrushTool>()->brush().radius, 0.4);
  EXPECT_EQ(editor.tool<BrushTool>()->brush().strength, 1.25);
  EXPECT_EQ(editor.tool<BrushTool>()->brush().falloff, Falloff::Linear);
  EXPECT_TRUE(editor.tool<BrushTool>()->brush().mirror[1]);
  EXPECT_EQ(editor.camera().azimuth, 71.5f);
  EXPECT_EQ(editor.solveOptions().tolerance, 1e-11);
  EXPECT_EQ(editor.solveOptions().boundaryTangent, BoundaryTangent::Outgoing);
  EXPECT_TRUE(editor.solveOptions().exactBoundaryEdges);
  EXPECT_EQ(editor.solveOptions().boundaryEdgeWeight, 7.0);
  EXPECT_FALSE(editor.unsavedChanges());
  ASSERT_TRUE(waitForSolve(editor));
  ASSERT_TRUE(editor.document().hasDeformed);
  EXPECT_LT((editor.document().deformed - deformed).cwiseAbs().maxCoeff(), 1e-8);

  // Hostile or stale sessions: each a clear message, and the open session stays.
  const std::string good = [&] {
    std::ifstream in(dir + "/work.spinpaint");
    return std::string(std::istreambuf_iterator<char>(in), {});
  }();
  auto variant = [&](const std::string& name, const std::string& from, const std::string& to) {
    std::string text = good;
    EXPECT_NE(text.find(from), std::string::npos) << from;
    for (std::size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size()))
      text.replace(at, from.size(), to);
    std::ofstream(dir + "/" + name) << text;
    return dir + "/" + name;
  };
  const std::vector<std::pair<std::string, std::string>> bad = {
      {variant("truncated.spinpaint", good.substr(good.size() / 2), ""), "JSON"},
      {variant("faces.spinpaint", "\"mesh_faces\":", "\"mesh_faces\": 7, \"x\":"), "rho"},
      {variant("nan.spinpaint", "\"rho\": [", "\"rho\": [\"a\","), "rho"},
      {variant("gain.spinpaint", "\"rho_gain\":", "\"rho_gain\": 1e300, \"y\":"), "rho_gain"},
      {variant("mode.spinpaint", "\"mode\": \"raise\"", "\"mode\": \"explode\""), "brush.mode"},
      {variant("mesh.spinpaint", "sphere.obj", "gone.obj"), "gone.obj"}, // both the relative and absolute path
      {variant("version.spinpaint", "\"version\": 2", "\"version\": 99"), "newer"},
      // Found by fuzzing: a number outside double range and a value of the wrong type once aborted the editor.
      {variant("overflow.spinpaint", "\"rho_gain\":", "\"rho_gain\": 1e400, \"y\":"), "JSON"},
      {variant("format.spinpaint", "\"format\": \"spinpaint-session\"", "\"format\": 7"), "not a SpinPaint session"}};
  for (const auto& [path, expected] : bad) {
    const Status s = editor.openSession(path);
    EXPECT_FALSE(s.ok()) << path;
    EXPECT_NE(s.message.find(expected), std::string::npos) << s.message;
    EXPECT_EQ(editor.document().rho, rho) << path;
    EXPECT_EQ(fileName(editor.sessionPath()), "work.spinpaint");
  }
}

// Autosave: an edit reaches the recovery file; a later editor finds it, offers it, and recovers the same rho as
// unsaved work. A clean exit removes the file.
TEST(Editor, AutosaveWritesARecoveryFileThatALaterRunRecovers) {
  const std::string dir = tmpDir("recovery");
  writeAssets(dir);
  const std::string recovery = dir + "/recovery" + kSessionExtension;
  const std::string kept = dir + "/kept" + kSessionExtension;
  Eigen::VectorXd rho;
  {
    EditorSettings settings = testSettings("", false, recovery);
    settings.autosaveSeconds = 0; // due at once
    Editor editor(settings);
    ASSERT_TRUE(editor.openMesh(dir + "/sphere.obj").ok());
    editor.tick();
    EXPECT_FALSE(fs::exists(recovery)); // nothing unsaved yet
    ASSERT_TRUE(editor.tool<BrushTool>()->paintAtSurface(Eigen::Vector3d(0, 1, 0)));
    editor.tool<BrushTool>()->endStroke();
    editor.tick(); // the autosave is written on a background thread
    for (int i = 0; i < 5000 && editor.autosaving(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    editor.tick();
    ASSERT_TRUE(fs::exists(recovery));
    rho = editor.document().rho;
    fs::copy_file(recovery, kept); // what a crash would have left
  }
  EXPECT_FALSE(fs::exists(recovery)); // the clean exit removed it
  {
    // "Later": the file stays, and this run autosaves to a file of its own, never over it.
    const std::string before = [&] {
      std::ifstream in(kept);
      return std::string(std::istreambuf_iterator<char>(in), {});
    }();
    EditorSettings settings = testSettings("", false, kept);
    settings.autosaveSeconds = 0;
    Editor later(settings);
    later.checkForRecovery();
    ASSERT_TRUE(later.recoveryOffered());
    later.postponeRecovery();
    ASSERT_TRUE(later.openMesh(dir + "/sphere.obj").ok());
    ASSERT_TRUE(later.tool<BrushTool>()->paintAtSurface(Eigen::Vector3d(1, 0, 0)));
    later.tool<BrushTool>()->endStroke();
    later.tick();
    EXPECT_TRUE(later.autosaveNow().ok());
    EXPECT_NE(later.recoveryPath(), kept);
    EXPECT_TRUE(fs::exists(later.recoveryPath()));
    std::ifstream in(kept);
    EXPECT_EQ(std::string(std::istreambuf_iterator<char>(in), {}), before);
  }
  EXPECT_TRUE(fs::exists(kept)); // and its clean exit leaves it (removing only its own)
  Editor editor(testSettings("", false, kept));
  editor.checkForRecovery();
  ASSERT_TRUE(editor.recoveryOffered());
  ASSERT_TRUE(editor.recover().ok());
  EXPECT_EQ(editor.document().rho, rho);
  EXPECT_TRUE(editor.unsavedChanges()); // recovered work belongs to no file yet
  EXPECT_TRUE(editor.sessionPath().empty());
  EXPECT_FALSE(fs::exists(kept)); // it is this run's recovery file now
  EXPECT_TRUE(fs::exists(editor.recoveryPath()));
}

// Two editors at once: each autosaves to its own file, the clean exit of one leaves the other's; a file whose
// editor is gone (its process id no longer runs) is offered to the next one, naming its mesh.
TEST(Editor, TwoEditorsNeverLoseEachOthersAutosave) {
  const std::string dir = tmpDir("two_editors");
  writeAssets(dir);
  const std::string pid = std::to_string(::getpid());
  const std::string a = dir + "/recovery-" + pid + "-a" + kSessionExtension;
  const std::string b = dir + "/recovery-" + pid + "-b" + kSessionExtension;
  EditorSettings sa = testSettings("", false, a), sb = testSettings("", false, b);
  sa.autosaveSeconds = sb.autosaveSeconds = 0;
  auto first = std::make_unique<Editor>(sa);
  ASSERT_TRUE(first->openMesh(dir + "/sphere.obj").ok());
  ASSERT_TRUE(first->tool<BrushTool>()->paintAtSurface(Eigen::Vector3d(0, 1, 0)));
  first->tool<BrushTool>()->endStroke();
  ASSERT_TRUE(first->autosaveNow().ok());
  ASSERT_TRUE(fs::exists(a));
  {
    Editor second(sb);
    second.checkForRecovery();
    EXPECT_FALSE(second.recoveryOffered()); // the first editor runs: its file is its own
    ASSERT_TRUE(second.openMesh(dir + "/sphere.obj").ok());
    ASSERT_TRUE(second.tool<BrushTool>()->paintAtSurface(Eigen::Vector3d(1, 0, 0)));
    second.tool<BrushTool>()->endStroke();
    ASSERT_TRUE(second.autosaveNow().ok());
    EXPECT_TRUE(fs::exists(b));
  }
  EXPECT_FALSE(fs::exists(b)); // the second's clean exit removed its own file
  EXPECT_TRUE(fs::exists(a));  // and not the first's
  // The first crashes: what it leaves is a file of a process that is gone.
  const pid_t child = fork();
  if (child == 0) _exit(0);
  waitpid(child, nullptr, 0);
  const std::string orphan = dir + "/recovery-" + std::to_string(child) + kSessionExtension;
  fs::copy_file(a, orphan);
  Editor third(testSettings("", false, dir + "/recovery-" + pid + "-c" + kSessionExtension));
  third.checkForRecovery();
  ASSERT_TRUE(third.recoveryOffered());
  EXPECT_EQ(third.offeredRecovery(), orphan);
  EXPECT_NE(third.offeredDescription().find("sphere.obj, autosaved at "), std::string::npos)
      << third.offeredDescription();
  first.reset();
}

} // namespace
} // namespace spin::app
