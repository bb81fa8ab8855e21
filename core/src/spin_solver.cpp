#include "spin/spin_solver.h"

#include "spin/dirac.h"
#include "spin/geometry.h"
#include "spin/quaternion.h"

#include <Eigen/CholmodSupport>
#include <Eigen/Dense>
#include <cfloat>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <mutex>
#include <vector>
#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace spin {

using cd = std::complex<double>;

const char* variantName(EigenVariant v) {
  switch (v) {
  case EigenVariant::Standard:
    return "standard";
  case EigenVariant::Generalized:
    return "generalized";
  case EigenVariant::SpinXForm:
    return "spinxform";
  }
  return "?";
}
const char* placementName(Placement p) {
  return p == Placement::Original ? "original" : "unit";
}
bool parseVariant(const std::string& name, EigenVariant& out) {
  for (EigenVariant v : {EigenVariant::Standard, EigenVariant::Generalized, EigenVariant::SpinXForm})
    if (name == variantName(v)) return out = v, true;
  return false;
}
bool parsePlacement(const std::string& name, Placement& out) {
  for (Placement p : {Placement::Original, Placement::Unit})
    if (name == placementName(p)) return out = p, true;
  return false;
}

namespace {

class Stopwatch {
public:
  double lap() {
    const auto now = std::chrono::steady_clock::now();
    const double s = std::chrono::duration<double>(now - last_).count();
    last_ = now;
    return s;
  }

private:
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

// Complex vector of lambda = 1 at every vertex.
Eigen::VectorXcd onesQuaternion(int nV) {
  Eigen::VectorXcd x = Eigen::VectorXcd::Zero(2 * nV);
  for (int v = 0; v < nV; ++v) x[2 * v] = 1.0;
  return x;
}

// Scales each vertex's pair (r1, r2) by s_v.
Eigen::VectorXcd scalePerVertex(const Eigen::VectorXcd& x, const Eigen::VectorXd& s, bool divide) {
  Eigen::VectorXcd y(x.size());
  for (int v = 0; v < s.size(); ++v) {
    const double f = divide ? 1.0 / s[v] : s[v];
    y[2 * v] = x[2 * v] * f;
    y[2 * v + 1] = x[2 * v + 1] * f;
  }
  return y;
}

double meanDiagonal(const ComplexMatrix& upper) {
  double sum = 0;
  for (int col = 0; col < upper.outerSize(); ++col) {
    const int last = upper.outerIndexPtr()[col + 1] - 1; // the diagonal is the last entry of its column
    sum += upper.valuePtr()[last].real();
  }
  return sum / upper.outerSize();
}

// 1-norm (= infinity norm) of a Hermitian matrix stored as its upper triangle.
double hermitianNorm1(const ComplexMatrix& upper) {
  Eigen::VectorXd sums = Eigen::VectorXd::Zero(upper.cols());
  for (int col = 0; col < upper.outerSize(); ++col)
    for (int p = upper.outerIndexPtr()[col]; p < upper.outerIndexPtr()[col + 1]; ++p) {
      const int row = upper.innerIndexPtr()[p];
      const double a = std::abs(upper.valuePtr()[p]);
      sums[col] += a;
      if (row != col) sums[row] += a;
    }
  return sums.maxCoeff();
}

// The smallest relative residual double precision can show for an eigenvalue gamma of E: rounding in E x alone
// is about eps |E| |x|, so |E x - gamma x| / (|gamma| |x|) cannot fall much below eps |E| / |gamma|. On fine
// meshes gamma / |E| ~ h^2 is small and this floor can exceed the requested tolerance (2.5e-10 at 220k
// vertices); a residual at the floor is as converged as the arithmetic allows.
double residualFloor(double normE, double gamma) {
  return gamma != 0 ? 8.0 * DBL_EPSILON * normE / std::abs(gamma) : 0.0;
}

struct EigenRun {
  Status status;
  Eigen::VectorXcd x;
  double gamma = 0, residual = 0, floor = 0;
  int solves = 0;
  bool converged = false;
};

using Apply = std::function<void(const Eigen::VectorXcd&, Eigen::VectorXcd&)>;

// Relative residual |E x - gamma x| / (|gamma| |x|); for gamma ~ 0 (E singular: rho already integrable) the
// backward error |E x| / (mean diag(E) |x|) instead, which is the only meaningful measure there.
double eigenResidual(const Eigen::VectorXcd& Ex, const Eigen::VectorXcd& x, double gamma, double diagScale) {
  const double denom = std::abs(gamma) > 1e-9 * diagScale ? std::abs(gamma) : diagScale;
  return (Ex - gamma * x).norm() / (denom * x.norm());
}

// Smallest eigenpair of the Hermitian E by Lanczos on the shift-inverted operator S = (E + s)^{-1} (applied by
// `applyInverse`, one factor solve), with full reorthogonalisation and restarts every kMaxBasis vectors. Each
// step extracts the Ritz vector of the largest Ritz value of S and checks the true residual with E, so the
// stopping test is exactly the reported residual. Far fewer solves than plain inverse iteration for the same
// tolerance (the README has the measurements).
EigenRun lanczosSmallest(const Apply& applyInverse, const ComplexMatrix& E, Eigen::VectorXcd x0, double tol,
                         int maxSolves, double diagScale, const CancelToken& cancel) {
  constexpr int kMaxBasis = 24;
  EigenRun run;
  const double normE = hermitianNorm1(E);
  std::vector<Eigen::VectorXcd> Q;
  std::vector<double> alpha, beta;
  Eigen::VectorXcd w;
  x0.normalize();
  Q.push_back(x0);
  run.x = x0;
  while (run.solves < maxSolves) {
    if (cancel.cancelled()) return run.status = Status::fail(StatusCode::Cancelled, "cancelled"), run;
    const int k = static_cast<int>(Q.size()) - 1;
    applyInverse(Q[k], w);
    ++run.solves;
    alpha.push_back(Q[k].dot(w).real()); // dot() conjugates its left argument
    for (int pass = 0; pass < 2; ++pass)
      for (const auto& q : Q) w -= q.dot(w) * q;
    beta.push_back(w.norm());

    const int m = k + 1;
    Eigen::MatrixXd T = Eigen::MatrixXd::Zero(m, m);
    for (int i = 0; i < m; ++i) {
      T(i, i) = alpha[i];
      if (i + 1 < m) T(i, i + 1) = T(i + 1, i) = beta[i];
    }
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> tri(T);
    const Eigen::VectorXd y = tri.eigenvectors().col(m - 1); // largest Ritz value of S: smallest of E
    Eigen::VectorXcd x = Eigen::VectorXcd::Zero(x0.size());
    for (int i = 0; i < m; ++i) x += y[i] * Q[i];
    x.normalize();
    const Eigen::VectorXcd Ex = hermitianProduct(E, x);
    run.gamma = x.dot(Ex).real();
    run.residual = eigenResidual(Ex, x, run.gamma, diagScale);
    run.x = x;
    cancel.report(run.solves, run.residual);
    if (!std::isfinite(run.residual))
      return run.status = Status::fail(StatusCode::NotConverged, "the eigen iteration produced NaN"), run;
    const bool nearZero = std::abs(run.gamma) <= 1e-9 * diagScale; // the backward error is measured then
    run.floor = nearZero ? 0.0 : residualFloor(normE, run.gamma);
    if (run.residual < std::max(tol, run.floor)) return run.converged = true, run;

    const bool invariant = beta.back() <= 1e-14 * std::abs(tri.eigenvalues()[m - 1]);
    if (invariant || m == kMaxBasis) { // restart from the current Ritz vector
      Q.assign(1, x);
      alpha.clear();
      beta.clear();
    } else {
      Q.push_back(w / beta.back());
    }
  }
  run.status =
      Status::fail(StatusCode::NotConverged, "the eigen solve stopped after " + std::to_string(run.solves) +
                                                 " solves at relative residual " + std::to_string(run.residual));
  return run;
}

// CHOLMOD's supernodal factor with access to its storage, so set-up can allocate and touch it once per mesh
// (on this machine the first-touch page faults of L made the first numeric factorisation ~2x slower).
template <typename Matrix, int UpLo>
class SupernodalFactor : public Eigen::CholmodSupernodalLLT<Matrix, UpLo> {
public:
  explicit SupernodalFactor(bool nestedDissection) {
    cholmod_common& c = this->cholmod();
    c.print = 0;                   // failures come back as a Status, not as text on stderr
    if (!nestedDissection) return; // CHOLMOD's defaults: AMD, METIS when AMD fills in too much
    // Nested dissection gave 30 % fewer flops than AMD at 14k vertices and matched METIS at 220k; larger relaxed
    // supernodes (CHOLMOD's defaults are 4/16/48) run BLAS-3 on bigger blocks: 1.3-1.6x faster factorisations
    // on 2 cores (README, "Benchmarks").
    c.nmethods = 1;
    c.method[0].ordering = CHOLMOD_NESDIS;
    c.postorder = 1;
    c.nrelax[0] = 16;
    c.nrelax[1] = 48;
    c.nrelax[2] = 128;
  }
  // Turns the symbolic factor into numeric supernodal storage and writes zeros into it.
  bool allocateNumeric(int xtype) {
    cholmod_factor* L = this->m_cholmodFactor;
    if (!L) return false;
    if (!cholmod_change_factor(xtype, 1, 1, 1, 1, L, &this->cholmod())) return false;
    const size_t doubles = L->xsize * (xtype == CHOLMOD_COMPLEX ? 2 : 1);
    std::fill(static_cast<double*>(L->x), static_cast<double*>(L->x) + doubles, 0.0);
    return true;
  }
};

} // namespace

// === Internals

struct SpinSolver::Internals {
  std::shared_ptr<const TriMesh> mesh;
  Status setup;
  SetupTimes setupTimes;

  Eigen::VectorXd faceArea, vertexArea;
  Eigen::VectorXd standardScale; // V = M_V^{-1/2} rescaled to mean 1 (Eq. 7)
  Eigen::VectorXd ones;
  Eigen::VectorXd cotW; // per edge
  std::unique_ptr<DiracAssembler> assembler;

  ComplexMatrix E, Enew, R; // values of the factored matrix; preview scratch; right side of Eq. 6
  SupernodalFactor<ComplexMatrix, Eigen::Upper> factor{true};
  bool factorValid = false;
  EigenVariant factorVariant = EigenVariant::Standard;
  double factorShift = 0;

  Eigen::SparseMatrix<double> laplacian;                                  // full, for residuals
  SupernodalFactor<Eigen::SparseMatrix<double>, Eigen::Lower> lap{false}; // last vertex pinned; factored once

  bool haveLambda = false;
  Eigen::VectorXcd lastLambda; // complex form of the last lambda (not scaled by V)
  // The smallest eigenvector of the factored matrix (scaled form), from the solve that factorised it: the
  // direction the factor amplifies most, deflated out of the preview's corrections.
  Eigen::VectorXcd factorVector;
  Eigen::MatrixXcd previewBasis, previewProducts; // #2V x 4 work space of preview(), kept between calls

  const Eigen::VectorXd& scaleFor(EigenVariant v) const { return v == EigenVariant::Standard ? standardScale : ones; }

  Status factorize(EigenVariant variant);
  void solveWithBoundary(const SpinOptions& options, const CancelToken& cancel, SpinResult& result, Stopwatch& sw);
  Eigen::MatrixX3d tangents() const;
  // The unit target tangents of the boundary vertices of the last boundary-constrained solve (#V, zero inside):
  // the reconstruction makes every boundary edge parallel to the target at its start.
  Eigen::MatrixX3d boundaryTarget;
  SupernodalFactor<Eigen::SparseMatrix<double>, Eigen::Upper> boundaryFactor{false}; // real reduced form; AMD
  bool boundaryAnalyzed = false;
  Eigen::Index boundaryFactorSize = 0;
  double constraintResidual = 0; // of the last constrained reconstruction: worst |sin| of an edge's angle
  Status constrainBoundaryEdges(Eigen::MatrixX3d& f, Eigen::MatrixX3d& multiplierTerm);
  Status reconstruct(const Eigen::VectorXcd& lambdaComplex, const SpinOptions& options, SpinResult& result);
  void finish(const Eigen::VectorXcd& lambdaComplex, const SpinOptions& options, SpinResult& result, Stopwatch& sw);
};

Status SpinSolver::Internals::factorize(EigenVariant variant) {
  // Try without shift first (SpinXForm's exact matrix); a singular E (rho = 0 on a closed surface: constants in
  // the kernel) fails or loses accuracy, so retry with a tiny diagonal shift that keeps the eigenvectors.
  const double scale = meanDiagonal(E);
  for (double relative : {0.0, 1e-12, 1e-9, 1e-6}) {
    factor.setShift(relative * scale);
    factor.factorize(E);
    if (factor.info() == Eigen::Success) {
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

Eigen::MatrixX3d SpinSolver::Internals::tangents() const {
  Eigen::MatrixX3d T = Eigen::MatrixX3d::Zero(mesh->nVertices(), 3);
  for (const std::vector<int>& loop : mesh->boundaryLoops)
    for (size_t i = 0; i < loop.size(); ++i) {
      const int a = loop[i], b = loop[(i + 1) % loop.size()];
      T.row(a) = (mesh->V.row(b) - mesh->V.row(a)).normalized();
    }
  return T;
}

// Sec. 5.7: at a boundary vertex lambda = W (a + b T~) with real a, b, where W = cos(theta/2) + w sin(theta/2)
// turns T into T~. U maps the reduced unknowns (4 per interior vertex, 2 per boundary vertex) to lambda, and
// Eq. 7 becomes (AVU)*(AVU) l^ = gamma l^ with lambda = V U l^. The pair (a, b) is real, which the complex form
// cannot express, so this path works on the real 4|V| form (stored as complex with zero imaginary parts to
// reuse the Lanczos solver); it is correct rather than fast.
void SpinSolver::Internals::solveWithBoundary(const SpinOptions& options, const CancelToken& cancel, SpinResult& result,
                                              Stopwatch& sw) {
  const TriMesh& m = *mesh;
  const int nV = m.nVertices();
  const Eigen::MatrixX3d T = tangents();
  const Eigen::MatrixX3d N = vertexNormals(m.V, m.F);
  // Unknown offsets: 4 per interior vertex, 2 per boundary vertex.
  std::vector<int> offset(nV + 1, 0);
  for (int v = 0; v < nV; ++v) offset[v + 1] = offset[v] + (m.isBoundaryVertex[v] ? 2 : 4);
  const int nDof = offset[nV];
  boundaryTarget = Eigen::MatrixX3d::Zero(nV, 3);
  std::vector<Eigen::Triplet<double>> u;
  for (int v = 0; v < nV; ++v) {
    if (!m.isBoundaryVertex[v]) {
      for (int k = 0; k < 4; ++k) u.emplace_back(4 * v + k, offset[v] + k, 1.0);
      continue;
    }
    const Eigen::Vector3d t = T.row(v).transpose();
    Eigen::Vector3d target = t;
    if (options.boundary == BoundaryCondition::Rotate) {
      const double angle = options.rotateDegrees * M_PI / 180.0;
      const Eigen::Vector3d n = N.row(v).transpose();
      target = std::cos(angle) * t + std::sin(angle) * n.cross(t) + (1 - std::cos(angle)) * n.dot(t) * n;
    } else if (options.boundary == BoundaryCondition::Given) {
      if (static_cast<int>(options.targetTangents.size()) != nV) {
        result.status = Status::invalid("target tangents: one per vertex is needed");
        return;
      }
      target = options.targetTangents[v];
      if (!target.allFinite() || target.norm() < 1e-12) {
        result.status = Status::invalid("the target tangent at vertex " + std::to_string(m.vertexToObj[v] + 1) +
                                        " is zero or not finite");
        return;
      }
    }
    target.normalize();
    boundaryTarget.row(v) = target.transpose();
    // W with conj(W) T W = T~ (the rotation taking T to T~); for T~ = -T any axis orthogonal to T.
    const double c = std::max(-1.0, std::min(1.0, t.dot(target)));
    const double theta = std::acos(c);
    Eigen::Vector3d w = t.cross(target);
    if (w.norm() < 1e-12) w = N.row(v).transpose().cross(t); // parallel or opposite tangents
    if (w.norm() < 1e-12) w = t.unitOrthogonal();
    w.normalize();
    Quaternion W(std::cos(theta / 2), -w.x() * std::sin(theta / 2), -w.y() * std::sin(theta / 2),
                 -w.z() * std::sin(theta / 2));
    const Quaternion c1 = W, c2 = W * Quaternion::imaginary(target);
    const double col1[4] = {c1.w, c1.x, c1.y, c1.z}, col2[4] = {c2.w, c2.x, c2.y, c2.z};
    for (int k = 0; k < 4; ++k) {
      u.emplace_back(4 * v + k, offset[v], col1[k]);
      u.emplace_back(4 * v + k, offset[v] + 1, col2[k]);
    }
  }
  Eigen::SparseMatrix<double> U(4 * nV, nDof);
  U.setFromTriplets(u.begin(), u.end());

  // The real symmetric 4|V| form of E = V A^H M_F A V from the complex upper triangle.
  std::vector<Eigen::Triplet<double>> e;
  for (int col = 0; col < E.outerSize(); col += 2) {
    const int k = col / 2;
    for (int p = E.outerIndexPtr()[col]; p < E.outerIndexPtr()[col + 1]; p += 2) {
      const int j = E.innerIndexPtr()[p] / 2;
      const Quaternion q = j == k ? Quaternion::real(E.valuePtr()[p].real())
                                  : Quaternion::fromComplex(E.valuePtr()[p], E.valuePtr()[p + 1]);
      const Eigen::Matrix4d block = q.leftMatrix();
      for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) {
          if (block(r, c) == 0.0) continue;
          e.emplace_back(4 * j + r, 4 * k + c, block(r, c));
          if (j != k) e.emplace_back(4 * k + c, 4 * j + r, block(r, c));
        }
      if (j == k) break; // the diagonal block is the last of its column
    }
  }
  Eigen::SparseMatrix<double> Er(4 * nV, 4 * nV);
  Er.setFromTriplets(e.begin(), e.end());
  const Eigen::SparseMatrix<double> Ut = U.transpose();
  const Eigen::SparseMatrix<double> Ered = Ut * Er * U;
  ComplexMatrix Ec = ComplexMatrix(Ered.cast<std::complex<double>>()).triangularView<Eigen::Upper>();
  Ec.makeCompressed();
  result.times.assembly += sw.lap();
  if (cancel.cancelled()) return void(result.status = Status::fail(StatusCode::Cancelled, "cancelled"));

  // The reduced matrix is real: a real factorisation (a quarter of the complex one's flops), its symbolic
  // analysis kept for the next solve on this mesh (the pattern depends only on which vertices are boundary).
  Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>, Eigen::Upper>& f = boundaryFactor;
  const Eigen::SparseMatrix<double> upper = Ered.triangularView<Eigen::Upper>();
  if (!boundaryAnalyzed || boundaryFactorSize != upper.rows()) {
    f.analyzePattern(upper);
    boundaryAnalyzed = f.info() == Eigen::Success;
    boundaryFactorSize = upper.rows();
  }
  double diag = 0;
  for (int i = 0; i < Ered.rows(); ++i) diag += Ered.coeff(i, i);
  diag /= Ered.rows();
  for (double relative : {0.0, 1e-12, 1e-9, 1e-6}) {
    f.setShift(relative * diag);
    f.factorize(upper);
    result.shift = relative * diag;
    if (f.info() == Eigen::Success) break;
  }
  result.times.factorization = sw.lap();
  if (f.info() != Eigen::Success) {
    result.status = Status::fail(StatusCode::FactorizationFailed, "the boundary-constrained E could not be factorised");
    return;
  }
  // Start from lambda = 1: (1, 0, 0, 0) inside, (a, b) = (1, 0) at the boundary (exact when T~ = T).
  Eigen::VectorXcd x0 = Eigen::VectorXcd::Zero(nDof);
  for (int v = 0; v < nV; ++v) x0[offset[v]] = 1.0;
  // Lanczos keeps real vectors real here (a real start, a real operator): solve the real part, and the imaginary
  // part too should rounding ever put one there.
  const Apply applyInverse = [&](const Eigen::VectorXcd& in, Eigen::VectorXcd& out) {
    const Eigen::VectorXd re = f.solve(Eigen::VectorXd(in.real()));
    const Eigen::VectorXd im = in.imag().cwiseAbs().maxCoeff() > 0
                                   ? Eigen::VectorXd(f.solve(Eigen::VectorXd(in.imag())))
                                   : Eigen::VectorXd::Zero(in.size());
    out = re.cast<std::complex<double>>() + std::complex<double>(0, 1) * im.cast<std::complex<double>>();
  };
  EigenRun run = lanczosSmallest(applyInverse, Ec, x0, options.tolerance, options.maxIterations, diag, cancel);
  result.iterations = run.solves;
  result.eigenvalue = run.gamma;
  result.eigenResidual = run.residual;
  result.residualFloor = run.floor;
  result.converged = run.converged;
  result.times.iterations = sw.lap();
  if (run.status.code == StatusCode::Cancelled) return void(result.status = run.status);
  // The eigenvector of a real matrix up to a complex phase: rotate its largest entry to the real axis.
  Eigen::Index big = 0;
  run.x.cwiseAbs().maxCoeff(&big);
  const Eigen::VectorXd xr = (run.x * (std::conj(run.x[big]) / std::abs(run.x[big]))).real();
  const Eigen::VectorXd lam = U * xr;
  Eigen::MatrixX4d q(nV, 4);
  for (int v = 0; v < nV; ++v) q.row(v) = lam.segment<4>(4 * v).transpose() * standardScale[v];
  const Status keep = run.status;
  finish(toComplexForm(q), options, result, sw);
  if (result.status.ok() && !keep.ok()) result.status = keep;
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
    const Status c = constrainBoundaryEdges(f, multiplierTerm);
    if (!c.ok()) return c;
  }
  result.poissonResidual = (laplacian * f + multiplierTerm - b).norm() / std::max(b.norm(), 1e-300);
  double misfit = 0, norm = 0;
  for (int e = 0; e < m.nEdges(); ++e) {
    misfit += (f.row(m.edges(e, 1)) - f.row(m.edges(e, 0)) - target.row(e)).squaredNorm();
    norm += target.row(e).squaredNorm();
  }
  result.integrabilityResidual = misfit / std::max(norm, 1e-300);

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

// Sec. 5.7 asks for boundary edges parallel to the prescribed tangents. lambda is prescribed at vertices, and
// Eq. 8 mixes the two ends of an edge, so the plain Poisson solve leaves them a few degrees off. Here the
// Poisson problem is solved with the edges as constraints: minimise sum_ij w_ij |f_j - f_i - e~_ij|^2 subject
// to n . (f_b - f_a) = 0 for the two unit normals n of the target d_a of every boundary edge a -> b (2 per edge,
// linear in f). With K the pinned Laplacian (one per coordinate) and C the constraint rows, the multipliers solve
// the Schur system (C K^-1 C^T) mu = C f0 (f0 the unconstrained solution) and f = f0 - K^-1 C^T mu. C K^-1 C^T
// needs L^-1 (e_b - e_a) only at the boundary vertices: one Laplacian solve per boundary edge, in blocks. A planar
// rim makes the normal constraints sum to zero (rank one short): the Schur system gets a tiny diagonal shift.
Status SpinSolver::Internals::constrainBoundaryEdges(Eigen::MatrixX3d& f, Eigen::MatrixX3d& multiplierTerm) {
  const TriMesh& m = *mesh;
  const int nV = m.nVertices(), pinned = nV - 1;
  struct Edge {
    int a, b;
    Eigen::Vector3d n[2];
  };
  std::vector<Edge> edges;
  for (const std::vector<int>& loop : m.boundaryLoops)
    for (std::size_t i = 0; i < loop.size(); ++i) {
      Edge e{loop[i], loop[(i + 1) % loop.size()], {}};
      const Eigen::Vector3d d = boundaryTarget.row(e.a).transpose();
      if (!(d.norm() > 0.5)) continue; // no target at this vertex
      e.n[0] = d.unitOrthogonal();
      e.n[1] = d.cross(e.n[0]).normalized();
      edges.push_back(e);
    }
  const int ne = static_cast<int>(edges.size()), nc = 2 * ne;
  if (ne == 0) return Status::success();
  // S is dense: 2 x 3000 edges is 290 MB of it, the most this path takes on.
  if (ne > 3000)
    return Status::fail(StatusCode::InvalidInput,
                        "the mesh has " + std::to_string(ne) +
                            " boundary edges, more than the 3000 the exact "
                            "boundary-edge reconstruction takes (its constraint system is dense): use "
                            "--boundary-edges soft");
  // Boundary vertices, for the rows of G = L^-1 (e_b - e_a) that S needs.
  std::vector<int> rowOf(nV, -1), boundaryVertices;
  for (const Edge& e : edges)
    for (int v : {e.a, e.b})
      if (rowOf[v] < 0) rowOf[v] = static_cast<int>(boundaryVertices.size()), boundaryVertices.push_back(v);
  Eigen::MatrixXd G(boundaryVertices.size(), ne);
  constexpr int kBlock = 64;
  for (int first = 0; first < ne; first += kBlock) {
    const int count = std::min(kBlock, ne - first);
    Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(nV - 1, count);
    for (int k = 0; k < count; ++k) {
      const Edge& e = edges[first + k];
      if (e.b != pinned) rhs(e.b, k) += 1.0;
      if (e.a != pinned) rhs(e.a, k) -= 1.0;
    }
    const Eigen::MatrixXd sol = lap.solve(rhs);
    if (lap.info() != Eigen::Success) return Status::fail(StatusCode::FactorizationFailed, "the Poisson solve failed");
    for (std::size_t r = 0; r < boundaryVertices.size(); ++r) {
      const int v = boundaryVertices[r];
      for (int k = 0; k < count; ++k) G(static_cast<Eigen::Index>(r), first + k) = v == pinned ? 0.0 : sol(v, k);
    }
  }
  // S[(e,i),(g,j)] = (n_ei . n_gj) (G[b_e, g] - G[a_e, g]); r[(e,i)] = n_ei . (f0_b - f0_a).
  Eigen::MatrixXd S(nc, nc);
  Eigen::VectorXd r(nc);
  for (int e = 0; e < ne; ++e)
    for (int i = 0; i < 2; ++i) {
      const Eigen::Vector3d& n = edges[e].n[i];
      r[2 * e + i] = n.dot((f.row(edges[e].b) - f.row(edges[e].a)).transpose());
      for (int g = 0; g < ne; ++g) {
        const double diff = G(rowOf[edges[e].b], g) - G(rowOf[edges[e].a], g);
        for (int j = 0; j < 2; ++j) S(2 * e + i, 2 * g + j) = n.dot(edges[g].n[j]) * diff;
      }
    }
  // S is positive semi-definite; its null direction (a planar rim) meets a consistent right side (C^T maps it to
  // zero force), so a tiny diagonal shift makes it definite without changing f.
  Eigen::MatrixXd Ssym = 0.5 * (S + S.transpose());
  Ssym.diagonal().array() += 1e-12 * Ssym.diagonal().cwiseAbs().maxCoeff();
  const Eigen::LLT<Eigen::MatrixXd> llt(Ssym);
  if (llt.info() != Eigen::Success)
    return Status::fail(StatusCode::NotConverged, "the boundary-edge constraints could not be solved");
  const Eigen::VectorXd mu = llt.solve(r);
  // f = f0 - K^-1 C^T mu, with C^T mu = sum over rows of mu n (at b) and -mu n (at a).
  multiplierTerm.setZero();
  for (int e = 0; e < ne; ++e)
    for (int i = 0; i < 2; ++i) {
      const Eigen::RowVector3d w = mu[2 * e + i] * edges[e].n[i].transpose();
      multiplierTerm.row(edges[e].b) += w;
      multiplierTerm.row(edges[e].a) -= w;
    }
  Eigen::MatrixX3d shiftTerm = multiplierTerm;
  shiftTerm.row(pinned).setZero();
  f.topRows(nV - 1) -= lap.solve(shiftTerm.topRows(nV - 1));
  if (lap.info() != Eigen::Success || !f.allFinite())
    return Status::fail(StatusCode::FactorizationFailed, "the constrained Poisson solve failed");
  double worst = 0;
  for (const Edge& e : edges) {
    const Eigen::Vector3d d = (f.row(e.b) - f.row(e.a)).transpose();
    worst = std::max(worst, d.cross(boundaryTarget.row(e.a).transpose()).norm() / std::max(d.norm(), 1e-300));
  }
  constraintResidual = worst;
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

SpinSolver::SpinSolver(std::shared_ptr<const TriMesh> mesh) : d_(std::make_unique<Internals>()) {
  keepLargeBlocksInTheHeap();
  Internals& d = *d_;
  d.mesh = std::move(mesh);
  const TriMesh& m = *d.mesh;
  if (m.nFaces() == 0 || m.nVertices() < 3) {
    d.setup = Status::invalid("the mesh has no faces");
    return;
  }
  Stopwatch sw;
  d.faceArea = faceAreas(m.V, m.F);
  d.vertexArea = vertexAreas(m.V, m.F);
  d.standardScale = d.vertexArea.cwiseSqrt().cwiseInverse();
  d.standardScale /= d.standardScale.mean();
  d.ones = Eigen::VectorXd::Ones(m.nVertices());
  d.assembler = std::make_unique<DiracAssembler>(m);
  d.E = d.assembler->pattern();
  d.Enew = d.E;
  d.setupTimes.pattern = sw.lap();

  d.factor.analyzePattern(d.E);
  if (d.factor.info() != Eigen::Success || !d.factor.allocateNumeric(CHOLMOD_COMPLEX)) {
    d.setup = Status::fail(StatusCode::FactorizationFailed, "the symbolic analysis of E failed");
    return;
  }
  d.setupTimes.analysis = sw.lap();

  d.cotW = cotanWeights(m);
  d.laplacian = cotanLaplacian(m);
  const int n = m.nVertices() - 1;
  d.lap.compute(d.laplacian.topLeftCorner(n, n));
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
Eigen::MatrixX3d SpinSolver::boundaryTangents() const {
  return d_->tangents();
}
void SpinSolver::resetWarmStart() {
  d_->haveLambda = false;
}

SpinResult SpinSolver::solve(const Eigen::VectorXd& rho, const SpinOptions& options, const CancelToken& cancel) {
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
  const EigenVariant variant = options.variant;
  const Eigen::VectorXd& S = d.scaleFor(variant);
  d.assembler->assemble(rho, S, DiracProduct::AhMA, d.E);
  if (variant == EigenVariant::Generalized) {
    if (d.R.nonZeros() == 0) d.R = d.assembler->pattern();
    d.assembler->assemble(rho, d.ones, DiracProduct::BhMASym, d.R);
  }
  result.times.assembly = sw.lap();
  if (cancel.cancelled()) return result.status = Status::fail(StatusCode::Cancelled, "cancelled"), result;
  if (!m.closed() && options.boundary != BoundaryCondition::Free) {
    if (variant != EigenVariant::Standard)
      return result.status = Status::invalid("boundary conditions are implemented for the standard variant"), result;
    d.solveWithBoundary(options, cancel, result, sw);
    return result;
  }

  result.status = d.factorize(variant);
  result.shift = d.factorShift;
  result.times.factorization = sw.lap();
  if (!result.status.ok()) return result;
  if (cancel.cancelled()) return result.status = Status::fail(StatusCode::Cancelled, "cancelled"), result;

  const double diagScale = meanDiagonal(d.E);
  const Apply applyInverse = [&](const Eigen::VectorXcd& in, Eigen::VectorXcd& out) { out = d.factor.solve(in); };
  const Eigen::VectorXcd start = (options.warmStart && d.haveLambda && variant != EigenVariant::SpinXForm)
                                     ? d.lastLambda
                                     : onesQuaternion(m.nVertices());
  Eigen::VectorXcd lambda;
  if (variant == EigenVariant::SpinXForm) {
    // SpinXForm v0.1: three inverse power iterations from lambda = 1, normalised each time.
    Eigen::VectorXcd x = start;
    for (int it = 0; it < 3; ++it) {
      x = d.factor.solve(x);
      x.normalize();
    }
    d.factorVector = x;
    const Eigen::VectorXcd Ex = hermitianProduct(d.E, x);
    result.eigenvalue = x.dot(Ex).real();
    result.eigenResidual = eigenResidual(Ex, x, result.eigenvalue, diagScale);
    result.iterations = 3;
    result.converged = result.eigenResidual < options.tolerance;
    lambda = x;
  } else {
    // Eq. 7 (and the first stage of Eq. 6): smallest eigenpair of E = S A^H M_F A S; lambda = S lambda-hat.
    EigenRun run = lanczosSmallest(applyInverse, d.E, scalePerVertex(start, S, true), options.tolerance,
                                   options.maxIterations, diagScale, cancel);
    result.iterations = run.solves;
    d.factorVector = run.x.normalized();
    if (!run.status.ok()) {
      result.status = run.status;
      result.eigenvalue = run.gamma;
      result.eigenResidual = run.residual;
      result.times.iterations = sw.lap();
      if (run.status.code == StatusCode::Cancelled) return result;
    }
    lambda = scalePerVertex(run.x, S, false);
    result.eigenvalue = run.gamma;
    result.eigenResidual = run.residual;
    result.residualFloor = run.floor;
    result.converged = run.converged;

    if (variant == EigenVariant::Generalized && run.converged && std::abs(run.gamma) > 1e-9 * diagScale) {
      // Eq. 6: A*A l = gamma B*A l. The first stage found the near-kernel of A*A; now inverse iteration on the
      // pencil, x <- (A*A)^{-1} B*A x, converges to the gamma of smallest |gamma|. (When A*A is singular rho is
      // already integrable: gamma = 0 and the first stage's lambda is the answer.)
      Eigen::VectorXcd x = lambda.normalized();
      result.converged = false;
      const int cap = options.maxIterations;
      const double normL = hermitianNorm1(d.E), normR = hermitianNorm1(d.R);
      for (int it = 0; it < cap; ++it) {
        if (cancel.cancelled()) return result.status = Status::fail(StatusCode::Cancelled, "cancelled"), result;
        const Eigen::VectorXcd Rx = hermitianProduct(d.R, x);
        const Eigen::VectorXcd Lx = hermitianProduct(d.E, x);
        const double gamma = x.dot(Lx).real() / x.dot(Rx).real();
        result.eigenvalue = gamma;
        result.eigenResidual = (Lx - gamma * Rx).norm() / (std::abs(gamma) * Rx.norm());
        // Rounding floor as in residualFloor(): eps (|L| + |gamma| |R|) |x| against |gamma| |R x|.
        result.residualFloor = 8.0 * DBL_EPSILON * (normL + std::abs(gamma) * normR) / (std::abs(gamma) * Rx.norm());
        cancel.report(result.iterations, result.eigenResidual);
        if (result.eigenResidual < std::max(options.tolerance, result.residualFloor)) {
          result.converged = true;
          break;
        }
        x = d.factor.solve(Rx);
        x.normalize();
        ++result.iterations;
      }
      lambda = x;
      if (!result.converged) {
        char msg[160];
        std::snprintf(msg, sizeof msg,
                      "the generalized eigen solve (Eq. 6) stopped after %d solves at relative residual %.3g "
                      "(tolerance %.3g)",
                      result.iterations, result.eigenResidual, options.tolerance);
        result.status = Status::fail(StatusCode::NotConverged, msg);
      }
    }
  }
  result.times.iterations = sw.lap();
  if (cancel.cancelled()) return result.status = Status::fail(StatusCode::Cancelled, "cancelled"), result;

  const Status keep = result.status;
  d.finish(lambda, options, result, sw);
  if (result.status.ok() && !keep.ok()) result.status = keep; // NotConverged stays visible
  return result;
}

SpinResult SpinSolver::reconstruct(const Eigen::MatrixX4d& lambda, const SpinOptions& options) {
  Internals& d = *d_;
  SpinResult result;
  if (!d.setup.ok()) return result.status = d.setup, result;
  if (lambda.rows() != d.mesh->nVertices() || !lambda.allFinite())
    return result.status = Status::invalid("lambda needs one finite quaternion per vertex"), result;
  Stopwatch sw;
  const bool had = d.haveLambda;
  const Eigen::VectorXcd keep = d.lastLambda;
  d.finish(toComplexForm(lambda), options, result, sw);
  d.haveLambda = had;
  d.lastLambda = keep;
  return result;
}

SpinResult SpinSolver::preview(const Eigen::VectorXd& rho, const SpinOptions& options, const CancelToken& cancel) {
  Internals& d = *d_;
  const bool usable = d.setup.ok() && d.factorValid && d.haveLambda && rho.size() == d.mesh->nFaces() &&
                      rho.allFinite() && d.factorVariant == options.variant;
  if (!usable) return solve(rho, options, cancel);

  SpinResult result;
  result.preview = true;
  Stopwatch sw;
  // The factor holds S E_old S for this variant (the generalized variant previews with its left side A*A).
  const Eigen::VectorXd& S = d.scaleFor(options.variant);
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
    if (cancel.cancelled()) return result.status = Status::fail(StatusCode::Cancelled, "cancelled"), result;
    const double mu = x.dot(Ex).real();
    Eigen::VectorXcd w = Ex - mu * x;
    cancel.report(result.iterations, w.norm() / std::max(std::abs(mu), 1e-300)); // of the step's start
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
  if (cancel.cancelled()) return result.status = Status::fail(StatusCode::Cancelled, "cancelled"), result;
  d.finish(scalePerVertex(x, S, false), options, result, sw);
  return result;
}

} // namespace spin
