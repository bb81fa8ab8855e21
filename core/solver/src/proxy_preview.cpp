#include "spin/solver/proxy_preview.h"

#include "spin/mesh/bvh.h"
#include "spin/mesh/decimate.h"
#include "spin/mesh/geometry.h"
#include "spin/mesh/stand_in.h"
#include "spin/numerics/quaternion.h"

#include "spin_solver_internals.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace spin {

namespace {

Status cancelledSetup() {
  return Status::cancelled("the proxy's set-up was cancelled");
}

} // namespace

ProxyPreview::~ProxyPreview() = default;

ProxyPreview::ProxyPreview(const TriMesh& fine, int targetFaces, const CancelToken& cancel) {
  status_ = build(fine, targetFaces, cancel); // in the body: build() fills the members declared after status_
}

Status ProxyPreview::build(const TriMesh& fine, int targetFaces, const CancelToken& cancel) {
  const int nV = fine.nVertices(), nF = fine.nFaces();
  if (!fine.solvable() || fine.nComponents != 1) {
    return Status::invalid("the proxy preview needs one connected, solvable surface");
  }
  if (targetFaces < 4 || targetFaces >= nF) {
    return Status::invalid("the proxy must have fewer faces than the mesh (" + std::to_string(nF) + ")");
  }

  // === Decimation: the shortest edges collapsed first, down to the target (decimate.h).
  Decimation dec;
  const Status decimated = decimate(fine, targetFaces, dec, cancel);
  if (!decimated.ok()) return decimated;
  const Eigen::MatrixX3i& kept = dec.F;

  // The kept vertices, renumbered; their positions are the fine mesh's own.
  std::vector<int> local(nV, -1), global;
  for (Eigen::Index t = 0; t < kept.rows(); ++t)
    for (int k = 0; k < 3; ++k)
      if (local[kept(t, k)] < 0) local[kept(t, k)] = static_cast<int>(global.size()), global.push_back(kept(t, k));
  Eigen::MatrixX3d V(global.size(), 3);
  for (size_t i = 0; i < global.size(); ++i) V.row(i) = fine.V.row(global[i]);
  Eigen::MatrixX3i F(kept.rows(), 3);
  for (Eigen::Index t = 0; t < kept.rows(); ++t)
    for (int k = 0; k < 3; ++k) F(t, k) = local[kept(t, k)];
  proxy_ = std::make_shared<TriMesh>();
  const Status built = buildTriMesh(V, F, *proxy_);
  if (!built.ok()) return Status::invalid("the decimated surface is not solvable: " + built.message);
  if (proxy_->nComponents != 1 || proxy_->genus != fine.genus || proxy_->nBoundaryLoops() != fine.nBoundaryLoops())
    return Status::invalid("the decimated surface changed its topology");
  if (cancel.cancelled()) return cancelledSetup();

  // === The maps. Each fine vertex kept by the decimation is a proxy vertex: a corner of a proxy face.
  const int nP = proxy_->nFaces();
  proxyToFine_ = global;
  vertexFace_.assign(nV, -1);
  vertexBary_.setZero(nV, 3);
  for (int t = 0; t < nP; ++t)
    for (int k = 0; k < 3; ++k) {
      const int v = global[F(t, k)];
      if (vertexFace_[v] >= 0) continue;
      vertexFace_[v] = t;
      vertexBary_(v, k) = 1;
    }
  const TriangleBvh bvh(V, F);
  int hint = 0;
  for (int v = 0; v < nV; ++v) {
    if (vertexFace_[v] >= 0) {
      hint = vertexFace_[v];
      continue;
    }
    if ((v & 4095) == 0 && cancel.cancelled()) return cancelledSetup();
    const SurfaceHit h = bvh.nearest(fine.V.row(v).transpose(), hint);
    vertexFace_[v] = hint = h.face;
    vertexBary_.row(v) = h.barycentric.transpose();
  }
  const NearestCoarseFace nearest = [&](int f, const Eigen::Vector3d& c, int) {
    return bvh.nearest(c, vertexFace_[fine.F(f, 0)]).face;
  };
  if (!buildFaceTransfer(fine, kept, nearest, cancel, transfer_)) return cancelledSetup();
  if (cancel.cancelled()) return cancelledSetup();

  solver_ = std::make_unique<SpinSolver>(proxy_, cancel);
  if (!solver_->setupStatus().ok())
    return Status::fail(solver_->setupStatus().code, "the proxy's set-up failed: " + solver_->setupStatus().message);
  return Status::success();
}

Eigen::VectorXd ProxyPreview::transferRho(const Eigen::VectorXd& fineRho) const {
  return transfer_.apply(fineRho);
}

Eigen::MatrixXd ProxyPreview::lift(const Eigen::MatrixXd& perProxyVertex) const {
  const Eigen::Index nV = static_cast<Eigen::Index>(vertexFace_.size());
  Eigen::MatrixXd out(nV, perProxyVertex.cols());
  for (Eigen::Index v = 0; v < nV; ++v) {
    const int t = vertexFace_[v];
    out.row(v) = vertexBary_(v, 0) * perProxyVertex.row(proxy_->F(t, 0)) +
                 vertexBary_(v, 1) * perProxyVertex.row(proxy_->F(t, 1)) +
                 vertexBary_(v, 2) * perProxyVertex.row(proxy_->F(t, 2));
  }
  return out;
}

Eigen::MatrixX4d ProxyPreview::liftLambda(const Eigen::MatrixX4d& proxyLambda) const {
  return lift(proxyLambda);
}

namespace {

Quaternion row(const Eigen::MatrixX4d& q, Eigen::Index i) {
  return {q(i, 0), q(i, 1), q(i, 2), q(i, 3)};
}

/// The quaternion c minimising sum |a_i c - b_i|^2 over the rows (a rotation and a scale of a's field as a whole,
/// the freedom of an eigenvector's quaternionic line): c = sum conj(a_i) b_i / sum |a_i|^2.
Quaternion bestFactor(const Eigen::MatrixX4d& a, const Eigen::MatrixX4d& b, const std::vector<int>& bRows) {
  Quaternion num = Quaternion::real(0);
  double den = 0;
  for (Eigen::Index i = 0; i < a.rows(); ++i) {
    const Quaternion ai = row(a, i);
    num += ai.conj() * row(b, bRows.empty() ? i : bRows[i]);
    den += a.row(i).squaredNorm();
  }
  return den > 0 ? num * (1.0 / den) : Quaternion::real(1);
}

Eigen::MatrixX4d timesRight(const Eigen::MatrixX4d& a, const Quaternion& c) {
  Eigen::MatrixX4d out(a.rows(), 4);
  for (Eigen::Index i = 0; i < a.rows(); ++i) {
    const Quaternion q = row(a, i) * c;
    out.row(i) << q.w, q.x, q.y, q.z;
  }
  return out;
}

} // namespace

namespace {

SpinOptions proxyOptions(const SpinOptions& options) {
  SpinOptions o = options;
  o.computeQuality = false;
  o.tolerance = std::max(options.tolerance, 1e-6); // the proxy's own error is far larger
  o.previewIterations = std::max(options.previewIterations, kProxyPreviewSteps);
  return o;
}

} // namespace

bool ProxyPreview::rebase(const SpinSolver& fine, const Eigen::MatrixX3d& finePositions, const SpinOptions& options,
                          const CancelToken& cancel) {
  base_.valid = false;
  Eigen::MatrixX4d lambda;
  const Eigen::VectorXd* rho = nullptr;
  std::uint64_t serial = 0;
  if (!status_.ok() || !fine.lastSolved(lambda, rho, serial) || finePositions.rows() != fine.mesh().nVertices())
    return false;
  const SpinResult solved = solver_->solve(transferRho(*rho), proxyOptions(options), cancel);
  if (!solved.status.ok()) return false;
  base_.fine = finePositions;
  base_.proxy = solved.positions;
  base_.fineLambda = lambda;
  base_.proxyLambda = timesRight(solved.lambda, bestFactor(solved.lambda, lambda, proxyToFine_));
  base_.serial = serial;
  base_.placement = options.placement;
  base_.valid = true;
  return true;
}

SpinResult ProxyPreview::preview(SpinSolver& fine, const Eigen::VectorXd& fineRho, const SpinOptions& options,
                                 const CancelToken& cancel) {
  SpinResult result;
  if (!status_.ok()) return result.status = status_, result;
  if (fineRho.size() != static_cast<Eigen::Index>(transfer_.target.size()) || !fineRho.allFinite())
    return result.status = Status::invalid("rho needs one finite value per face"), result;
  Stopwatch sw;
  // The base: the last fine solve's, when this proxy was rebased after it; else the input (rho = 0).
  const std::uint64_t serial = fine.lastSolvedSerial(); // not lastSolved(): no copy of lambda per preview
  const bool based = base_.valid && base_.placement == options.placement && serial != 0 && serial == base_.serial;
  if (!based) base_.valid = false;
  const Eigen::VectorXd rho = transferRho(fineRho);
  result.times.assembly = sw.lap();
  // Steps with the proxy's factor of its base (rebase()'s solve); a solve where there is none yet.
  const SpinResult solved = solver_->preview(rho, proxyOptions(options), cancel);
  if (!solved.status.ok()) return result.status = solved.status, result;
  result.times.iterations = sw.lap(); // the proxy's whole preview (its reconstruction included)
  if (cancel.cancelled()) return result.status = Status::cancelled(), result;
  if (!based) {
    // No base: the whole deformation is the proxy's. Its displacement, lifted, would show the proxy's edges as
    // creases (the kinks of a piecewise linear field), so its lambda is lifted and integrated on the fine mesh
    // (the fine Poisson solve with the pre-factored Laplacian: 0.25 s at a million faces).
    const double proxyTime = result.times.iterations, transfer = result.times.assembly;
    result = fine.reconstruct(liftLambda(solved.lambda), options);
    if (!result.status.ok()) return result;
    result.times.assembly = transfer;
    result.times.iterations = proxyTime;
  } else {
    // The change since the base, lifted: positions moved by the proxy's displacement, lambda by its change (the
    // proxy's lambda aligned to its base first: an eigenvector is defined up to a quaternion factor).
    result.positions = base_.fine + lift(solved.positions - base_.proxy);
    const Eigen::MatrixX4d aligned = timesRight(solved.lambda, bestFactor(solved.lambda, base_.proxyLambda, {}));
    result.lambda = base_.fineLambda + lift(aligned - base_.proxyLambda);
    result.times.poisson = sw.lap();
  }
  if (based && options.computeQuality) {
    result.qcPerFace = quasiConformalError(fine.mesh().V, result.positions, fine.mesh().F);
    const QuasiConformalStats q = quasiConformalStats(result.qcPerFace, transfer_.fineArea);
    result.qMean = q.mean;
    result.qMax = q.max;
  }
  result.times.quality = sw.lap();
  result.preview = true;
  result.converged = false;
  result.eigenvalue = solved.eigenvalue;
  result.eigenResidual = solved.eigenResidual;
  result.iterations = solved.iterations;
  return result;
}

// === SpinSolver's side of the proxy (here, to keep spin_solver.cpp to the solve itself)

bool SpinSolver::lastSolved(Eigen::MatrixX4d& lambda, const Eigen::VectorXd*& rho, std::uint64_t& serial) const {
  if (parts_ || !d_->haveLambda || !d_->solvedRhoValid) return false;
  lambda = fromComplexForm(d_->lastLambda);
  rho = &d_->solvedRho;
  serial = d_->solvedSerial;
  return true;
}

int SpinSolver::prepareProxyPreview(int minFaces, int targetFaces, const CancelToken& cancel) {
  if (!d_->setup.ok()) return 0;
  if (parts_) {
    int n = 0;
    for (Parts::Part& part : parts_->parts) {
      if (!part.solver) continue;
      const int k = part.solver->prepareProxyPreview(minFaces, targetFaces, cancel);
      d_->setupTimes.proxy += part.solver->setupTimes().proxy;
      if (k < 0) return -1;
      n += k;
    }
    return n;
  }
  if (proxy_) return proxy_->status().ok() ? 1 : 0;
  if (d_->mesh->nFaces() < minFaces) return 0;
  Stopwatch sw;
  auto proxy = std::make_unique<ProxyPreview>(*d_->mesh, targetFaces, cancel);
  d_->setupTimes.proxy = sw.lap();
  if (proxy->status().code == StatusCode::Cancelled) return -1;
  proxy_ = std::move(proxy); // kept when it failed, so it is not tried again
  return proxy_->status().ok() ? 1 : 0;
}

int SpinSolver::proxyPreviewParts() const {
  if (!parts_) return proxy_ && proxy_->status().ok() ? 1 : 0;
  int n = 0;
  for (const Parts::Part& part : parts_->parts)
    if (part.solver) n += part.solver->proxyPreviewParts();
  return n;
}

std::uint64_t SpinSolver::lastSolvedSerial() const {
  return parts_ || !d_->haveLambda || !d_->solvedRhoValid ? 0 : d_->solvedSerial;
}

} // namespace spin
