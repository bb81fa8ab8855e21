// The stand-in of a large mesh in the editor's view (stand_in_display.h), with a real renderer
// (OSMesa): built in the background after the mesh opens, drawn while the camera or a brush moves when the
// mesh's own frames are over the budget, and the mesh itself once the view rests, when it is switched off, or
// when the mesh's frames are within the budget. The sizes are scaled down (10,000 faces and more get a stand-in
// of 2000) so the test opens a small mesh.

#include "osmesa_context.h"
#include "tools/brush_tool.h"
#include "ui_test_util.h"

#include "spin/io/obj_io.h"
#include "spin/mesh/primitives.h"

#include <gtest/gtest.h>
#include <imgui.h>

#include <chrono>
#include <thread>

namespace spin::app {
namespace {

using namespace spin::app::testing;

TEST(StandInView, DrawnWhileTheViewMovesAndTheMeshOnceItRests) {
  const std::string dir = tmpDir("stand_in");
  ObjModel model = uvSphere(96, 64); // 12,096 faces, UVs with a seam
  ASSERT_TRUE(writeObj(dir + "/sphere.obj", model, model.positions).ok());
  std::string error;
  auto context = headless::OsMesaContext::create(1280, 800, &error);
  ASSERT_TRUE(context) << error;
  HeadlessImGui imgui;
  ImGuiIO& io = ImGui::GetIO();
  Editor editor(testSettings("", false));
  editor.attachRenderer(render::Renderer::create(&error));
  ASSERT_TRUE(editor.hasRenderer()) << error;
  StandInDisplay& standIn = editor.viewport().standIn();
  standIn.setSize(10000, 2000);
  standIn.setFrameBudget(0.0); // every frame of the mesh is "slow": moving frames draw the stand-in
  standIn.setLinger(1.5);      // longer than the default, for a loaded machine's frames
  const auto frame = [&] { headlessFrame(editor, true); };
  // What the renderer drew last: the stand-in's faces or the mesh's.
  const auto drewCoarse = [&] {
    const render::Renderer* r = editor.viewport().renderer();
    return r && r->hasStandIn() && r->lastDrawnFaces() == r->drawnFaces(true);
  };
  const auto waitForStandIn = [&] {
    const auto t0 = std::chrono::steady_clock::now();
    while (standIn.building() && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(30)) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
      frame();
    }
  };

  // Off when the mesh opens: no build until it is switched on.
  standIn.enabled = false;
  ASSERT_TRUE(editor.openMesh(dir + "/sphere.obj").ok());
  frame();
  EXPECT_FALSE(standIn.building());
  EXPECT_FALSE(editor.viewport().renderer()->hasStandIn());
  // A new mesh while a build runs: that build is dropped, the new mesh's is made.
  standIn.enabled = true;
  frame();
  EXPECT_TRUE(standIn.building());
  ASSERT_TRUE(editor.openMesh(dir + "/sphere.obj").ok());
  frame();
  EXPECT_TRUE(standIn.building());
  waitForStandIn();
  ASSERT_FALSE(standIn.building());
  ASSERT_TRUE(standIn.failure().empty()) << standIn.failure();
  ASSERT_TRUE(editor.viewport().renderer()->hasStandIn());
  EXPECT_GT(standIn.buildSeconds(), 0);
  frame();                             // a frame of the mesh, timed
  EXPECT_FALSE(standIn.drewStandIn()); // nothing moves
  EXPECT_GT(standIn.fullFrameMs(), 0);

  // A camera drag (middle button: pan) over the view: the stand-in while it moves and just after.
  io.MousePos = ImVec2(620, 400);
  io.MouseDown[2] = true;
  frame();
  EXPECT_FALSE(standIn.drewStandIn()); // pressed, not moved yet
  io.MousePos.x += 8;
  frame();
  EXPECT_TRUE(standIn.drewStandIn());
  EXPECT_TRUE(drewCoarse()); // and the renderer drew it
  io.MouseDown[2] = false;
  frame();
  EXPECT_TRUE(standIn.drewStandIn()); // within the linger of the last move
  std::this_thread::sleep_for(std::chrono::milliseconds(1600));
  frame();
  EXPECT_FALSE(standIn.drewStandIn()); // the view rests: the mesh
  EXPECT_FALSE(drewCoarse());

  // A brush stroke moves what the view shows.
  editor.tool<BrushTool>()->enabled() = true;
  editor.tool<BrushTool>()->brush().radius = 0.3;
  io.MousePos = ImVec2(620, 400);
  io.MouseDown[0] = true;
  frame();
  io.MousePos.x += 6;
  frame();
  EXPECT_GT(editor.document().rho.cwiseAbs().maxCoeff(), 0.0);
  frame();
  EXPECT_TRUE(standIn.drewStandIn());
  EXPECT_TRUE(drewCoarse());
  io.MouseDown[0] = false;
  frame();

  // Switched off, or the mesh's frames within the budget: the mesh while moving too.
  standIn.enabled = false;
  editor.viewport().noteMotion();
  frame();
  EXPECT_FALSE(standIn.drewStandIn());
  EXPECT_FALSE(drewCoarse());
  standIn.enabled = true;
  standIn.setFrameBudget(1e9);
  editor.viewport().noteMotion();
  frame();
  EXPECT_FALSE(standIn.drewStandIn());

  // A mesh under the size gets none.
  writeAssets(dir); // a 512-face sphere
  ASSERT_TRUE(editor.openMesh(dir + "/sphere.obj").ok());
  frame();
  EXPECT_FALSE(standIn.building());
  standIn.setFrameBudget(0.0);
  editor.viewport().noteMotion();
  frame();
  EXPECT_FALSE(standIn.drewStandIn());
  editor.releaseRenderer();
}

} // namespace
} // namespace spin::app
