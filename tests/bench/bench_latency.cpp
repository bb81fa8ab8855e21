// Painting latency, measured the way the editor works: a brush dab changes rho, the solver thread
// (SolverWorker) computes the live preview, the UI thread takes the outcome and puts the new surface on screen
// (positions, normals, rho upload and a 1280 x 800 frame on OSMesa/llvmpipe, glFinish). Timed from the end of
// the dab to the end of that frame. After a stroke: the converged solve to screen. And the frame rate the UI
// keeps while the worker runs a converged solve.
// Run: build/bin/spin_bench_latency  (docs/performance.md). Medians and 90th percentiles are counters.

#include "osmesa_context.h"
#include "spin/editing/brush.h"
#include "spin/jobs/solver_worker.h"
#include "spin/mesh/bvh.h"
#include "spin/mesh/primitives.h"
#include "spin/mesh/tri_mesh.h"
#include "spin/render/renderer.h"
#include "test_meshes.h"

#include <GL/gl.h>
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <memory>
#include <thread>

namespace {

using namespace spin;
using Clock = std::chrono::steady_clock;

/// A solve (or, with preview, a live preview) request for the worker.
SolveJob makeJob(std::shared_ptr<const TriMesh> mesh, const Eigen::VectorXd& rho, bool preview) {
  SolveJob job;
  job.mesh = std::move(mesh);
  job.meshVersion = 1;
  job.rho = rho;
  job.preview = preview;
  return job;
}

struct Studio {
  std::unique_ptr<headless::OsMesaContext> context;
  std::unique_ptr<render::Renderer> renderer;
  std::shared_ptr<const TriMesh> mesh;
  std::unique_ptr<BrushPainter> painter;
  SolverWorker worker;
  render::OrbitCamera camera;
  Eigen::VectorXd rho;
  int dabs = 0;
  std::shared_ptr<const StandIn> standIn; // built on first use
};

// The renderer with or without the mesh's stand-in (stand_in.h, as the editor builds it).
void useStandIn(Studio& s, bool on) {
  if (on && !s.standIn) {
    auto built = std::make_shared<StandIn>();
    if (!buildStandIn(*s.mesh, kStandInFaces, *built).ok()) std::abort();
    s.standIn = built;
  }
  s.renderer->setStandIn(on ? s.standIn : nullptr);
}

double seconds(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

/// Waits like the UI's frame loop polls (every millisecond) for the outcome of `generation`.
SolveOutcome waitFor(SolverWorker& worker, std::uint64_t generation) {
  for (;;) {
    if (std::optional<SolveOutcome> o = worker.takeOutcome(); o && o->generation == generation) return *o;
    std::this_thread::sleep_for(std::chrono::microseconds(500));
  }
}

void show(Studio& s, const SolveOutcome& o, bool uploadRho = true, bool standIn = false) {
  if (uploadRho) s.renderer->setRho(s.rho);
  s.renderer->updatePositions(render::Surface::Deformed, o.result.positions);
  render::DrawOptions d;
  d.view = render::View::Checker;
  d.standIn = standIn;
  s.renderer->draw(s.camera, d, {0, 0, 1280, 800});
  glFinish();
}

void dab(Studio& s);

// A cube sphere of 12 N^2 faces, set up as the editor has it after a first stroke: the worker has solved once.
Studio& studio(int N) {
  static std::map<int, std::unique_ptr<Studio>> studios;
  auto& s = studios[N];
  if (!s) {
    s = std::make_unique<Studio>();
    const auto mesh = test_support::cubeSphereMesh(N);
    s->mesh = mesh;
    s->painter = std::make_unique<BrushPainter>(*mesh);
    s->rho = Eigen::VectorXd::Zero(mesh->nFaces());
    std::string error;
    s->context = headless::OsMesaContext::create(1280, 800, &error);
    s->renderer = render::Renderer::create(&error);
    if (!s->renderer) std::abort();
    s->renderer->setMesh(*mesh);
    s->camera.frame({0, 0, 0}, 1.0f);
    // A first stroke's converged solve (rho = 0 would be answered without a set-up): the set-up and the base of
    // the previews of a large mesh's proxy are made.
    dab(*s);
    SolveJob job = makeJob(s->mesh, s->rho, false);
    show(*s, waitFor(s->worker, s->worker.submit(job)));
  }
  return *s;
}

/// One dab of a stroke that circles the sphere (a new place each time).
void dab(Studio& s) {
  const double a = 0.07 * s.dabs++;
  SurfaceHit hit;
  hit.hit = true;
  const Eigen::Vector3d p(std::cos(a) * 0.8, std::sin(a) * 0.8, 0.6);
  hit.face = s.painter->nearestFace(p);
  hit.barycentric = Eigen::Vector3d::Constant(1.0 / 3.0);
  Brush b;
  b.radius = 0.15;
  b.strength = 0.3;
  s.painter->dab(hit, b, s.rho);
}

void counters(benchmark::State& state, std::vector<double> t, const Studio& s) {
  std::sort(t.begin(), t.end());
  state.counters["median_ms"] = 1e3 * t[t.size() / 2];
  state.counters["p90_ms"] = 1e3 * t[std::min(t.size() - 1, t.size() * 9 / 10)];
  state.counters["faces"] = s.mesh->nFaces();
}

// Dab -> preview (below kProxyPreviewMinFaces the previous factor, 2 steps; above, the proxy's, 4 steps; rho
// uploaded meanwhile, as the editor does) -> surface on screen.
// Second argument 1: the new surface is drawn on the mesh's stand-in, as the editor does while a stroke goes on.
void BM_DabToScreen(benchmark::State& state) {
  Studio& s = studio(static_cast<int>(state.range(0)));
  const bool standIn = state.range(1) != 0;
  useStandIn(s, standIn);
  std::vector<double> times;
  double solve = 0, screen = 0, steps = 0, lift = 0, quality = 0;
  for (auto _ : state) {
    dab(s);
    const auto t0 = Clock::now(); // the dab has ended
    // As the editor does it: the dab's rho goes to the renderer while the worker solves.
    SolveJob job = makeJob(s.mesh, s.rho, true);
    const std::uint64_t g = s.worker.submit(job);
    s.renderer->setRho(s.rho);
    const SolveOutcome o = waitFor(s.worker, g);
    const auto t1 = Clock::now();
    show(s, o, false, standIn);
    const double t = seconds(t0);
    solve += o.seconds;
    steps += o.result.times.assembly + o.result.times.iterations;
    lift += o.result.times.poisson;
    quality += o.result.times.quality;
    screen += seconds(t1);
    times.push_back(t);
    state.SetIterationTime(t);
  }
  counters(state, times, s);
  state.counters["solve_ms"] = 1e3 * solve / static_cast<double>(times.size());   // in the worker
  state.counters["screen_ms"] = 1e3 * screen / static_cast<double>(times.size()); // upload and frame
  // The worker's time split: rho moved and the eigen steps; the surface (lift or Poisson); the quality.
  state.counters["steps_ms"] = 1e3 * steps / static_cast<double>(times.size());
  state.counters["surface_ms"] = 1e3 * lift / static_cast<double>(times.size());
  state.counters["quality_ms"] = 1e3 * quality / static_cast<double>(times.size());
  useStandIn(s, false);
}

// The end of a stroke -> the converged solve (new factorisation, iterations to 1e-10) -> surface on screen.
void BM_StrokeEndToConverged(benchmark::State& state) {
  Studio& s = studio(static_cast<int>(state.range(0)));
  std::vector<double> times;
  double factorization = 0, iterations = 0;
  for (auto _ : state) {
    for (int i = 0; i < 5; ++i) dab(s); // the stroke (not timed)
    const auto t0 = Clock::now();
    SolveJob job = makeJob(s.mesh, s.rho, false);
    const SolveOutcome o = waitFor(s.worker, s.worker.submit(job));
    if (!o.result.status.ok()) state.SkipWithError(o.result.status.message.c_str());
    factorization += o.result.times.factorization;
    iterations += o.result.times.iterations;
    show(s, o);
    const double t = seconds(t0);
    times.push_back(t);
    state.SetIterationTime(t);
  }
  counters(state, times, s);
  // The solve's split (means): the numeric factorisation; the iterations (the proxy's rebase included).
  state.counters["factorization_ms"] = 1e3 * factorization / static_cast<double>(times.size());
  state.counters["iterations_ms"] = 1e3 * iterations / static_cast<double>(times.size());
}

// Frames the UI thread draws (1280 x 800, the deformed surface re-uploaded each frame as while stroking) while
// the worker runs a converged solve: the frame rate the editor keeps while solving, and the solve's own time
// (with OPENBLAS_NUM_THREADS=1 for the worker at one BLAS thread less than this machine's 2 cores).
// Fourth argument 1: the frames draw the mesh's stand-in (the editor while the camera orbits a large mesh).
void BM_FramesWhileSolving(benchmark::State& state) {
  Studio& s = studio(static_cast<int>(state.range(0)));
  useStandIn(s, state.range(3) != 0);
  render::DrawOptions d;
  d.view = render::View::Checker;
  d.standIn = state.range(3) != 0;
  double frames = 0, time = 0, factorization = 0, iterations = 0;
  for (auto _ : state) {
    for (int i = 0; i < 5; ++i) dab(s);
    const std::uint64_t g = s.worker.submit(makeJob(s.mesh, s.rho, false));
    const auto t0 = Clock::now();
    std::optional<SolveOutcome> o;
    int n = 0;
    const int scale = static_cast<int>(state.range(1)); // 1: full resolution, 2: half in each direction
    // Paced (third argument k > 0): a frame only when k times the last frame's cost has passed since it started,
    // at most 2 s apart; k = 6 is the editor without input while a solve runs (20 wake-ups a second), k = 3 the
    // editor with input while a solve runs (wake-ups every 8 ms, as a moving mouse's events) (main.cpp).
    const int pacing = static_cast<int>(state.range(2));
    const bool paced = pacing > 0;
    double frameCost = 0;
    auto lastFrame = Clock::now();
    while (!(o = s.worker.takeOutcome()) || o->generation != g) {
      if (paced) {
        // The editor wakes 20 times a second without input; a moving mouse's events wake it about every 8 ms.
        std::this_thread::sleep_for(std::chrono::milliseconds(pacing >= 6 ? 50 : 8));
        if (seconds(lastFrame) < std::min(2.0, pacing * frameCost)) continue;
      }
      lastFrame = Clock::now();
      s.renderer->draw(s.camera, d, {0, 0, 1280 / scale, 800 / scale});
      glFinish();
      frameCost = seconds(lastFrame);
      ++n;
    }
    const double t = seconds(t0);
    frames += n;
    time += t;
    factorization += o->result.times.factorization;
    iterations += o->result.times.iterations;
    state.SetIterationTime(t);
  }
  state.counters["fps"] = time > 0 ? frames / time : 0;
  state.counters["faces"] = s.mesh->nFaces();
  state.counters["solve_ms"] = 1e3 * time / static_cast<double>(state.iterations()); // means
  state.counters["factorization_ms"] = 1e3 * factorization / static_cast<double>(state.iterations());
  state.counters["iterations_ms"] = 1e3 * iterations / static_cast<double>(state.iterations());
  state.counters["drawn_faces"] = s.renderer->drawnFaces(d.standIn);
  useStandIn(s, false);
}

// The UI thread's own work in a painting frame (the goal: no frame over 50 ms while painting, at 1M faces): the
// dab (nearest faces, region growth, mirror off), the rho upload, new positions of the deformed surface (as a
// preview brings them; here every frame) and a 1280 x 800 frame of it (glFinish), with no solve running.
// Second argument 1: the frame draws the mesh's stand-in, as the editor does while a stroke goes on (the mesh's
// uploads wait). Software GL (llvmpipe) draws the frame; a GPU draws it much faster. The counters split the
// frame: dab_ms, upload_ms, draw_ms, and the longest frame.
void BM_PaintingFrame(benchmark::State& state) {
  Studio& s = studio(static_cast<int>(state.range(0)));
  useStandIn(s, state.range(1) != 0);
  render::DrawOptions d;
  d.view = render::View::Checker;
  d.standIn = state.range(1) != 0;
  const Eigen::MatrixX3d deformed = s.mesh->V * 1.01;
  std::vector<double> times;
  double dabs = 0, uploads = 0, draws = 0;
  for (auto _ : state) {
    const auto t0 = Clock::now();
    dab(s);
    const auto t1 = Clock::now();
    s.renderer->setRho(s.rho);
    s.renderer->updatePositions(render::Surface::Deformed, deformed);
    const auto t2 = Clock::now();
    s.renderer->draw(s.camera, d, {0, 0, 1280, 800});
    glFinish();
    const double t = seconds(t0);
    dabs += std::chrono::duration<double>(t1 - t0).count();
    uploads += std::chrono::duration<double>(t2 - t1).count();
    draws += seconds(t2);
    times.push_back(t);
    state.SetIterationTime(t);
  }
  counters(state, times, s);
  const double n = static_cast<double>(times.size());
  state.counters["dab_ms"] = 1e3 * dabs / n;
  state.counters["upload_ms"] = 1e3 * uploads / n;
  state.counters["draw_ms"] = 1e3 * draws / n;
  state.counters["max_ms"] = 1e3 * *std::max_element(times.begin(), times.end());
  state.counters["drawn_faces"] = s.renderer->drawnFaces(d.standIn);
  useStandIn(s, false);
}

// The stand-in's build (stand_in.h: the decimation to kStandInFaces, the face map, the corners' UVs), once per
// mesh in the editor's background.
void BM_StandInBuild(benchmark::State& state) {
  Eigen::MatrixX3d V;
  Eigen::MatrixX3i F;
  cubeSphere(static_cast<int>(state.range(0)), V, F);
  const auto mesh = test_support::buildMesh(V, F); // not cached: freed when the benchmark ends
  for (auto _ : state) {
    StandIn s;
    if (!buildStandIn(*mesh, kStandInFaces, s).ok()) state.SkipWithError("no stand-in");
    state.counters["stand_in_faces"] = s.nFaces();
  }
  state.counters["faces"] = mesh->nFaces();
}

// Picking the surface under the cursor (every frame with the brush on): the O(F) cast and the BVH, with the
// BVH's build and refit (once per mesh, once per new solution).
struct Caster {
  TriMesh mesh;
  Eigen::MatrixX3d V;
  Eigen::MatrixX3i F;
};
Caster& caster(int N) {
  static std::map<int, std::unique_ptr<Caster>> casters;
  auto& c = casters[N];
  if (!c) {
    c = std::make_unique<Caster>();
    cubeSphere(N, c->V, c->F);
  }
  return *c;
}
Ray rayNumber(int i) {
  const double a = 0.1 * i;
  return Ray{Eigen::Vector3d(3 * std::cos(a), 3 * std::sin(a), 1.0), Eigen::Vector3d(-std::cos(a), -std::sin(a), -0.3)};
}
void BM_RaycastBruteForce(benchmark::State& state) {
  Caster& c = caster(static_cast<int>(state.range(0)));
  int i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(raycast(c.V, c.F, rayNumber(i++)));
  state.counters["faces"] = static_cast<double>(c.F.rows());
}
void BM_RaycastBvh(benchmark::State& state) {
  Caster& c = caster(static_cast<int>(state.range(0)));
  const TriangleBvh bvh(c.V, c.F);
  int i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(bvh.raycast(rayNumber(i++)));
  state.counters["faces"] = static_cast<double>(c.F.rows());
}
void BM_BvhBuild(benchmark::State& state) {
  Caster& c = caster(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(TriangleBvh(c.V, c.F));
}
void BM_BvhRefit(benchmark::State& state) {
  Caster& c = caster(static_cast<int>(state.range(0)));
  TriangleBvh bvh(c.V, c.F);
  const Eigen::MatrixX3d W = 1.1 * c.V;
  for (auto _ : state) bvh.refit(W);
}
BENCHMARK(BM_StandInBuild)->Arg(96)->Arg(288)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_RaycastBruteForce)->Arg(289)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RaycastBvh)->Arg(289)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_BvhBuild)->Arg(289)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_BvhRefit)->Arg(289)->Unit(benchmark::kMillisecond)->Iterations(5);

// 12 N^2 faces: 27,648, 110,592, 442,368 and 995,328 (up to the large-mesh goals' million).
BENCHMARK(BM_DabToScreen)
    ->Args({48, 0})
    ->Args({96, 0})
    ->Args({192, 0})
    ->Args({288, 0})
    ->Args({288, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseManualTime()
    ->Iterations(20);
BENCHMARK(BM_StrokeEndToConverged)
    ->Arg(48)
    ->Arg(96)
    ->Arg(192)
    ->Arg(288)
    ->Unit(benchmark::kMillisecond)
    ->UseManualTime()
    ->Iterations(3);
BENCHMARK(BM_PaintingFrame)
    ->Args({96, 0})
    ->Args({192, 0})
    ->Args({288, 0})
    ->Args({288, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseManualTime()
    ->Iterations(30);
BENCHMARK(BM_FramesWhileSolving)
    ->Args({96, 1, 0, 0})
    ->Args({96, 2, 0, 0})
    ->Args({288, 1, 0, 0})
    ->Args({288, 1, 1, 0})
    ->Args({288, 1, 6, 0})
    ->Args({288, 1, 0, 1})
    ->Args({288, 1, 3, 0})
    ->Args({288, 1, 3, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseManualTime()
    ->Iterations(3);

} // namespace

BENCHMARK_MAIN();
