// Dragging the boundary (docs/performance.md, with its goals): on a cube-sphere cap of about 28k and 110k
// faces with a bump of rho, the targets of three handles turned a little more each iteration (a handle's twist
// and tilt blended along the rim), as a drag does:
//   DragPreview   the live preview of new targets (rho unchanged): goal <= 100 ms at 28k, <= 400 ms at 110k
//   DragRelease   the converged solve of new targets (the release): goal <= 0.5 s at 28k
//   NewRho        the converged solve after a change of rho (a stroke under a boundary condition)
// each through the boundary's Schur complement (the default), with exact boundary edges, and through the
// reduced matrix's own factor (the route beyond 1200 boundary vertices). A preview's
// counter `error`: its largest distance from the converged surface over the drag (the cap's radius is 1).

#include "spin/mesh/geometry.h"
#include "spin/mesh/primitives.h"
#include "spin/mesh/tri_mesh.h"
#include "spin/solver/boundary_edit.h"
#include "spin/solver/spin_solver.h"
#include "test_meshes.h"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <memory>

namespace {

using namespace spin;

std::shared_ptr<const TriMesh> cap(int N) { // the cube sphere (12 N^2 faces) above z = 0: 6 N^2 faces
  return test_support::cubeSphereCapMesh(N);
}

Eigen::VectorXd bump(const TriMesh& m, double amplitude) {
  return test_support::cornerBumpRho(m, amplitude);
}

// The targets of three handles on the rim, the first turned by `degrees` (twist) and half of it (tilt).
std::vector<Eigen::Vector3d> targets(const TriMesh& m, const Eigen::MatrixX3d& T, const Eigen::MatrixX3d& N,
                                     double degrees) {
  const std::vector<int>& loop = m.boundaryLoops[0];
  const std::size_t n = loop.size();
  Eigen::VectorXd twist, tilt;
  interpolateHandles(m, {{loop[0], degrees, 0.5 * degrees}, {loop[n / 3], 0, 0}, {loop[2 * n / 3], 0, 0}}, twist, tilt);
  return turnedTangents(m, T, N, twist, tilt);
}

enum class Kind { DragPreview, DragRelease, NewRho };

void run(benchmark::State& state, Kind kind, bool exactEdges, bool reducedFactor) {
  const auto m = cap(static_cast<int>(state.range(0)));
  SpinSolver solver(m);
  if (reducedFactor) solver.setBoundarySchurLimit(0);
  SpinOptions o;
  o.boundary = BoundaryCondition::Given;
  o.exactBoundaryEdges = exactEdges;
  const Eigen::MatrixX3d T = solver.boundaryTangents(o.boundaryTangent), N = vertexNormals(m->V, m->F);
  o.targetTangents = targets(*m, T, N, 0);
  Eigen::VectorXd rho = bump(*m, 3.0);
  if (!solver.solve(rho, o).status.ok()) state.SkipWithError("the first solve failed");
  double degrees = 0, worst = 0;
  std::unique_ptr<SpinSolver> reference; // a preview's distance from the converged surface, outside the timing
  for (auto _ : state) {
    degrees += 2;
    if (kind == Kind::NewRho)
      rho = bump(*m, 3.0 + 0.1 * degrees);
    else
      o.targetTangents = targets(*m, T, N, degrees);
    const SpinResult r = kind == Kind::DragPreview ? solver.preview(rho, o) : solver.solve(rho, o);
    if (!r.status.ok()) state.SkipWithError(r.status.message.c_str());
    if (kind == Kind::DragPreview) {
      state.PauseTiming();
      if (!reference) reference = std::make_unique<SpinSolver>(m);
      const SpinResult c = reference->solve(rho, o);
      worst = std::max(worst, (c.positions - r.positions).rowwise().norm().maxCoeff()); // the cap's radius is 1
      state.ResumeTiming();
    }
  }
  state.counters["faces"] = m->nFaces();
  if (kind == Kind::DragPreview) state.counters["error"] = worst;
}

void BM_DragPreview(benchmark::State& s) {
  run(s, Kind::DragPreview, false, false);
}
void BM_DragRelease(benchmark::State& s) {
  run(s, Kind::DragRelease, false, false);
}
void BM_NewRho(benchmark::State& s) {
  run(s, Kind::NewRho, false, false);
}
void BM_DragPreviewExactEdges(benchmark::State& s) {
  run(s, Kind::DragPreview, true, false);
}
void BM_DragReleaseExactEdges(benchmark::State& s) {
  run(s, Kind::DragRelease, true, false);
}
void BM_DragPreviewReducedFactor(benchmark::State& s) {
  run(s, Kind::DragPreview, false, true);
}
void BM_DragReleaseReducedFactor(benchmark::State& s) {
  run(s, Kind::DragRelease, false, true);
}
void BM_NewRhoReducedFactor(benchmark::State& s) {
  run(s, Kind::NewRho, false, true);
}

// N = 68: 27744 faces; N = 135: 109350 faces.
#define SPIN_CAPS Arg(68)->Arg(135)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(5)
BENCHMARK(BM_DragPreview)->SPIN_CAPS;
BENCHMARK(BM_DragRelease)->SPIN_CAPS;
BENCHMARK(BM_NewRho)->SPIN_CAPS;
BENCHMARK(BM_DragPreviewExactEdges)->SPIN_CAPS;
BENCHMARK(BM_DragReleaseExactEdges)->SPIN_CAPS;
BENCHMARK(BM_DragPreviewReducedFactor)->SPIN_CAPS;
BENCHMARK(BM_DragReleaseReducedFactor)->SPIN_CAPS;
BENCHMARK(BM_NewRhoReducedFactor)->SPIN_CAPS;

} // namespace

BENCHMARK_MAIN();
