#include "eigenproblem.h"
#include "spin_solver_internals.h"

#include "spin/base/tolerances.h"
#include "spin/mesh/geometry.h"
#include "spin/numerics/dirac.h"
#include "spin/numerics/quaternion.h"
#include "spin/solver/ordering_cache.h"
#include "spin/solver/proxy_preview.h"

#include <Eigen/CholmodSupport>
#include <Eigen/Dense>
#include <cfloat>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <future>
#include <mutex>
#include <vector>
#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace spin {

using cd = std::complex<double>;

const char* placementName(Placement p) {
  return p == Placement::Original ? "original" : "unit";
}
bool parsePlacement(const std::string& name, Placement& out) {
  for (Placement p : {Placement::Original, Placement::Unit})
    if (name == placementName(p)) return out = p, true;
  return false;
}

Status SpinSolver::Internals::factorize(EigenVariant variant) {
  // Try without shift first (SpinXForm's exact matrix); a singular E (rho = 0 on a closed surface: constants in
  // the kernel) fails or loses accuracy, so retry with a tiny diagonal shift that keeps the eigenvectors.
  const double scale = meanDiagonal(E);
  for (double relative : kShiftLadder) {
    countFactorization();
    if (factor.factorize(E, relative * scale)) {
      factorValid = true;
      factorVariant = variant;
      factorShift = relative * scale;
      return Status::success();
    }
  }
  factorValid = false;
  return Status::fail(StatusCode::FactorizationFailed,
                      "the Cholesky factorisation of E failed even with a diagonal shift (is rho finite?)");
}

Status SpinSolver::Internals::reconstruct(const Eigen::VectorXcd& lambdaComplex, const SpinOptions& options,
                                          SpinResult& result) {
  const TriMesh& m = *mesh;
  const int nV = m.nVertices();
  Eigen::MatrixX4d lam = fromComplexForm(lambdaComplex);
  const double meanNorm2 = lam.rowwise().squaredNorm().mean();
  if (!(meanNorm2 > 0) || !std::isfinite(meanNorm2))
    return Status::fail(StatusCode::NotConverged, "the similarity field lambda vanished or is not finite");
  lam /= std::sqrt(meanNorm2);
  result.lambda = lam;

  // Eq. 8: new edge vectors, then the Poisson problem L f = b with b_i = -sum_j w_ij e~_ij (Sec. 5.6).
  Eigen::MatrixX3d b = Eigen::MatrixX3d::Zero(nV, 3);
  Eigen::MatrixX3d target(m.nEdges(), 3);
  for (int e = 0; e < m.nEdges(); ++e) {
    const int i = m.edges(e, 0), j = m.edges(e, 1);
    const Quaternion li(lam(i, 0), lam(i, 1), lam(i, 2), lam(i, 3));
    const Quaternion lj(lam(j, 0), lam(j, 1), lam(j, 2), lam(j, 3));
    const Quaternion edge = Quaternion::imaginary((m.V.row(j) - m.V.row(i)).transpose());
    const Quaternion et = (li.conj() * edge * li) * (1.0 / 3.0) + (li.conj() * edge * lj) * (1.0 / 6.0) +
                          (lj.conj() * edge * li) * (1.0 / 6.0) + (lj.conj() * edge * lj) * (1.0 / 3.0);
    const Eigen::RowVector3d t = et.im().transpose();
    target.row(e) = t;
    b.row(i) -= cotW[e] * t;
    b.row(j) += cotW[e] * t;
  }
  Eigen::MatrixX3d f = Eigen::MatrixX3d::Zero(nV, 3);
  f.topRows(nV - 1) = lap.solve(b.topRows(nV - 1));
  if (lap.info() != Eigen::Success || !f.allFinite())
    return Status::fail(StatusCode::FactorizationFailed, "the Poisson solve failed");
  Eigen::MatrixX3d multiplierTerm = Eigen::MatrixX3d::Zero(nV, 3); // C^T mu of the constrained problem
  if (options.boundary != BoundaryCondition::Free && options.exactBoundaryEdges && boundaryTarget.rows() == nV) {
    const Status c = constrainBoundaryEdges(f, multiplierTerm, options.boundaryEdgeWeight);
    if (!c.ok()) return c;
    result.boundaryEdgeWeight = boundaryEdgeWeightUsed;
  }
  result.poissonResidual = safeRatio((laplacian * f + multiplierTerm - b).norm(), b.norm());
  double misfit = 0, norm = 0;
  for (int e = 0; e < m.nEdges(); ++e) {
    misfit += (f.row(m.edges(e, 1)) - f.row(m.edges(e, 0)) - target.row(e)).squaredNorm();
    norm += target.row(e).squaredNorm();
  }
  result.integrabilityResidual = safeRatio(misfit, norm);

  if (options.placement == Placement::Original) {
    Similarity s = bestSimilarity(f, m.V, vertexArea, true, totalArea(f, m.F), faceArea.sum());
    if (options.boundary != BoundaryCondition::Free) {
      // The prescribed tangents fix the orientation: no rotation, or the edges would leave their directions.
      const double w = vertexArea.sum();
      const Eigen::Vector3d cm = (vertexArea.transpose() * f).transpose() / w;
      const Eigen::Vector3d ct = (vertexArea.transpose() * m.V).transpose() / w;
      s.rotation.setIdentity();
      s.translation = ct - s.scale * cm;
    }
    result.positions = s.apply(f);
  } else {
    const Eigen::RowVector3d c = f.colwise().mean();
    f.rowwise() -= c;
    f /= f.rowwise().norm().maxCoeff();
    result.positions = f;
  }
  return Status::success();
}

void SpinSolver::Internals::finish(const Eigen::VectorXcd& lambdaComplex, const SpinOptions& options,
                                   SpinResult& result, Stopwatch& sw) {
  const Status s = reconstruct(lambdaComplex, options, result);
  result.times.poisson = sw.lap();
  if (!s.ok()) {
    result.status = s;
    return;
  }
  lastLambda = lambdaComplex;
  haveLambda = true;
  solvedRhoValid = false; // solve() marks its own
  if (options.computeQuality) {
    result.qcPerFace = quasiConformalError(mesh->V, result.positions, mesh->F);
    const QuasiConformalStats q = quasiConformalStats(result.qcPerFace, faceArea);
    result.qMean = q.mean;
    result.qMax = q.max;
  }
  result.times.quality = sw.lap();
}

// === SpinSolver

namespace {
// glibc serves blocks over 128 KB (a vector of 10k complex numbers) with mmap and returns them with munmap, so
// every temporary of the solve was a fresh mapping whose pages fault in on first touch: measured, two thirds of
// a 14k-vertex preview went to page faults. Freed blocks of any size now stay in the heap for reuse.
void keepLargeBlocksInTheHeap() {
#if defined(__GLIBC__)
  static std::once_flag once;
  std::call_once(once, [] {
    mallopt(M_MMAP_THRESHOLD, 1 << 30);
    mallopt(M_TRIM_THRESHOLD, 1 << 30);
  });
#endif
}
} // namespace

SpinSolver::SpinSolver(std::shared_ptr<const TriMesh> mesh, const CancelToken& cancel,
                       std::shared_ptr<const OrderingCache> orderings)
    : d_(std::make_unique<Internals>()) {
  keepLargeBlocksInTheHeap();
  Internals& d = *d_;
  d.mesh = std::move(mesh);
  const TriMesh& m = *d.mesh;
  if (m.nFaces() == 0 || m.nVertices() < 3) {
    d.setup = Status::invalid("the mesh has no faces");
    return;
  }
  if (!m.problems.empty()) {
    d.setup = Status::invalid("the mesh needs a repair before it can be solved: " + m.problems.summary());
    return;
  }
  if (m.nComponents > 1) {
    setUpParts(cancel, orderings);
    return;
  }
  const auto cancelled = [&] {
    if (!cancel.cancelled()) return false;
    d.setup = Status::cancelled("the set-up was cancelled");
    return true;
  };
  Stopwatch sw;
  d.cotW = cotanWeights(m);
  d.laplacian = cotanLaplacian(m, d.cotW);
  const int n = m.nVertices() - 1;
  const Eigen::SparseMatrix<double> pinned = d.laplacian.topLeftCorner(n, n);
  d.setupTimes.pattern = sw.lap();
  if (cancelled()) return;

  // One fill-reducing ordering for both factorisations: E's pattern is the vertex graph in 2x2 blocks, so
  // nested dissection of the |V|-node graph (the pinned Laplacian's, analysed here for its own factor) ordered
  // in blocks serves E as well as NESDIS of the 2|V|-node graph, at a fraction of the cost (docs/performance.md,
  // "The ordering's fill").
  // From the cache when it holds this connectivity's (the pinned Laplacian analysed in that order: the same
  // fill, no nested dissection); else computed and stored there. The ordering is single-threaded, so it runs
  // on a thread of its own while this one builds E's pattern and the areas, which it does not need.
  std::vector<int> order;
  auto ordered = std::async(std::launch::async, [&] {
    if (orderings && orderings->load(m, n, order) && d.lap.analyzeInOrder(pinned, order)) {
      order = d.lap.permutation(); // as CHOLMOD postordered it
      d.setupTimes.cachedOrderings = 1;
    } else {
      d.lap.analyzePattern(pinned);
      order = d.lap.permutation();
      if (d.lap.info() == Eigen::Success && static_cast<int>(order.size()) == n && orderings)
        (void)orderings->store(m, order); // a cache: a failed write costs only the next set-up's time
    }
  });
  d.faceArea = faceAreas(m.V, m.F);
  d.vertexArea = vertexAreas(m.V, m.F);
  d.standardScale = d.vertexArea.cwiseSqrt().cwiseInverse();
  d.standardScale /= d.standardScale.mean();
  d.ones = Eigen::VectorXd::Ones(m.nVertices());
  d.assembler = std::make_unique<DiracAssembler>(m);
  d.E = d.assembler->pattern();
  d.Enew = d.E;
  d.findSpuriousKernel(); // a coarse open surface's free solutions of rho = 0 besides the identity
  ordered.get();          // rethrows what the ordering threw
  if (d.lap.info() != Eigen::Success || static_cast<int>(order.size()) != n) {
    d.setup = Status::fail(StatusCode::FactorizationFailed, "the ordering of the mesh's vertex graph failed");
    return;
  }
  d.setupTimes.ordering = sw.lap();
  if (cancelled()) return;

  // E's factor is the quaternion-structured one (quaternion_cholesky.h): its supernodes are those of this same
  // vertex graph, and it stores and computes only the even rows of E's complex factor.
  order.push_back(n); // the pinned vertex last
  if (!d.factor.analyze(d.E, order)) {
    d.setup = Status::fail(StatusCode::FactorizationFailed,
                           d.factor.refusedForMemory() ? "not enough memory to solve this mesh: " + d.factor.error() +
                                                             " (" + std::to_string(m.nFaces()) + " faces)"
                                                       : "the symbolic analysis of E failed: " + d.factor.error());
    return;
  }
  d.setupTimes.analysis = sw.lap();
  if (cancelled()) return;

  countFactorization();
  limitCholmodOpenMPThreads();
  d.lap.factorize(pinned);
  if (d.lap.info() != Eigen::Success) {
    d.setup = Status::fail(StatusCode::FactorizationFailed,
                           "the cotan Laplacian could not be factorised (degenerate triangles?)");
    return;
  }
  d.setupTimes.laplacian = sw.lap();
}

SpinSolver::~SpinSolver() = default;
const Status& SpinSolver::setupStatus() const {
  return d_->setup;
}
const SetupTimes& SpinSolver::setupTimes() const {
  return d_->setupTimes;
}
const TriMesh& SpinSolver::mesh() const {
  return *d_->mesh;
}
Eigen::MatrixX3d SpinSolver::boundaryTangents(BoundaryTangent kind) const {
  if (!parts_) return d_->tangents(kind);
  Eigen::MatrixX3d T = Eigen::MatrixX3d::Zero(d_->mesh->nVertices(), 3);
  for (const Parts::Part& p : parts_->parts) {
    if (!p.solver) continue;
    const Eigen::MatrixX3d t = p.solver->boundaryTangents(kind);
    for (size_t i = 0; i < p.vertices.size(); ++i) T.row(p.vertices[i]) = t.row(i);
  }
  return T;
}
void SpinSolver::resetWarmStart() {
  d_->haveLambda = false;
  if (parts_)
    for (Parts::Part& p : parts_->parts)
      if (p.solver) p.solver->resetWarmStart();
}
void SpinSolver::setBoundarySchurLimit(int boundaryVertices) {
  d_->schurLimit = boundaryVertices;
  if (parts_)
    for (Parts::Part& p : parts_->parts)
      if (p.solver) p.solver->setBoundarySchurLimit(boundaryVertices);
}

SpinResult SpinSolver::solve(const Eigen::VectorXd& rho, const SpinOptions& options, const CancelToken& cancel) {
  if (parts_) return solveParts(rho, options, cancel, PartCall::Solve);
  Internals& d = *d_;
  SpinResult result;
  if (!d.setup.ok()) return result.status = d.setup, result;
  const TriMesh& m = *d.mesh;
  if (rho.size() != m.nFaces())
    return result.status = Status::invalid("rho has " + std::to_string(rho.size()) + " values but the mesh has " +
                                           std::to_string(m.nFaces()) + " faces"),
           result;
  if (!rho.allFinite()) return result.status = Status::invalid("rho has a NaN or infinite value"), result;
  if (!(options.tolerance > 0) || options.maxIterations < 1)
    return result.status = Status::invalid("the tolerance must be positive and the iteration cap at least 1"), result;

  Stopwatch sw;
  const Variant& v = variant(options.variant);
  v.problem.assemble(d, rho);
  result.times.assembly = sw.lap();
  if (cancel.cancelled()) return result.status = Status::cancelled(), result;
  if (!m.closed() && options.boundary != BoundaryCondition::Free) {
    if (!v.info.boundaryConditions)
      return result.status = Status::invalid("boundary conditions are implemented for the " +
                                             variantList(&VariantInfo::boundaryConditions) + " variant"),
             result;
    d.solveWithBoundary(rho, options, cancel, result, sw);
    return result;
  }

  result.status = d.factorize(options.variant);
  result.shift = d.factorShift;
  result.times.factorization = sw.lap();
  if (!result.status.ok()) return result;
  if (cancel.cancelled()) return result.status = Status::cancelled(), result;

  const Eigen::VectorXcd start =
      (options.warmStart && d.haveLambda && v.info.warmStart) ? d.lastLambda : onesQuaternion(m.nVertices());
  Eigen::VectorXcd lambda;
  const bool finished = v.problem.solve(d, start, options, cancel, result, lambda);
  result.times.iterations = sw.lap();
  if (!finished) return result;
  if (cancel.cancelled()) return result.status = Status::cancelled(), result;

  const Status keep = result.status;
  d.finish(lambda, options, result, sw);
  if (result.status.ok() && keep.ok()) {
    d.solvedRho = rho;
    d.solvedRhoValid = true;
    ++d.solvedSerial;
    // The proxy's base for the next stroke's previews (one proxy solve, ~0.2 s at 50k faces), timed as iterations.
    if (proxy_ && proxy_->rebase(*this, result.positions, options, cancel)) result.times.iterations += sw.lap();
  }
  if (result.status.ok() && !keep.ok()) result.status = keep; // NotConverged stays visible
  return result;
}

SpinResult SpinSolver::reconstruct(const Eigen::MatrixX4d& lambda, const SpinOptions& options) {
  if (parts_) return reconstructParts(lambda, options);
  Internals& d = *d_;
  SpinResult result;
  if (!d.setup.ok()) return result.status = d.setup, result;
  if (lambda.rows() != d.mesh->nVertices() || !lambda.allFinite())
    return result.status = Status::invalid("lambda needs one finite quaternion per vertex"), result;
  Stopwatch sw;
  const bool had = d.haveLambda, solved = d.solvedRhoValid;
  const Eigen::VectorXcd keep = d.lastLambda;
  d.finish(toComplexForm(lambda), options, result, sw);
  d.haveLambda = had;
  d.lastLambda = keep;
  d.solvedRhoValid = solved;
  return result;
}

SpinResult SpinSolver::preview(const Eigen::VectorXd& rho, const SpinOptions& options, const CancelToken& cancel) {
  if (parts_) return solveParts(rho, options, cancel, PartCall::Preview);
  Internals& d = *d_;
  if (proxy_ && proxy_->status().ok() && d.setup.ok() &&
      (d.mesh->closed() || options.boundary == BoundaryCondition::Free) && variantInfo(options.variant).proxyPreview)
    return proxy_->preview(*this, rho, options, cancel);
  // Under a boundary condition (Sec. 5.7) the preview steps with the last boundary solve's factor (the free
  // factor and the plain reconstruction would show the free boundary's surface); without one yet, it solves.
  const bool constrained = !d.mesh->closed() && options.boundary != BoundaryCondition::Free;
  const bool inputOk = d.setup.ok() && d.haveLambda && rho.size() == d.mesh->nFaces() && rho.allFinite();
  if (constrained) {
    if (!inputOk || !d.boundaryReady() || !variantInfo(options.variant).boundaryConditions)
      return solve(rho, options, cancel);
    SpinResult result;
    result.preview = true;
    Stopwatch sw;
    d.assembler->assemble(rho, d.standardScale, DiracProduct::AhMA, d.Enew);
    result.times.assembly = sw.lap();
    d.previewWithBoundary(rho, d.Enew, options, cancel, result, sw);
    return result;
  }
  // A part with a spurious kernel is small (spin_solver_kernel.cpp): its previews are full solves.
  const bool usable = inputOk && d.factorValid && d.factorVariant == options.variant && d.spuriousKernel.cols() == 0;
  if (!usable) return solve(rho, options, cancel);

  SpinResult result;
  result.preview = true;
  Stopwatch sw;
  // The factor holds S E_old S for this variant (the generalized variant previews with its left side A*A).
  const Eigen::VectorXd& S = variant(options.variant).problem.scale(d);
  d.assembler->assemble(rho, S, DiracProduct::AhMA, d.Enew);
  result.times.assembly = sw.lap();

  // Preconditioned steps with the old factor P = E_old^{-1}: the correction w = P r of the residual
  // r = E_new x - mu x, then the best vector of span{x, Jx, w, Jw} (Rayleigh-Ritz with E_new; J: the right
  // multiplication by the quaternion j, which commutes with E, so the quaternionic line of x is searched, not
  // only its complex multiples). P amplifies E_old's smallest eigenvector (and its J partner) by 1/gamma_old,
  // without bound when E_old was singular (rho = 0 on a closed mesh: the constants), so they are projected out
  // of w first; without that the step only rescales x and the preview shows the old surface.
  // With u = w minus its parts along x and Jx, normalised, {x, Jx, u, Ju} is orthonormal (J is antiunitary with
  // J^2 = -1), and E(Jv) = J(Ev): one product with E_new per step.
  const double diagScale = meanDiagonal(d.Enew);
  Eigen::VectorXcd x = scalePerVertex(d.lastLambda, S, true).normalized();
  const bool deflate = d.factorVector.size() == x.size();
  Eigen::VectorXcd k0, k1;
  if (deflate) k0 = d.factorVector.normalized(), k1 = quaternionJ(k0);
  Eigen::MatrixXcd& B = d.previewBasis;
  Eigen::MatrixXcd& P = d.previewProducts;
  B.resize(x.size(), 4);
  P.resize(x.size(), 4);
  Eigen::VectorXcd Ex = hermitianProduct(d.Enew, x);
  for (int it = 0; it < options.previewIterations; ++it) {
    if (cancel.cancelled()) return result.status = Status::cancelled(), result;
    const double mu = x.dot(Ex).real();
    Eigen::VectorXcd w = Ex - mu * x;
    cancel.report(result.iterations, safeRatio(w.norm(), std::abs(mu))); // of the step's start
    w = d.factor.solve(w);
    ++result.iterations;
    if (deflate) {
      w -= k0.dot(w) * k0;
      w -= k1.dot(w) * k1;
    }
    B.col(0) = x;
    B.col(1) = quaternionJ(x);
    P.col(0) = Ex;
    P.col(1) = quaternionJ(Ex);
    Eigen::VectorXcd Ew = hermitianProduct(d.Enew, w);
    for (int c = 0; c < 2; ++c) { // u = w - x (x^H w) - Jx ((Jx)^H w), and E u alike
      const std::complex<double> h = B.col(c).dot(w);
      w -= h * B.col(c);
      Ew -= h * P.col(c);
    }
    const double n = w.norm();
    int m = 2;
    if (n > 1e-12 * std::max(1.0, x.norm()) && std::isfinite(n)) {
      B.col(2) = w / n;
      B.col(3) = quaternionJ(B.col(2));
      P.col(2) = Ew / n;
      P.col(3) = quaternionJ(P.col(2));
      m = 4;
    }
    const Eigen::MatrixXcd H = B.leftCols(m).adjoint() * P.leftCols(m);
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXcd> small(0.5 * (H + H.adjoint()));
    const Eigen::VectorXcd y = small.eigenvectors().col(0);
    x.noalias() = B.leftCols(m) * y;
    Ex.noalias() = P.leftCols(m) * y;
    const double norm = x.norm();
    x /= norm;
    Ex /= norm;
  }
  Ex = hermitianProduct(d.Enew, x); // afresh, for the reported residual
  result.eigenvalue = x.dot(Ex).real();
  result.eigenResidual = eigenResidual(Ex, x, result.eigenvalue, diagScale);
  result.converged = result.eigenResidual < options.tolerance;
  result.shift = d.factorShift;
  result.times.iterations = sw.lap();
  if (cancel.cancelled()) return result.status = Status::cancelled(), result;
  d.finish(scalePerVertex(x, S, false), options, result, sw);
  return result;
}

// === Nothing to do

namespace {
std::atomic<std::uint64_t> factorizations{0};
}

void countFactorization() {
  factorizations.fetch_add(1, std::memory_order_relaxed);
}

std::uint64_t factorizationCount() {
  return factorizations.load(std::memory_order_relaxed);
}

bool isIdentityRequest(const TriMesh& mesh, const Eigen::VectorXd& rho, const SpinOptions& options) {
  if (rho.size() != mesh.nFaces() || mesh.nFaces() == 0) return false;
  const double c = rho[0];
  if (!std::isfinite(c)) return false;
  for (Eigen::Index f = 0; f < rho.size(); ++f)
    if (rho[f] != c) return false; // -0.0 is 0
  if (c == 0.0) return options.boundary == BoundaryCondition::Free || options.boundary == BoundaryCondition::Keep;
  return mesh.closed() && variantInfo(options.variant).constantRhoKeepsClosed;
}

SpinResult identityResult(const TriMesh& mesh, const SpinOptions& options, double rho) {
  SpinResult r;
  if (mesh.nFaces() == 0 || mesh.nVertices() < 3) return r.status = Status::invalid("the mesh has no faces"), r;
  if (!mesh.problems.empty())
    return r.status = Status::invalid("the mesh needs a repair before it can be solved: " + mesh.problems.summary()), r;
  r.positions = mesh.V;
  if (options.placement == Placement::Unit) { // as the reconstruction places a surface
    const Eigen::RowVector3d c = r.positions.colwise().mean();
    r.positions.rowwise() -= c;
    r.positions /= r.positions.rowwise().norm().maxCoeff();
  }
  r.lambda = Eigen::MatrixX4d::Zero(mesh.nVertices(), 4);
  r.lambda.col(0).setOnes();
  if (rho != 0.0) { // E's eigenvalue of lambda = 1 in the standard scaling V = M_V^{-1/2} / mean(M_V^{-1/2})
    const double k = vertexAreas(mesh.V, mesh.F).cwiseSqrt().cwiseInverse().mean();
    r.eigenvalue = rho * rho / (k * k);
  }
  r.converged = true;
  r.qcPerFace = Eigen::VectorXd::Ones(mesh.nFaces());
  r.boundaryEdgeWeight = options.boundary == BoundaryCondition::Free ? 0.0 : options.boundaryEdgeWeight;
  return r;
}

} // namespace spin
