// Stage-by-stage cost of the core solve on generated cube spheres of about 14k, 55k and 220k vertices:
// the per-mesh set-up (pattern, symbolic analysis, Laplacian factor) and the per-update work (assembly,
// numeric factorisation, iterations, Poisson), cold and warm (rho changed on 2 % of the faces), plus the
// live-preview update and peak memory. Run: build/bin/spin_bench_solver  (docs/performance.md).

#include "spin/numerics/quaternion_cholesky.h"

#include "spin/mesh/geometry.h"
#include "spin/mesh/primitives.h"
#include "spin/mesh/tri_mesh.h"
#include "spin/numerics/cholmod_threads.h"
#include "spin/numerics/dirac.h"
#include "spin/solver/proxy_preview.h"
#include "spin/solver/spin_solver.h"
#include "test_meshes.h"

#include <Eigen/CholmodSupport>
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <memory>

namespace {

using namespace spin;

using test_support::cubeSphereMesh; // built once per size
using test_support::twoBumpRho;     // two smooth bumps of rho: what a user paints

// A brush dab: rho raised on the 2 % of the faces nearest to a point.
Eigen::VectorXd dab(const TriMesh& mesh, Eigen::VectorXd rho, double amount) {
  const Eigen::Vector3d c = Eigen::Vector3d(0.3, 0.8, 0.5).normalized();
  std::vector<std::pair<double, int>> d(mesh.nFaces());
  for (int f = 0; f < mesh.nFaces(); ++f) d[f] = {(mesh.V.row(mesh.F(f, 0)).transpose() - c).squaredNorm(), f};
  const int k = mesh.nFaces() / 50;
  std::nth_element(d.begin(), d.begin() + k, d.end());
  for (int i = 0; i < k; ++i) rho[d[i].second] += amount;
  return rho;
}

void peakMemory(benchmark::State& state) {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  state.counters["peak_MB"] = ru.ru_maxrss / 1024.0;
}

void setCounters(benchmark::State& state, const std::map<std::string, double>& sums, int n) {
  for (const auto& [name, value] : sums) state.counters[name] = value / n;
}

void BM_Setup(benchmark::State& state) {
  auto mesh = cubeSphereMesh(static_cast<int>(state.range(0)));
  std::map<std::string, double> t;
  int n = 0;
  for (auto _ : state) {
    SpinSolver solver(mesh);
    if (!solver.setupStatus().ok()) {
      state.SkipWithError(solver.setupStatus().message.c_str());
      break;
    }
    t["pattern_s"] += solver.setupTimes().pattern;
    t["ordering_s"] += solver.setupTimes().ordering;
    t["analysis_s"] += solver.setupTimes().analysis;
    t["laplacian_s"] += solver.setupTimes().laplacian;
    ++n;
  }
  state.counters["vertices"] = mesh->nVertices();
  setCounters(state, t, n);
  peakMemory(state);
}

// The root mean square distance of two surfaces' vertices, relative to the first's bounding-box diagonal.
double relativeDistance(const Eigen::MatrixX3d& a, const Eigen::MatrixX3d& b) {
  const double diagonal = (a.colwise().maxCoeff() - a.colwise().minCoeff()).norm();
  return std::sqrt((a - b).rowwise().squaredNorm().mean()) / diagonal;
}

// mode 0: SpinXForm's work (3 iterations); 1: converged cold; 2: converged warm after a dab; 3: preview after a
// dab with the previous factor; 4: preview after a dab on a proxy of kProxyPreviewFaces (proxy_preview.h). The
// previews report their distance to the dab's converged surface (relativeDistance, measured outside the timing).
void runUpdate(benchmark::State& state, int mode) {
  auto mesh = cubeSphereMesh(static_cast<int>(state.range(0)));
  SpinSolver solver(mesh);
  const Eigen::VectorXd rho = twoBumpRho(*mesh);
  SpinOptions o;
  o.variant = mode == 0 ? EigenVariant::SpinXForm : EigenVariant::Standard;
  o.computeQuality = false;
  std::map<std::string, double> t;
  if (mode == 4) {
    const auto t0 = std::chrono::steady_clock::now();
    if (solver.prepareProxyPreview(0, kProxyPreviewFaces) != 1) {
      state.SkipWithError("no proxy");
      return;
    }
    state.counters["proxy_build_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  solver.solve(rho, o); // a previous solve: the factor and lambda a stroke would start from
  int n = 0, flip = 0;
  for (auto _ : state) {
    state.PauseTiming();
    const Eigen::VectorXd next = (mode >= 2) ? dab(*mesh, rho, (flip++ % 2) ? 0.5 : 0.25) : rho;
    if (mode == 1) solver.resetWarmStart();
    state.ResumeTiming();
    const SpinResult r = mode >= 3 ? solver.preview(next, o) : solver.solve(next, o);
    if (!r.status.ok()) {
      state.SkipWithError(r.status.message.c_str());
      break;
    }
    t["assembly_s"] += r.times.assembly;
    t["factorization_s"] += r.times.factorization;
    t["iterations_s"] += r.times.iterations;
    t["poisson_s"] += r.times.poisson;
    t["solves"] += r.iterations;
    t["residual"] += r.eigenResidual;
    ++n;
    if (mode >= 3) { // the distance; then keep previews relative to the same factor: re-solve outside the timing
      state.PauseTiming();
      t["distance"] += relativeDistance(solver.solve(next, o).positions, r.positions);
      solver.solve(rho, o);
      state.ResumeTiming();
    }
  }
  state.counters["vertices"] = mesh->nVertices();
  setCounters(state, t, n);
  peakMemory(state);
}

void BM_UpdateSpinXForm(benchmark::State& s) {
  runUpdate(s, 0);
}
void BM_UpdateConvergedCold(benchmark::State& s) {
  runUpdate(s, 1);
}
void BM_UpdateConvergedWarm(benchmark::State& s) {
  runUpdate(s, 2);
}
void BM_UpdatePreview(benchmark::State& s) {
  runUpdate(s, 3);
}
void BM_UpdateProxyPreview(benchmark::State& s) {
  runUpdate(s, 4);
}

// Cube-sphere resolutions: 6 N^2 + 2 vertices = 13,826 / 55,298 / 221,186.
// The fill-reducing ordering of E: nested dissection (CHOLMOD's NESDIS), METIS or AMD on the |V|-node vertex
// graph (the pinned Laplacian's pattern) expanded to E's 2x2 blocks, against NESDIS on E's own 2|V|-node graph
// (docs/decisions.md, "One ordering for both factors"). Counters: the ordering's and E's symbolic analysis'
// seconds, the factor's entries (complex, millions) and flops (G), and one numeric factorisation of E for a
// painted rho.
// CHOLMOD's default supernode relaxation throughout, as in the solver.
// CHOLMOD as the solver's factors use it: supernodal, postordered, one ordering method (set by the caller).
void startSupernodal(cholmod_common& c) {
  cholmod_start(&c);
  c.print = 0;
  c.supernodal = CHOLMOD_SUPERNODAL;
  c.postorder = 1;
  c.nmethods = 1;
}

// The solver's ordering (SpinSolver's set-up): the pinned vertex graph's (its Laplacian's pattern) by CHOLMOD's
// `ordering`, the pinned vertex last, expanded to E's 2x2 blocks. Empty when the ordering failed.
std::vector<int> blockOrder(const Eigen::SparseMatrix<double>& pinned, cholmod_common& c, int ordering) {
  const Eigen::SparseMatrix<double> lower = pinned.triangularView<Eigen::Lower>();
  cholmod_sparse Lv = Eigen::viewAsCholmod(lower);
  Lv.stype = -1;
  c.method[0].ordering = ordering;
  cholmod_factor* order = cholmod_analyze(&Lv, &c);
  if (!order) return {};
  const int n = static_cast<int>(pinned.rows());
  const int* p = static_cast<const int*>(order->Perm);
  std::vector<int> blocks(2 * static_cast<size_t>(n + 1));
  for (int k = 0; k <= n; ++k) {
    const int v = k < n ? p[k] : n;
    blocks[2 * k] = 2 * v, blocks[2 * k + 1] = 2 * v + 1;
  }
  cholmod_free_factor(&order, &c);
  return blocks;
}

// SpinXForm's E for the painted rho (upper triangle) and the pinned Laplacian whose pattern the solver orders.
struct PaintedProblem {
  ComplexMatrix E;
  Eigen::SparseMatrix<double> pinned;
};
PaintedProblem paintedProblem(const TriMesh& mesh) {
  PaintedProblem p;
  const int nV = mesh.nVertices(), n = nV - 1;
  DiracAssembler assembler(mesh);
  p.E = assembler.pattern();
  assembler.assemble(twoBumpRho(mesh), Eigen::VectorXd::Ones(nV), DiracProduct::AhMA, p.E);
  p.pinned = cotanLaplacian(mesh).topLeftCorner(n, n);
  return p;
}

void BM_Ordering(benchmark::State& state) {
  auto mesh = cubeSphereMesh(static_cast<int>(state.range(0)));
  const int method = static_cast<int>(state.range(1)); // 0 NESDIS, 1 METIS, 2 AMD (vertex graph); 3 NESDIS on E
  const int nV = mesh->nVertices();
  const auto [E, pinned] = paintedProblem(*mesh);
  cholmod_common c;
  startSupernodal(c);
  std::map<std::string, double> t;
  int runs = 0;
  for (auto _ : state) {
    auto t0 = std::chrono::steady_clock::now();
    const auto lap = [&] {
      const auto now = std::chrono::steady_clock::now();
      const double s = std::chrono::duration<double>(now - t0).count();
      t0 = now;
      return s;
    };
    const ComplexMatrix& Ec = E;
    cholmod_sparse Ev = Eigen::viewAsCholmod(Ec.selfadjointView<Eigen::Upper>());
    cholmod_factor* L = nullptr;
    if (method == 3) {
      c.method[0].ordering = CHOLMOD_NESDIS;
      L = cholmod_analyze(&Ev, &c);
      t["analysis_s"] += lap();
    } else {
      std::vector<int> blocks = blockOrder(pinned, c,
                                           method == 0   ? CHOLMOD_NESDIS
                                           : method == 1 ? CHOLMOD_METIS
                                                         : CHOLMOD_AMD);
      if (blocks.empty()) {
        state.SkipWithError("the vertex graph's ordering failed");
        break;
      }
      t["ordering_s"] += lap();
      c.method[0].ordering = CHOLMOD_GIVEN;
      L = cholmod_analyze_p(&Ev, blocks.data(), nullptr, 0, &c);
      t["analysis_s"] += lap();
    }
    if (!L) {
      state.SkipWithError("the analysis failed");
      break;
    }
    t["nnzL_M"] += c.lnz / 1e6;
    t["flops_G"] += c.fl / 1e9;
    lap();
    if (!cholmod_factorize(&Ev, L, &c) || L->minor != L->n) {
      cholmod_free_factor(&L, &c);
      state.SkipWithError("the factorisation failed");
      break;
    }
    t["factorization_s"] += lap();
    cholmod_free_factor(&L, &c);
    ++runs;
  }
  cholmod_finish(&c);
  state.counters["vertices"] = nV;
  setCounters(state, t, runs);
}

// Partial refactorisation (a route considered for large meshes): when a stroke changes rho on a region, the
// columns of E's factor that change are those of the region's vertices and all their ancestors in the
// elimination tree; a refactor of "the affected subtree only" must redo their supernodes. This measures that
// share of the factorisation's flops (sum over a supernode's columns of its rows squared) in the solver's
// ordering, for a brush region of `radius` (on the unit sphere) at 16 places: the mean and largest share, and the
// region's share of the faces.
// The supernodal factor's knobs, in the solver's ordering (NESDIS of the vertex graph in 2x2 blocks): CHOLMOD's
// supernode relaxation (nrelax, zrelax) and nested dissection's leaf size (nd_small). Per variant: L's stored
// complex entries (true entries plus the relaxation's zeros), the flops, the numeric factorisation (the best of
// two, after one that faults L's pages in) and one solve. Run with OPENBLAS_NUM_THREADS=1 for SpinXForm's
// conditions, 2 for the CLI's.
struct FactorKnobs {
  const char* name;
  size_t nrelax[3];
  double zrelax[3];
  size_t ndSmall;
  int openmpThreads; // limitCholmodOpenMPThreads's argument: 0 the solver's default, -1 CHOLMOD's own 4, or a count
};
constexpr FactorKnobs kKnobs[] = {
    {"default 4/16/48", {4, 16, 48}, {0.8, 0.1, 0.05}, 200, 0},
    {"nrelax 2/8/24", {2, 8, 24}, {0.8, 0.1, 0.05}, 200, 0},
    {"zrelax 0.5/0.05/0.02", {4, 16, 48}, {0.5, 0.05, 0.02}, 200, 0},
    {"nrelax 8/32/96", {8, 32, 96}, {0.8, 0.1, 0.05}, 200, 0},
    {"zrelax 0.9/0.2/0.1", {4, 16, 48}, {0.9, 0.2, 0.1}, 200, 0},
    {"nd_small 100", {4, 16, 48}, {0.8, 0.1, 0.05}, 100, 0},
    {"nd_small 400", {4, 16, 48}, {0.8, 0.1, 0.05}, 400, 0},
    {"nd_small 800", {4, 16, 48}, {0.8, 0.1, 0.05}, 800, 0},
    {"CHOLMOD's 4 OpenMP threads", {4, 16, 48}, {0.8, 0.1, 0.05}, 200, -1},
    {"2 OpenMP threads", {4, 16, 48}, {0.8, 0.1, 0.05}, 200, 2},
};

void BM_FactorKnobs(benchmark::State& state) {
  auto mesh = cubeSphereMesh(static_cast<int>(state.range(0)));
  const FactorKnobs& k = kKnobs[state.range(1)];
  state.SetLabel(k.name);
  const int nV = mesh->nVertices();
  const auto [E, pinned] = paintedProblem(*mesh);
  cholmod_common c;
  startSupernodal(c);
  for (int i = 0; i < 3; ++i) c.nrelax[i] = k.nrelax[i], c.zrelax[i] = k.zrelax[i];
  c.method[0].nd_small = k.ndSmall;
  limitCholmodOpenMPThreads(k.openmpThreads);
  std::map<std::string, double> t;
  int runs = 0;
  for (auto _ : state) {
    std::vector<int> blocks = blockOrder(pinned, c, CHOLMOD_NESDIS);
    const ComplexMatrix& Ec = E;
    cholmod_sparse Ev = Eigen::viewAsCholmod(Ec.selfadjointView<Eigen::Upper>());
    c.method[0].ordering = CHOLMOD_GIVEN;
    cholmod_factor* L = blocks.empty() ? nullptr : cholmod_analyze_p(&Ev, blocks.data(), nullptr, 0, &c);
    if (!L || !cholmod_factorize(&Ev, L, &c) || L->minor != L->n) {
      if (L) cholmod_free_factor(&L, &c);
      state.SkipWithError("the analysis or the factorisation failed");
      break;
    }
    t["stored_M"] += static_cast<double>(L->xsize) / 1e6;
    t["nnzL_M"] += c.lnz / 1e6;
    t["flops_G"] += c.fl / 1e9;
    t["supernodes"] += static_cast<double>(L->nsuper);
    double best = 1e30;
    for (int r = 0; r < 2; ++r) {
      const auto t0 = std::chrono::steady_clock::now();
      cholmod_factorize(&Ev, L, &c);
      best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
    t["factorization_s"] += best;
    cholmod_dense* b = cholmod_ones(L->n, 1, CHOLMOD_COMPLEX, &c);
    const auto t0 = std::chrono::steady_clock::now();
    cholmod_dense* x = cholmod_solve(CHOLMOD_A, L, b, &c);
    t["solve_s"] += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    cholmod_free_dense(&x, &c);
    cholmod_free_dense(&b, &c);
    cholmod_free_factor(&L, &c);
    ++runs;
  }
  cholmod_finish(&c);
  state.counters["vertices"] = nV;
  setCounters(state, t, runs);
}

// E's factorisation as the solver does it, with the quaternion factor (spin/numerics/quaternion_cholesky.h):
// the same E and the same ordering as BM_FactorKnobs' first row (CHOLMOD on E's complex form), so the two rows
// compare the kernels alone. Counters as there: stored complex entries, supernodes, the best of two numeric
// factorisations, one solve.
void BM_QuaternionFactor(benchmark::State& state) {
  auto mesh = cubeSphereMesh(static_cast<int>(state.range(0)));
  const int nV = mesh->nVertices();
  const auto [E, pinned] = paintedProblem(*mesh);
  cholmod_common c;
  startSupernodal(c);
  limitCholmodOpenMPThreads();
  std::map<std::string, double> t;
  int runs = 0;
  for (auto _ : state) {
    const std::vector<int> blocks = blockOrder(pinned, c, CHOLMOD_NESDIS);
    std::vector<int> order(blocks.size() / 2);
    for (size_t k = 0; k < order.size(); ++k) order[k] = blocks[2 * k] / 2;
    solver_detail::QuaternionCholesky q;
    auto t0 = std::chrono::steady_clock::now();
    if (blocks.empty() || !q.analyze(E, order) || !q.factorize(E, 0.0)) {
      state.SkipWithError("the analysis or the factorisation failed");
      break;
    }
    t["analysis_s"] += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    t["stored_M"] += q.storedEntries() / 1e6;
    t["supernodes"] += q.supernodes();
    double best = 1e30;
    for (int r = 0; r < 2; ++r) {
      t0 = std::chrono::steady_clock::now();
      q.factorize(E, 0.0);
      best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
    t["factorization_s"] += best;
    const Eigen::VectorXcd b = Eigen::VectorXcd::Ones(2 * nV);
    t0 = std::chrono::steady_clock::now();
    const Eigen::VectorXcd x = q.solve(b);
    t["solve_s"] += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    t["residual"] += (hermitianProduct(E, x) - b).norm() / b.norm();
    ++runs;
  }
  cholmod_finish(&c);
  state.counters["vertices"] = nV;
  setCounters(state, t, runs);
}

void BM_PartialRefactorShare(benchmark::State& state) {
  auto mesh = cubeSphereMesh(static_cast<int>(state.range(0)));
  const double radius = static_cast<double>(state.range(1)) / 100.0;
  const int nV = mesh->nVertices();
  DiracAssembler assembler(*mesh);
  const ComplexMatrix E = assembler.pattern();
  const Eigen::SparseMatrix<double> pinned = cotanLaplacian(*mesh).topLeftCorner(nV - 1, nV - 1);
  cholmod_common c;
  startSupernodal(c);
  std::vector<int> blocks = blockOrder(pinned, c, CHOLMOD_NESDIS);
  c.method[0].ordering = CHOLMOD_GIVEN;
  cholmod_sparse Ev = Eigen::viewAsCholmod(E.selfadjointView<Eigen::Upper>());
  cholmod_factor* L = blocks.empty() ? nullptr : cholmod_analyze_p(&Ev, blocks.data(), nullptr, 0, &c);
  if (!L || !L->is_super) {
    state.SkipWithError("the analysis failed");
    cholmod_finish(&c);
    return;
  }
  const auto* super = static_cast<const int*>(L->super);
  const auto* pi = static_cast<const int*>(L->pi);
  const auto* rows = static_cast<const int*>(L->s);
  const auto* perm = static_cast<const int*>(L->Perm);
  const int nSuper = static_cast<int>(L->nsuper);
  std::vector<int> superOf(L->n), position(L->n);
  std::vector<double> flops(nSuper);
  std::vector<int> parent(nSuper, -1);
  double total = 0;
  for (int s = 0; s < nSuper; ++s) {
    const int k = super[s + 1] - super[s], m = pi[s + 1] - pi[s];
    for (int j = super[s]; j < super[s + 1]; ++j) superOf[j] = s;
    for (int j = 0; j < k; ++j) flops[s] += static_cast<double>(m - j) * (m - j);
    total += flops[s];
  }
  for (int s = 0; s < nSuper; ++s) {
    const int k = super[s + 1] - super[s], m = pi[s + 1] - pi[s];
    if (m > k) parent[s] = superOf[rows[pi[s] + k]]; // the first row below the supernode's own columns
  }
  for (size_t k = 0; k < L->n; ++k) position[perm[k]] = static_cast<int>(k);
  double meanShare = 0, maxShare = 0, faces = 0;
  int places = 0;
  for (auto _ : state) {
    for (int i = 0; i < 16; ++i, ++places) {
      const double z = -0.9 + 1.8 * (i + 0.5) / 16.0, a = 2.4 * i; // a spiral of places over the sphere
      const Eigen::Vector3d centre(std::sqrt(1 - z * z) * std::cos(a), std::sqrt(1 - z * z) * std::sin(a), z);
      std::vector<char> touched(nSuper, 0);
      int inRegion = 0;
      for (int f = 0; f < mesh->nFaces(); ++f) {
        if ((mesh->V.row(mesh->F(f, 0)).transpose().normalized() - centre).norm() > radius) continue;
        ++inRegion;
        for (int corner = 0; corner < 3; ++corner) touched[superOf[position[2 * mesh->F(f, corner)]]] = 1;
      }
      double redo = 0;
      for (int s = 0; s < nSuper; ++s) { // children come before their parents (postorder)
        if (!touched[s]) continue;
        redo += flops[s];
        if (parent[s] >= 0) touched[parent[s]] = 1;
      }
      meanShare += redo / total;
      maxShare = std::max(maxShare, redo / total);
      faces += static_cast<double>(inRegion) / mesh->nFaces();
    }
  }
  cholmod_free_factor(&L, &c);
  cholmod_finish(&c);
  state.counters["vertices"] = nV;
  state.counters["region_faces_pct"] = 100 * faces / places;
  state.counters["redo_mean_pct"] = 100 * meanShare / places;
  state.counters["redo_max_pct"] = 100 * maxShare; // the largest of all places
}

#define SPIN_SIZES Arg(48)->Arg(96)->Arg(192)->Unit(benchmark::kMillisecond)->UseRealTime()
BENCHMARK(BM_Setup)->SPIN_SIZES->Iterations(2);
BENCHMARK(BM_Ordering)
    ->ArgsProduct({{48, 96, 192, 288}, {0, 1, 2, 3}})
    ->ArgNames({"N", "order"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(1);
BENCHMARK(BM_FactorKnobs)
    ->ArgsProduct({{96, 192, 288}, {0, 1, 2, 3, 4, 5, 6, 7, 8, 9}})
    ->ArgNames({"N", "knobs"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(1);
BENCHMARK(BM_QuaternionFactor)
    ->Arg(96)
    ->Arg(192)
    ->Arg(288)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(1);
BENCHMARK(BM_PartialRefactorShare)
    ->ArgsProduct({{96, 192, 288}, {5, 15, 40}})
    ->ArgNames({"N", "radius_pct"})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);
BENCHMARK(BM_UpdateSpinXForm)->SPIN_SIZES->Iterations(3);
BENCHMARK(BM_UpdateConvergedCold)->SPIN_SIZES->Iterations(3);
BENCHMARK(BM_UpdateConvergedWarm)->SPIN_SIZES->Iterations(3);
BENCHMARK(BM_UpdatePreview)->SPIN_SIZES->Iterations(3);
BENCHMARK(BM_UpdatePreview)->Arg(288)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3); // 995k faces
BENCHMARK(BM_UpdateProxyPreview)
    ->Arg(96)
    ->Arg(192)
    ->Arg(288)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(3);

} // namespace

BENCHMARK_MAIN();
