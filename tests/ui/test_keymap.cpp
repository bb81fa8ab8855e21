// Keymap presets: the numpad views in both, Blender's middle-button navigation and Shift+F, and the choice kept
// in the preferences file across starts (a bad file: a warning and the defaults).

#include "keymap.h"
#include "preferences.h"
#include "tools/brush_tool.h"
#include "ui_test_util.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <gtest/gtest.h>

#include <fstream>

namespace spin::app {
namespace {

using namespace spin::app::testing;

// Where the camera looks from, as a unit vector from the target to the eye.
Eigen::Vector3d lookingFrom(const Editor& editor) {
  const render::OrbitCamera& c = editor.viewport().camera;
  const glm::vec3 d = glm::normalize(c.eye() - c.target);
  return {d.x, d.y, d.z};
}

struct KeymapTest : ::testing::Test {
  void TearDown() override { setKeymapPreset(KeymapPreset::SpinPaint); }
};

TEST_F(KeymapTest, TheNumpadViewsLookAlongTheAxesInEveryPreset) {
  const std::string dir = tmpDir("keymap_views");
  writeAssets(dir);
  for (KeymapPreset preset : {KeymapPreset::SpinPaint, KeymapPreset::Blender}) {
    Editor editor(testSettings("", false));
    ASSERT_TRUE(editor.setKeymap(preset).ok());
    ASSERT_TRUE(editor.openMesh(dir + "/sphere.obj").ok());
    const struct {
      int key, mods;
      Eigen::Vector3d from;
    } views[] = {{GLFW_KEY_KP_1, 0, {0, 0, 1}}, {GLFW_KEY_KP_1, GLFW_MOD_CONTROL, {0, 0, -1}},
                 {GLFW_KEY_KP_3, 0, {1, 0, 0}}, {GLFW_KEY_KP_3, GLFW_MOD_CONTROL, {-1, 0, 0}},
                 {GLFW_KEY_KP_7, 0, {0, 1, 0}}, {GLFW_KEY_KP_7, GLFW_MOD_CONTROL, {0, -1, 0}}};
    for (const auto& v : views) {
      EXPECT_TRUE(editor.handleKey(v.key, v.mods));
      EXPECT_GT(lookingFrom(editor).dot(v.from), 0.9999) << keymapPresetName(preset) << " key " << v.key;
    }
    const bool ortho = editor.viewport().camera.orthographic;
    EXPECT_TRUE(editor.handleKey(GLFW_KEY_KP_5, 0));
    EXPECT_NE(editor.viewport().camera.orthographic, ortho);
  }
}

TEST_F(KeymapTest, ShiftFSetsTheStrengthInTheBlenderPresetAndTheRadiusInSpinPaints) {
  {
    const Editor keys(testSettings("", false)); // the actions and their default keys
    const ActionTable& a = keys.actions();
    setKeymapPreset(KeymapPreset::SpinPaint);
    EXPECT_EQ(actionForKey(a, GLFW_KEY_F, GLFW_MOD_SHIFT), "brush.adjust_radius"); // plain keys ignore Shift
    setKeymapPreset(KeymapPreset::Blender);
    EXPECT_EQ(actionForKey(a, GLFW_KEY_F, GLFW_MOD_SHIFT), "brush.adjust_strength");
    EXPECT_EQ(actionForKey(a, GLFW_KEY_F, 0), "brush.adjust_radius");
    EXPECT_EQ(actionForKey(a, GLFW_KEY_Z, GLFW_MOD_CONTROL | GLFW_MOD_SHIFT), "edit.redo");
    EXPECT_EQ(actionForKey(a, GLFW_KEY_Z, GLFW_MOD_CONTROL), "edit.undo");
  }

  // The strength follows the mouse to the right, and Esc gives the old one back.
  const std::string dir = tmpDir("keymap_strength");
  writeAssets(dir);
  HeadlessImGui imgui;
  ImGuiIO& io = ImGui::GetIO();
  Editor editor(testSettings("", false));
  ASSERT_TRUE(editor.setKeymap(KeymapPreset::Blender).ok());
  ASSERT_TRUE(editor.openMesh(dir + "/sphere.obj").ok());
  for (int i = 0; i < 3; ++i) headlessFrame(editor, false);
  const double strength = editor.tool<BrushTool>()->brush().strength, radius = editor.tool<BrushTool>()->brush().radius;
  io.MousePos = ImVec2(600, 400);
  headlessFrame(editor, false);
  EXPECT_TRUE(editor.handleKey(GLFW_KEY_F, GLFW_MOD_SHIFT));
  io.MousePos = ImVec2(700, 400);
  headlessFrame(editor, false);
  EXPECT_NEAR(editor.tool<BrushTool>()->brush().strength, strength * std::exp(100.0 / 150.0), 1e-6 * strength);
  EXPECT_EQ(editor.tool<BrushTool>()->brush().radius, radius);
  EXPECT_TRUE(editor.handleKey(GLFW_KEY_ESCAPE, 0));
  EXPECT_EQ(editor.tool<BrushTool>()->brush().strength, strength);
}

TEST_F(KeymapTest, BlenderMiddleDragOrbitsShiftPansCtrlZooms) {
  const std::string dir = tmpDir("keymap_mouse");
  writeAssets(dir);
  HeadlessImGui imgui;
  ImGuiIO& io = ImGui::GetIO();
  for (KeymapPreset preset : {KeymapPreset::SpinPaint, KeymapPreset::Blender}) {
    Editor editor(testSettings("", false));
    ASSERT_TRUE(editor.setKeymap(preset).ok());
    ASSERT_TRUE(editor.openMesh(dir + "/sphere.obj").ok());
    for (int i = 0; i < 3; ++i) headlessFrame(editor, false);
    auto middleDrag = [&](bool shift, bool ctrl) {
      io.KeyShift = shift, io.KeyCtrl = ctrl;
      io.MousePos = ImVec2(640, 400); // the cursor comes back first, then the press
      headlessFrame(editor, false);
      const render::OrbitCamera before = editor.viewport().camera;
      io.MouseDown[2] = true;
      headlessFrame(editor, false);
      for (int i = 0; i < 4; ++i) {
        io.MousePos.x += 10, io.MousePos.y -= 10;
        headlessFrame(editor, false);
      }
      io.MouseDown[2] = false;
      headlessFrame(editor, false);
      io.KeyShift = io.KeyCtrl = false;
      const render::OrbitCamera& after = editor.viewport().camera;
      return std::array<bool, 3>{after.azimuth != before.azimuth, glm::length(after.target - before.target) > 0,
                                 after.distance != before.distance};
    };
    using R = std::array<bool, 3>; // orbited, panned, zoomed
    if (preset == KeymapPreset::Blender) {
      EXPECT_EQ(middleDrag(false, false), (R{true, false, false}));
      EXPECT_EQ(middleDrag(true, false), (R{false, true, false}));
      EXPECT_EQ(middleDrag(false, true), (R{false, false, true}));
    } else {
      EXPECT_EQ(middleDrag(false, false), (R{false, true, false})); // SpinPaint: middle pans
    }
  }
}

TEST_F(KeymapTest, ThePresetIsKeptInThePreferences) {
  const std::string dir = tmpDir("keymap_preferences");
  const std::string path = dir + "/preferences.json";
  std::filesystem::remove(path);
  EditorSettings settings = testSettings("", false);
  settings.preferencesPath = path;
  {
    Editor editor(settings);
    EXPECT_EQ(keymapPreset(), KeymapPreset::SpinPaint); // no file: the defaults
    EXPECT_EQ(runScript(editor, "keymap blender\n", dir), "");
  }
  setKeymapPreset(KeymapPreset::SpinPaint);
  {
    Editor editor(settings); // the next start
    EXPECT_EQ(editor.preferences().keymap, KeymapPreset::Blender);
    EXPECT_EQ(keymapPreset(), KeymapPreset::Blender);
    EXPECT_NE(runScript(editor, "keymap maya\n", dir).find("spinpaint or blender"), std::string::npos);
  }
  // A broken file: the defaults and a warning naming it; nothing else is lost.
  for (const char* text : {"{\"keymap\": \"maya\"}", "not json", "[1, 2]"}) {
    std::ofstream(path) << text;
    Preferences p;
    const Status s = loadPreferences(path, p);
    EXPECT_FALSE(s.ok()) << text;
    EXPECT_NE(s.message.find(path), std::string::npos);
    EXPECT_EQ(p.keymap, KeymapPreset::SpinPaint);
  }
  Preferences p;
  EXPECT_FALSE(loadPreferences(dir, p).ok()); // a folder
}

} // namespace
} // namespace spin::app
