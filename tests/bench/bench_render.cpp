// Frame time of the textured view on the software rasteriser (OSMesa/llvmpipe) at about 100k and 1M faces,
// and the time from a finished solve to the new surface on screen (upload of positions and normals + a frame).
// Run: build/bin/spin_bench_render  (docs/performance.md).

#include "osmesa_context.h"
#include "spin/mesh/primitives.h"
#include "spin/mesh/tri_mesh.h"
#include "spin/render/renderer.h"
#include "test_meshes.h"

#include <GL/gl.h>
#include <benchmark/benchmark.h>

#include <cmath>
#include <map>
#include <memory>

namespace {

using namespace spin;

struct Scene {
  std::unique_ptr<headless::OsMesaContext> context;
  std::unique_ptr<render::Renderer> renderer;
  TriMesh mesh;
  render::OrbitCamera camera;
};

// A textured cube sphere (UVs from the equirectangular map of the position) in a 1280x800 frame.
Scene& scene(int N) {
  static std::map<int, std::unique_ptr<Scene>> scenes;
  auto& s = scenes[N];
  if (!s) {
    s = std::make_unique<Scene>();
    Eigen::MatrixX3d V;
    Eigen::MatrixX3i F;
    cubeSphere(N, V, F);
    s->mesh = *test_support::buildMesh(V, F);
    s->mesh.hasUV = true;
    s->mesh.cornerUV.resize(F.rows(), 6);
    for (int f = 0; f < F.rows(); ++f)
      for (int c = 0; c < 3; ++c) {
        const Eigen::Vector3d p = V.row(F(f, c));
        s->mesh.cornerUV(f, 2 * c) = 0.5 + std::atan2(p.y(), p.x()) / (2 * M_PI);
        s->mesh.cornerUV(f, 2 * c + 1) = 0.5 + std::asin(std::max(-1.0, std::min(1.0, p.z()))) / M_PI;
      }
    std::string error;
    s->context = headless::OsMesaContext::create(1280, 800, &error);
    s->renderer = render::Renderer::create(&error);
    if (!s->renderer) std::abort();
    s->renderer->setMesh(s->mesh);
    s->camera.frame({0, 0, 0}, 1.0f);
    render::DrawOptions o; // first frame: llvmpipe compiles the shaders, not timed
    o.view = render::View::Checker;
    s->renderer->draw(s->camera, o, {0, 0, 1280, 800});
    glFinish();
  }
  return *s;
}

void BM_FrameTextured(benchmark::State& state) {
  Scene& s = scene(static_cast<int>(state.range(0)));
  render::DrawOptions o;
  o.view = render::View::Checker; // the texture view without a map_Kd: same shader path, UV lookups
  for (auto _ : state) {
    s.renderer->draw(s.camera, o, {0, 0, 1280, 800});
    glFinish();
  }
  state.counters["faces"] = s.mesh.nFaces();
}

void BM_SolveToScreen(benchmark::State& state) {
  Scene& s = scene(static_cast<int>(state.range(0)));
  render::DrawOptions o;
  o.view = render::View::Checker;
  Eigen::MatrixX3d moved = s.mesh.V;
  int k = 0;
  for (auto _ : state) {
    state.PauseTiming();
    moved.col(0) = s.mesh.V.col(0) * (1.0 + 0.01 * (++k % 2));
    state.ResumeTiming();
    s.renderer->updatePositions(render::Surface::Deformed, moved); // normals + upload
    s.renderer->draw(s.camera, o, {0, 0, 1280, 800});
    glFinish();
  }
  state.counters["faces"] = s.mesh.nFaces();
}

// 12 N^2 faces: 101,568 and 1,002,252.
BENCHMARK(BM_FrameTextured)->Arg(92)->Arg(289)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(10);
BENCHMARK(BM_SolveToScreen)->Arg(92)->Arg(289)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(5);

} // namespace

BENCHMARK_MAIN();
