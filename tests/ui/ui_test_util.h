#pragma once
// What the editor's headless tests share: scratch folders, a textured sphere with a rho image, editor settings
// without autosave, a bare ImGui context (ImGui's example_null, tests/support) and frames of the editor's loop on it;
// the generated meshes of tests/support (test_meshes.h).

#include "editor.h"
#include "headless_imgui.h"
#include "script.h"
#include "test_meshes.h"

#include "spin/io/image.h"
#include "spin/io/obj_io.h"
#include "spin/mesh/primitives.h"

#include <gtest/gtest.h>
#include <imgui.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

namespace spin::app::testing {

namespace fs = std::filesystem;

inline std::string tmpDir(const std::string& name) {
  const std::string dir = std::string(SPIN_TEST_TMP_DIR) + "/ui/" + name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

/// A textured sphere OBJ and a rho image with one bright bump, written into `dir`.
inline void writeAssets(const std::string& dir, int resolution = 8) {
  ObjModel model = uvSphere(4 * resolution, 2 * resolution);
  std::vector<Eigen::Vector3d> positions = model.positions;
  ASSERT_TRUE(writeObj(dir + "/sphere.obj", model, positions).ok());
  GrayImage image;
  image.width = 64;
  image.height = 32;
  image.values.resize(64 * 32);
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 64; ++x) {
      const double dx = (x - 20) / 8.0, dy = (y - 16) / 6.0;
      image.values[y * 64 + x] = 0.5 + 0.45 * std::exp(-(dx * dx + dy * dy));
    }
  ASSERT_TRUE(writeGrayPng(dir + "/rho.png", image).ok());
  std::ofstream(dir + "/broken.obj") << "v 0 0 0\nv 1 0 0\nf 1 2 3\n";
}

/// Settings of a test editor: no autosave unless asked.
inline EditorSettings testSettings(const std::string& recent = "", bool autoSolve = true,
                                   const std::string& recovery = "") {
  EditorSettings s;
  s.recentFilesPath = recent;
  s.autoSolve = autoSolve;
  s.recoveryPath = recovery;
  return s;
}

/// An ImGui context with no backend (ImGui's example_null): display size, a built font atlas, no ini file.
using test_support::HeadlessImGui;

/// One frame of the editor's loop on a bare ImGui context: panels, scene input, the scene's layout (no renderer
/// draws), and with `poll` the solver's outcome.
inline void headlessFrame(Editor& editor, bool poll) {
  ImGui::NewFrame();
  editor.drawUi();
  editor.handleSceneInput();
  ImGui::Render();
  editor.drawScene(1280, 800);
  if (poll) editor.pollSolver();
}

/// Polls like the frame loop until the editor has no solve in flight.
inline bool waitForSolve(Editor& editor, double timeoutSeconds = 60) {
  const auto t0 = std::chrono::steady_clock::now();
  while (editor.solving()) {
    editor.pollSolver();
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > timeoutSeconds) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  editor.pollSolver();
  return true;
}

/// Frames (with polling and ticks) until the editor is not busy (solves and tools' jobs).
inline bool waitUntilIdle(Editor& editor, double timeoutSeconds = 120) {
  const auto t0 = std::chrono::steady_clock::now();
  while (editor.busy()) {
    editor.pollSolver();
    editor.tick();
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > timeoutSeconds) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  editor.pollSolver();
  return true;
}

/// Parses `text` against the editor's command table and runs it as the frame loop would (poll, tick, a frame's
/// pause), relative paths from `dir`. @return "" when it ran to its end, else the parse or run error
inline std::string runScript(Editor& editor, const std::string& text, const std::string& dir,
                             const std::string& name = "script.txt") {
  std::vector<ScriptCommand> commands;
  const Status parsed = parseScriptText(text, name, editor.scriptTable(), commands);
  if (!parsed.ok()) return parsed.message;
  ScriptRunner runner(commands, name, dir);
  for (int frames = 0; runner.step(editor.scriptTable()) == ScriptRunner::State::Running && frames < 200000; ++frames) {
    editor.pollSolver();
    editor.tick();
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return runner.state() == ScriptRunner::State::Done ? "" : runner.error().empty() ? "did not finish" : runner.error();
}

} // namespace spin::app::testing
