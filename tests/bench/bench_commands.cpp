// The time of each paper application at about 14k and 55k vertices (docs/performance.md): rho filters,
// projection of a deformation, one Willmore-flow step, boundary-constrained solves and the Dirac spectrum.

#include "spin/mesh/primitives.h"
#include "spin/mesh/tri_mesh.h"
#include "spin/solver/dirac_spectrum.h"
#include "spin/solver/projection.h"
#include "spin/solver/rho_filters.h"
#include "spin/solver/spin_solver.h"
#include "spin/solver/willmore.h"
#include "test_meshes.h"

#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>

namespace {

using namespace spin;

std::shared_ptr<const TriMesh> sphere(int N) { // cube sphere, 6 N^2 + 2 vertices
  return test_support::cubeSphereMesh(N);
}

std::shared_ptr<const TriMesh> cap(int N) { // the cube sphere above z = 0: about half its vertices
  return test_support::cubeSphereCapMesh(N);
}

Eigen::VectorXd bump(const TriMesh& m) {
  return test_support::cornerBumpRho(m, 3.0);
}

void BM_LowPass(benchmark::State& state) { // factorisation of M_F + t L_F and one solve
  const auto m = sphere(static_cast<int>(state.range(0)));
  const Eigen::VectorXd rho = bump(*m);
  Eigen::VectorXd out;
  for (auto _ : state) {
    RhoFilter filter(*m);
    if (!filter.lowPass(rho, 0.01, out).ok()) state.SkipWithError("low-pass failed");
  }
  state.counters["vertices"] = m->nVertices();
}

void BM_Project(benchmark::State& state) { // a squashed sphere projected back (standard variant)
  const auto m = sphere(static_cast<int>(state.range(0)));
  Eigen::MatrixX3d target = m->V;
  target.col(2) *= 0.6;
  for (auto _ : state)
    if (!projectDeformation(m, target, 0.0, SpinOptions{}).status.ok()) state.SkipWithError("projection failed");
  state.counters["vertices"] = m->nVertices();
}

void BM_FlowStep(benchmark::State& state) { // mean curvature + one solve of rho = -t H on a cap
  const auto m = cap(static_cast<int>(state.range(0)));
  SpinSolver solver(m);
  for (auto _ : state) {
    const Eigen::VectorXd H = meanCurvaturePerFace(*m, m->V);
    if (!solver.solve(-0.5 * H, SpinOptions{}).status.ok()) state.SkipWithError("flow step failed");
  }
  state.counters["vertices"] = m->nVertices();
}

void BM_BoundaryKeep(benchmark::State& state) { // the real-form boundary-constrained solve on a cap
  const auto m = cap(static_cast<int>(state.range(0)));
  SpinSolver solver(m);
  SpinOptions o;
  o.boundary = BoundaryCondition::Keep;
  const Eigen::VectorXd rho = bump(*m);
  for (auto _ : state)
    if (!solver.solve(rho, o).status.ok()) state.SkipWithError("solve failed");
  state.counters["vertices"] = m->nVertices();
}

void BM_Spectrum20(benchmark::State& state) { // the 20 smallest |gamma| on an icosahedral sphere
  const auto m = test_support::icosahedralSphereMesh(static_cast<int>(state.range(0))); // 10 n^2 + 2 vertices
  for (auto _ : state)
    if (!diracSpectrum(*m, 20).status.ok()) state.SkipWithError("spectrum failed");
  state.counters["vertices"] = m->nVertices();
}

#define SPIN_SIZES Arg(48)->Arg(96)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(2)
BENCHMARK(BM_LowPass)->SPIN_SIZES;
BENCHMARK(BM_Project)->SPIN_SIZES;
BENCHMARK(BM_FlowStep)->SPIN_SIZES;
BENCHMARK(BM_BoundaryKeep)->SPIN_SIZES;
BENCHMARK(BM_Spectrum20)->Arg(37)->Arg(74)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);

} // namespace

BENCHMARK_MAIN();
