// The editor's tools, timed as a user meets them (with the goals of docs/performance.md), on the real editor with
// an OSMesa renderer:
//
// - BM_FilterAmount/N: moving the unsharp mask's amount once the low-pass of its T is known: the filtered rho
//   and its upload to the renderer (the rho view updated); goal <= 50 ms at 110k faces.
// - BM_FilterKnownT/N: moving the radius among values already visited (their low-passes kept): the same.
// - BM_FilterNewT/N: a radius not seen yet: until the background low-pass lands in the view (a factorisation).
// - BM_ProjectionBlend/N: moving the projection's blend: the reconstruction on the solver thread, the outcome
//   taken and uploaded; goal <= 50 ms at 28k faces.
// - BM_OpenMesh/N: opening an OBJ in the background while the previous (small) document keeps drawing: the time
//   to the first frame of the new mesh, and the longest frame during the load (goal <= 50 ms) at ~1M faces.
//
// N is the cube sphere's resolution: 48 -> 27,648 faces, 96 -> 110,592, 288 -> 995,328.

#include "editor.h"
#include "headless_imgui.h"
#include "osmesa_context.h"
#include "tools/filters_tool.h"
#include "tools/projection_tool.h"
#include "tools/rho_source_tool.h"

#include "spin/io/obj_io.h"
#include "spin/io/rho_source.h"
#include "spin/mesh/primitives.h"

#include <GL/gl.h>
#include <benchmark/benchmark.h>
#include <imgui.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <thread>

namespace {

using namespace spin;
using namespace spin::app;
using Clock = std::chrono::steady_clock;
namespace fs = std::filesystem;

double seconds(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

const std::string kDir = (fs::temp_directory_path() / "spinpaint-bench-editor").string();

/// A cube sphere OBJ with texture coordinates (the demo's atlas), written once per resolution.
std::string sphereObj(int n) {
  fs::create_directories(kDir);
  const std::string path = kDir + "/sphere" + std::to_string(n) + ".obj";
  if (!fs::exists(path)) {
    const ObjModel model = texturedSphere(n);
    if (!writeObj(path, model, model.positions).ok()) std::abort();
  }
  return path;
}

/// The editor with an OSMesa renderer and a bare ImGui context, and one frame of its loop.
struct Rig {
  explicit Rig(bool autoSolve) {
    std::string error;
    context = headless::OsMesaContext::create(1280, 800, &error);
    if (!context) std::abort();
    imgui = std::make_unique<test_support::HeadlessImGui>();
    EditorSettings settings;
    settings.autoSolve = autoSolve;
    editor = std::make_unique<Editor>(settings);
    editor->attachRenderer(render::Renderer::create(&error));
    if (!editor->hasRenderer()) std::abort();
  }
  ~Rig() {
    editor->releaseRenderer();
    editor.reset();
    imgui.reset();
  }
  void frame() {
    editor->pollSolver();
    editor->tick();
    ImGui::NewFrame();
    editor->drawUi();
    editor->handleSceneInput();
    ImGui::Render();
    editor->drawScene(1280, 800);
    glFinish();
  }
  void idle() {
    while (editor->busy()) {
      editor->pollSolver();
      editor->tick();
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
    frame();
  }
  std::unique_ptr<headless::OsMesaContext> context;
  std::unique_ptr<test_support::HeadlessImGui> imgui;
  std::unique_ptr<Editor> editor;
};

/// The rig with a sphere of resolution n open and a smooth rho with face-scale detail.
Rig& filterRig(int n) {
  static std::map<int, std::unique_ptr<Rig>> rigs;
  std::unique_ptr<Rig>& rig = rigs[n];
  if (!rig) {
    rig = std::make_unique<Rig>(/*autoSolve=*/false);
    if (!rig->editor->openMesh(sphereObj(n)).ok()) std::abort();
    const TriMesh& m = *rig->editor->document().mesh;
    Eigen::VectorXd rho(m.nFaces());
    for (int f = 0; f < m.nFaces(); ++f) {
      const Eigen::Vector3d c = (m.V.row(m.F(f, 0)) + m.V.row(m.F(f, 1)) + m.V.row(m.F(f, 2))).transpose() / 3;
      rho[f] = std::sin(4 * c.x()) * std::cos(3 * c.y()) + 0.3 * std::sin(40 * c.z());
    }
    if (!writeRhoFile(kDir + "/rho" + std::to_string(n) + ".txt", rho).ok()) std::abort();
    if (!rig->editor->tool<RhoSourceTool>()->importFile(kDir + "/rho" + std::to_string(n) + ".txt").ok()) std::abort();
    rig->idle();
  }
  return *rig;
}

FilterSettings unsharp(double time, double amount) {
  FilterSettings s;
  s.kind = FilterKind::Unsharp;
  s.time = time;
  s.amount = amount;
  return s;
}

void BM_FilterAmount(benchmark::State& state) {
  Rig& rig = filterRig(static_cast<int>(state.range(0)));
  FiltersTool& filters = *rig.editor->tool<FiltersTool>();
  filters.preview(unsharp(0.01, 1.0), true); // the first factorisation, not timed
  rig.idle();
  double amount = 1.0;
  for (auto _ : state) {
    amount = amount > 3 ? 0.5 : amount + 0.1;
    const auto t0 = Clock::now();
    filters.preview(unsharp(0.01, amount), true);
    rig.editor->uploadChanges();
    glFinish();
    state.SetIterationTime(seconds(t0));
    if (filters.computing()) state.SkipWithError("the amount refactorised");
  }
  filters.cancel();
  state.counters["faces"] = rig.editor->document().info.nFaces;
}
BENCHMARK(BM_FilterAmount)->Arg(48)->Arg(96)->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(30);

void BM_FilterKnownT(benchmark::State& state) {
  Rig& rig = filterRig(static_cast<int>(state.range(0)));
  FiltersTool& filters = *rig.editor->tool<FiltersTool>();
  const double times[] = {0.004, 0.006, 0.009};
  for (double t : times) { // each low-pass once, not timed
    filters.preview(unsharp(t, 1.0), true);
    rig.idle();
  }
  int k = 0;
  for (auto _ : state) {
    const auto t0 = Clock::now();
    filters.preview(unsharp(times[k++ % 3], 1.0), true);
    rig.editor->uploadChanges();
    glFinish();
    state.SetIterationTime(seconds(t0));
    if (filters.computing()) state.SkipWithError("a known T refactorised");
  }
  filters.cancel();
}
BENCHMARK(BM_FilterKnownT)->Arg(48)->Arg(96)->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(30);

void BM_FilterNewT(benchmark::State& state) {
  Rig& rig = filterRig(static_cast<int>(state.range(0)));
  FiltersTool& filters = *rig.editor->tool<FiltersTool>();
  double t = 0.02;
  for (auto _ : state) {
    t *= 1.05;
    const std::uint64_t before = rig.editor->document().rhoRevision;
    const auto t0 = Clock::now();
    filters.preview(unsharp(t, 1.0), true);
    while (rig.editor->document().rhoRevision == before) { // until the background low-pass is shown
      rig.editor->tick();
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
    rig.editor->uploadChanges();
    glFinish();
    state.SetIterationTime(seconds(t0));
  }
  filters.cancel();
}
BENCHMARK(BM_FilterNewT)->Arg(48)->Arg(96)->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(5);

void BM_ProjectionBlend(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  Rig rig(false);
  if (!rig.editor->openMesh(sphereObj(n)).ok()) std::abort();
  // The target: the sphere stretched (not conformal).
  ObjModel model;
  if (!readObj(sphereObj(n), model).ok()) std::abort();
  std::vector<Eigen::Vector3d> stretched = model.positions;
  for (Eigen::Vector3d& p : stretched) p = Eigen::Vector3d(1.4 * p.x(), p.y(), 0.85 * p.z());
  const std::string target = kDir + "/stretched" + std::to_string(n) + ".obj";
  if (!writeObj(target, model, stretched).ok()) std::abort();
  ProjectionTool& projection = *rig.editor->tool<ProjectionTool>();
  if (!projection.loadTarget(target).ok() || !projection.project(0).ok()) std::abort();
  rig.idle();
  double blend = 0;
  for (auto _ : state) {
    blend = blend >= 1 ? 0.05 : blend + 0.05;
    const std::uint64_t before = rig.editor->document().deformedRevision;
    const auto t0 = Clock::now();
    projection.setBlend(blend);
    while (rig.editor->document().deformedRevision == before) {
      rig.editor->pollSolver();
      std::this_thread::sleep_for(std::chrono::microseconds(100));
    }
    rig.editor->uploadChanges();
    glFinish();
    state.SetIterationTime(seconds(t0));
  }
  state.counters["faces"] = rig.editor->document().info.nFaces;
}
BENCHMARK(BM_ProjectionBlend)->Arg(48)->Arg(96)->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(20);

void BM_OpenMesh(benchmark::State& state) {
  const std::string big = sphereObj(static_cast<int>(state.range(0)));
  double longest = 0, first = 0, adopting = 0;
  int frames = 0;
  for (auto _ : state) {
    Rig rig(false);
    if (!rig.editor->openMesh(sphereObj(24)).ok()) std::abort(); // the document that stays while loading
    rig.frame();
    const std::uint64_t version = rig.editor->document().meshVersion;
    const auto t0 = Clock::now();
    rig.editor->openAsync(big);
    longest = 0;
    frames = 0;
    adopting = 0;
    while (rig.editor->document().meshVersion == version) {
      const auto f0 = Clock::now();
      rig.frame(); // the frame that takes the finished load adopts the mesh, uploads it and draws it
      const double frame = seconds(f0);
      if (rig.editor->document().meshVersion == version) {
        longest = std::max(longest, frame), ++frames;
        std::this_thread::sleep_for(std::chrono::milliseconds(16)); // a 60 Hz loop's pace
      } else {
        adopting = frame;
      }
    }
    first = seconds(t0);
    state.SetIterationTime(first);
    if (rig.editor->document().info.nFaces < 1000) state.SkipWithError("the big mesh did not open");
  }
  state.counters["first_frame_s"] = first;
  state.counters["longest_frame_during_load_ms"] = 1e3 * longest;
  state.counters["frames_during_load"] = frames;
  state.counters["first_frame_ms"] = 1e3 * adopting; // adopt + upload + draw of the new mesh
}
BENCHMARK(BM_OpenMesh)->Arg(96)->Arg(288)->UseManualTime()->Unit(benchmark::kSecond)->Iterations(1);

} // namespace

BENCHMARK_MAIN();
