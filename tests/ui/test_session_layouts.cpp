// Session layouts: a version 1 session (brush, boundary, solver, camera and display at the top level, as the
// editor wrote them before tools owned their sections; tests/data/sessions/v1_patch.spinpaint was written by
// that editor) reads to the state it was saved from, and saved again it is version 2 ("tools": one section per
// tool) and reads back to the same state. A bad field of either layout names the file and the field.

#include "tools/boundary_tool.h"
#include "tools/brush_tool.h"
#include "tools/solver_panel.h"
#include "ui_test_util.h"

#include <nlohmann/json.hpp>

#include <fstream>

namespace spin::app {
namespace {

using namespace spin::app::testing;

const std::string kSessions = std::string(SPIN_SOURCE_DIR) + "/tests/data/sessions";

nlohmann::json readJson(const std::string& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

/// What a session gives back, as the editor shows it.
struct State {
  Eigen::VectorXd rho;
  bool brushEnabled = false;
  Brush brush;
  BoundarySpec boundary;
  SpinOptions solver;
  bool autoSolve = true;
  render::OrbitCamera camera;
  render::View view{};
  SurfaceMode surface{};
};

State stateOf(Editor& editor) {
  State s;
  s.rho = editor.document().rho;
  s.brushEnabled = editor.tool<BrushTool>()->enabled();
  s.brush = editor.tool<BrushTool>()->brush();
  s.boundary = editor.document().boundary;
  s.solver = editor.solveOptions();
  s.autoSolve = editor.autoSolve();
  s.camera = editor.viewport().camera;
  s.view = editor.viewport().draw.view;
  s.surface = editor.viewport().surfaceMode;
  return s;
}

void expectSame(const State& a, const State& b) {
  EXPECT_EQ(a.rho, b.rho);
  EXPECT_EQ(a.brushEnabled, b.brushEnabled);
  EXPECT_EQ(a.brush.mode, b.brush.mode);
  EXPECT_EQ(a.brush.falloff, b.brush.falloff);
  EXPECT_NEAR(a.brush.radius, b.brush.radius, 1e-12);
  EXPECT_NEAR(a.brush.strength, b.brush.strength, 1e-12);
  EXPECT_NEAR(a.brush.spacing, b.brush.spacing, 1e-12);
  EXPECT_EQ(a.brush.mirror[0], b.brush.mirror[0]);
  EXPECT_EQ(a.boundary.active, b.boundary.active);
  EXPECT_EQ(a.boundary.twistAll, b.boundary.twistAll);
  EXPECT_EQ(a.boundary.tiltAll, b.boundary.tiltAll);
  ASSERT_EQ(a.boundary.handles.size(), b.boundary.handles.size());
  for (std::size_t i = 0; i < a.boundary.handles.size(); ++i) {
    EXPECT_EQ(a.boundary.handles[i].vertex, b.boundary.handles[i].vertex);
    EXPECT_EQ(a.boundary.handles[i].twistDegrees, b.boundary.handles[i].twistDegrees);
    EXPECT_EQ(a.boundary.handles[i].tiltDegrees, b.boundary.handles[i].tiltDegrees);
  }
  ASSERT_EQ(a.boundary.base != nullptr, b.boundary.base != nullptr);
  if (a.boundary.base) {
    for (std::size_t v = 0; v < a.boundary.base->size(); ++v)
      EXPECT_LT(((*a.boundary.base)[v] - (*b.boundary.base)[v]).norm(), 1e-12);
  }
  EXPECT_EQ(a.solver.variant, b.solver.variant);
  EXPECT_EQ(a.solver.tolerance, b.solver.tolerance);
  EXPECT_EQ(a.solver.boundaryTangent, b.solver.boundaryTangent);
  EXPECT_EQ(a.solver.exactBoundaryEdges, b.solver.exactBoundaryEdges);
  EXPECT_EQ(a.solver.boundaryEdgeWeight, b.solver.boundaryEdgeWeight);
  EXPECT_EQ(a.autoSolve, b.autoSolve);
  EXPECT_FLOAT_EQ(a.camera.azimuth, b.camera.azimuth);
  EXPECT_FLOAT_EQ(a.camera.elevation, b.camera.elevation);
  EXPECT_FLOAT_EQ(a.camera.distance, b.camera.distance);
  EXPECT_EQ(a.camera.orthographic, b.camera.orthographic);
  EXPECT_EQ(a.view, b.view);
  EXPECT_EQ(a.surface, b.surface);
}

TEST(SessionLayouts, AVersion1SessionReadsToTheStateItWasSavedFromAndSavesAsVersion2) {
  const std::string dir = tmpDir("session_layouts");
  for (const char* f : {"patch.obj", "v1_patch.spinpaint"})
    fs::copy_file(kSessions + "/" + f, dir + "/" + f, fs::copy_options::overwrite_existing);
  const nlohmann::json v1 = readJson(dir + "/v1_patch.spinpaint");
  ASSERT_EQ(v1["version"], 1);
  ASSERT_FALSE(v1.contains("tools"));

  Editor editor(testSettings("", false));
  ASSERT_TRUE(editor.openSession(dir + "/v1_patch.spinpaint").ok());
  const State read = stateOf(editor);
  // What the script that wrote it set (brush, boundary, solver, camera, display).
  EXPECT_TRUE(read.brushEnabled);
  EXPECT_EQ(read.brush.mode, BrushMode::Raise);
  EXPECT_EQ(read.brush.falloff, Falloff::Linear);
  EXPECT_NEAR(read.brush.radius, 0.35, 1e-9); // relative to the model's radius
  EXPECT_NEAR(read.brush.strength, 0.4, 1e-9);
  EXPECT_TRUE(read.brush.mirror[0]);
  EXPECT_GT(read.rho.cwiseAbs().maxCoeff(), 0.0);
  EXPECT_TRUE(read.boundary.active);
  EXPECT_EQ(read.boundary.twistAll, 3.0);
  EXPECT_EQ(read.boundary.tiltAll, 2.0);
  ASSERT_EQ(read.boundary.handles.size(), 1u);
  EXPECT_EQ(read.boundary.handles[0].twistDegrees, 12.0);
  EXPECT_EQ(read.boundary.handles[0].tiltDegrees, 4.0);
  EXPECT_NE(read.boundary.base, nullptr); // flatten
  EXPECT_EQ(read.solver.variant, EigenVariant::Generalized);
  EXPECT_EQ(read.solver.tolerance, 1e-9);
  EXPECT_EQ(read.solver.boundaryTangent, BoundaryTangent::Outgoing);
  EXPECT_EQ(read.solver.boundaryEdgeWeight, 7.0);
  EXPECT_FALSE(read.autoSolve);
  EXPECT_FLOAT_EQ(read.camera.azimuth, 30.0f);
  EXPECT_FLOAT_EQ(read.camera.elevation, 20.0f);
  EXPECT_FLOAT_EQ(read.camera.distance, 4.0f);
  EXPECT_TRUE(read.camera.orthographic);
  EXPECT_EQ(read.view, render::View::Checker);
  EXPECT_EQ(read.surface, SurfaceMode::SideBySide);

  // Saved again: version 2, the tools' sections under "tools", nothing left at the top level.
  ASSERT_TRUE(editor.saveSession(dir + "/v2.spinpaint").ok());
  const nlohmann::json v2 = readJson(dir + "/v2.spinpaint");
  EXPECT_EQ(v2["version"], 2);
  for (const char* id : {"brush", "boundary", "solver", "display"}) EXPECT_TRUE(v2["tools"].contains(id)) << id;
  for (const char* key : {"brush", "boundary", "solver", "camera", "display"}) EXPECT_FALSE(v2.contains(key)) << key;
  EXPECT_EQ(v2["tools"]["boundary"]["base"].size(), v1["boundary"]["base"].size());
  Editor again(testSettings("", false));
  ASSERT_TRUE(again.openSession(dir + "/v2.spinpaint").ok());
  expectSame(stateOf(again), read);
}

TEST(SessionLayouts, ABadFieldOfEitherLayoutNamesTheFileAndTheField) {
  const std::string dir = tmpDir("session_layouts_bad");
  for (const char* f : {"patch.obj", "v1_patch.spinpaint"})
    fs::copy_file(kSessions + "/" + f, dir + "/" + f, fs::copy_options::overwrite_existing);
  Editor editor(testSettings("", false));
  ASSERT_TRUE(editor.openSession(dir + "/v1_patch.spinpaint").ok());
  ASSERT_TRUE(editor.saveSession(dir + "/v2.spinpaint").ok());
  const nlohmann::json v1 = readJson(dir + "/v1_patch.spinpaint"), v2 = readJson(dir + "/v2.spinpaint");
  const auto write = [&](const std::string& name, const nlohmann::json& j) {
    std::ofstream(dir + "/" + name) << j.dump(1);
    return dir + "/" + name;
  };
  const Eigen::VectorXd rho = editor.document().rho;
  struct Case {
    std::string path, field;
  };
  std::vector<Case> cases;
  {
    nlohmann::json j = v1;
    j["brush"]["radius"] = -1;
    cases.push_back({write("v1_radius.spinpaint", j), "brush.radius"});
    j = v1;
    j["camera"]["elevation"] = 95;
    cases.push_back({write("v1_camera.spinpaint", j), "camera.elevation"});
    j = v1;
    j["boundary"]["handles"][0]["vertex"] = 0;
    cases.push_back({write("v1_handle.spinpaint", j), "boundary.handles[0].vertex"});
    j = v2;
    j["tools"]["solver"]["variant"] = "quantum";
    cases.push_back({write("v2_variant.spinpaint", j), "tools.solver.variant"});
    j = v2;
    j["tools"]["display"]["camera"]["fov_y"] = "wide";
    cases.push_back({write("v2_fov.spinpaint", j), "tools.display.camera.fov_y"});
    j = v2;
    j["tools"]["boundary"]["base"][1] = {1, 0, 0};
    cases.push_back({write("v2_base.spinpaint", j), "tools.boundary.base[1]"});
    j = v2;
    j["tools"]["brush"] = 7;
    cases.push_back({write("v2_brush.spinpaint", j), "tools.brush is not an object"});
    j = v2;
    j["tools"] = {1, 2};
    cases.push_back({write("v2_tools.spinpaint", j), "tools is not an object"});
    j = v2;
    j["boundary"] = {{"base", v2["tools"]["boundary"]["base"]}}; // a second base array: neither is read
    cases.push_back({write("v2_two_bases.spinpaint", j), "tools.boundary.base"});
  }
  for (const Case& c : cases) {
    const Status s = editor.openSession(c.path);
    EXPECT_FALSE(s.ok()) << c.path;
    EXPECT_NE(s.message.find(c.path), std::string::npos) << s.message;
    EXPECT_NE(s.message.find(c.field), std::string::npos) << s.message;
    EXPECT_EQ(editor.document().rho, rho);
    EXPECT_EQ(fileName(editor.sessionPath()), "v2.spinpaint");
  }
}

} // namespace
} // namespace spin::app
