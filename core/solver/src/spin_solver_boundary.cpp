// Boundary conditions (paper Sec. 4.3, 5.7): the eigenproblem on the reduced unknowns of U and the Poisson
// reconstruction with every boundary edge parallel to its prescribed tangent.

#include "spin_solver_internals.h"

#include "spin/base/tolerances.h"

#include <algorithm>
#include <cstdio>

namespace spin {

const char* boundaryTangentName(BoundaryTangent t) {
  return t == BoundaryTangent::Central ? "central" : "outgoing";
}

namespace {
// The rotation taking t to target about t x target (any axis orthogonal to t for opposite vectors).
Eigen::Quaterniond turnOf(const Eigen::Vector3d& t, const Eigen::Vector3d& target) {
  const Eigen::Vector3d a = t.normalized(), b = target.normalized();
  if (a.dot(b) < -1 + 1e-12) return Eigen::Quaterniond(Eigen::AngleAxisd(M_PI, a.unitOrthogonal()));
  return Eigen::Quaterniond::FromTwoVectors(a, b);
}
} // namespace

Eigen::Vector3d boundaryEdgeTarget(const Eigen::Vector3d& edge, const Eigen::Vector3d& tangentA,
                                   const Eigen::Vector3d& targetA, const Eigen::Vector3d& tangentB,
                                   const Eigen::Vector3d& targetB, BoundaryTangent kind) {
  const Eigen::Quaterniond qa = turnOf(tangentA, targetA);
  if (kind == BoundaryTangent::Outgoing) return (qa * edge.normalized()).normalized();
  Eigen::Quaterniond qb = turnOf(tangentB, targetB);
  if (qa.coeffs().dot(qb.coeffs()) < 0) qb.coeffs() = -qb.coeffs(); // the same rotation, the nearer sign
  Eigen::Quaterniond mean(qa.coeffs() + qb.coeffs());
  if (mean.norm() < 1e-9) mean = qa;
  mean.normalize();
  return (mean * edge.normalized()).normalized();
}

Eigen::MatrixX3d SpinSolver::Internals::tangents(BoundaryTangent kind) const {
  Eigen::MatrixX3d T = Eigen::MatrixX3d::Zero(mesh->nVertices(), 3);
  for (const std::vector<int>& loop : mesh->boundaryLoops)
    for (size_t i = 0; i < loop.size(); ++i) {
      const int a = loop[i], b = loop[(i + 1) % loop.size()], before = loop[(i + loop.size() - 1) % loop.size()];
      T.row(a) = kind == BoundaryTangent::Central ? (mesh->V.row(b) - mesh->V.row(before)).normalized()
                                                  : (mesh->V.row(b) - mesh->V.row(a)).normalized();
    }
  return T;
}

// Sec. 5.7: at a boundary vertex lambda = W (a + b T~) with real a, b, where W = cos(theta/2) + w sin(theta/2)
// turns T into T~. U maps the reduced unknowns (4 per interior vertex, 2 per boundary vertex) to lambda, and
// Eq. 7 becomes (AVU)*(AVU) l^ = gamma l^ with lambda = V U l^. The pair (a, b) is real, which the complex form
// cannot express, so this path works on the real reduced form U^T E_real U.
//
// What a drag of the boundary's targets changes is U at the boundary vertices only, so the reduced matrix is
// assembled block by block straight into a pattern kept per mesh (each block of E, 4 x 4 real, turned by the
// 4 x 2 columns of U at a boundary end), the factor's symbolic analysis is kept, the eigen iteration starts from
// the last lambda, and a preview takes preconditioned steps with the last factor instead of a new one.

Status SpinSolver::Internals::boundaryColumns(const SpinOptions& options) {
  const TriMesh& m = *mesh;
  const int nV = m.nVertices();
  if (boundaryTangentField.rows() != nV || boundaryTangentKind != options.boundaryTangent) {
    boundaryTangentField = tangents(options.boundaryTangent);
    boundaryTangentKind = options.boundaryTangent;
  }
  if (boundaryNormals.rows() != nV) boundaryNormals = vertexNormals(m.V, m.F);
  const Eigen::MatrixX3d& T = boundaryTangentField;
  if (options.boundary == BoundaryCondition::Given && static_cast<int>(options.targetTangents.size()) != nV)
    return Status::invalid("target tangents: one per vertex is needed");
  boundaryTarget = Eigen::MatrixX3d::Zero(nV, 3);
  boundaryU.resize(nV);
  for (int v = 0; v < nV; ++v) {
    if (!m.isBoundaryVertex[v]) continue;
    const Eigen::Vector3d t = T.row(v).transpose();
    Eigen::Vector3d target = t;
    if (options.boundary == BoundaryCondition::Rotate) {
      const double angle = options.rotateDegrees * M_PI / 180.0;
      const Eigen::Vector3d n = boundaryNormals.row(v).transpose();
      target = std::cos(angle) * t + std::sin(angle) * n.cross(t) + (1 - std::cos(angle)) * n.dot(t) * n;
    } else if (options.boundary == BoundaryCondition::Given) {
      target = options.targetTangents[v];
      if (!target.allFinite() || target.stableNorm() < 1e-12)
        return Status::invalid("the target tangent at vertex " + std::to_string(m.vertexToObj[v] + 1) +
                               " is zero or not finite");
    }
    target.stableNormalize(); // a huge finite target would overflow the plain norm
    boundaryTarget.row(v) = target.transpose();
    // W with conj(W) T W = T~ (the rotation taking T to T~); for T~ = -T any axis orthogonal to T.
    const double c = std::max(-1.0, std::min(1.0, t.dot(target)));
    const double theta = std::acos(c);
    Eigen::Vector3d w = t.cross(target);
    if (w.norm() < 1e-12) w = boundaryNormals.row(v).transpose().cross(t); // parallel or opposite tangents
    if (w.norm() < 1e-12) w = t.unitOrthogonal();
    w.normalize();
    const Quaternion W(std::cos(theta / 2), -w.x() * std::sin(theta / 2), -w.y() * std::sin(theta / 2),
                       -w.z() * std::sin(theta / 2));
    const Quaternion c1 = W, c2 = W * Quaternion::imaginary(target);
    boundaryU[v].col(0) << c1.w, c1.x, c1.y, c1.z;
    boundaryU[v].col(1) << c2.w, c2.x, c2.y, c2.z;
  }
  return Status::success();
}

// A pattern (upper triangle, real) of E's real form with 4 unknowns per vertex, or 2 at the vertices turned by
// U, and where each block of E lands in it: built once per mesh (which vertices are boundary decides it).
void BlockLayout::build(const ComplexMatrix& E, const std::vector<char>& turned) {
  const int nV = static_cast<int>(turned.size());
  reduced = turned;
  offset.assign(nV + 1, 0);
  for (int v = 0; v < nV; ++v) offset[v + 1] = offset[v] + (turned[v] ? 2 : 4);
  const auto size = [&](int v) { return offset[v + 1] - offset[v]; };
  // The blocks (j, k), j <= k, in the order of E's upper triangle: column 2k, rows 2j and 2j + 1.
  blocks.clear();
  std::vector<Eigen::Triplet<double>> pattern;
  for (int col = 0; col < E.outerSize(); col += 2) {
    const int k = col / 2;
    for (int p = E.outerIndexPtr()[col]; p < E.outerIndexPtr()[col + 1]; p += 2) {
      const int j = E.innerIndexPtr()[p] / 2;
      blocks.push_back({j, k, p, 0});
      for (int c = 0; c < size(k); ++c)
        for (int r = 0; r < size(j); ++r)
          if (j != k || r <= c) pattern.emplace_back(offset[j] + r, offset[k] + c, 0.0);
      if (j == k) break; // the diagonal block is the last of its column
    }
  }
  matrix.resize(offset[nV], offset[nV]);
  matrix.setFromTriplets(pattern.begin(), pattern.end());
  matrix.makeCompressed();
  // A block's column is contiguous (rows offset[j] .. offset[j] + size(j) - 1): keep where each starts.
  slots.clear();
  const int* outer = matrix.outerIndexPtr();
  const int* inner = matrix.innerIndexPtr();
  for (LayoutBlock& b : blocks) {
    b.slots = static_cast<int>(slots.size());
    for (int c = 0; c < size(b.k); ++c) {
      const int column = offset[b.k] + c;
      slots.push_back(
          static_cast<int>(std::lower_bound(inner + outer[column], inner + outer[column + 1], offset[b.j]) - inner));
    }
  }
  ready = true;
}

// The values: per block of E, the 4 x 4 real matrix of its quaternion, turned by U at each turned end.
void BlockLayout::assemble(const ComplexMatrix& E, const std::vector<Eigen::Matrix<double, 4, 2>>& U) {
  double* values = matrix.valuePtr();
  for (const LayoutBlock& b : blocks) {
    const int j = b.j, k = b.k;
    const bool bj = reduced[j], bk = reduced[k];
    const int* slot = &slots[b.slots];
    if (j == k) { // a real diagonal entry r: r U^T U = r I (U's columns are orthonormal)
      const double r = E.valuePtr()[b.entry].real();
      for (int c = 0; c < offset[k + 1] - offset[k]; ++c)
        for (int row = 0; row <= c; ++row) values[slot[c] + row] = row == c ? r : 0.0;
      continue;
    }
    const Quaternion q = Quaternion::fromComplex(E.valuePtr()[b.entry], E.valuePtr()[b.entry + 1]);
    const Eigen::Matrix4d B = q.leftMatrix();
    if (!bj && !bk) {
      for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) values[slot[c] + r] = B(r, c);
    } else if (bj && bk) {
      const Eigen::Matrix2d R = U[j].transpose() * B * U[k];
      for (int c = 0; c < 2; ++c)
        for (int r = 0; r < 2; ++r) values[slot[c] + r] = R(r, c);
    } else if (bj) {
      const Eigen::Matrix<double, 2, 4> R = U[j].transpose() * B;
      for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 2; ++r) values[slot[c] + r] = R(r, c);
    } else {
      const Eigen::Matrix<double, 4, 2> R = B * U[k];
      for (int c = 0; c < 2; ++c)
        for (int r = 0; r < 4; ++r) values[slot[c] + r] = R(r, c);
    }
  }
}

// lambda (complex form, scaled by V) and the reduced unknowns: l^ = U^T (lambda / V), lambda = V U l^.
Eigen::VectorXd SpinSolver::Internals::toReduced(const Eigen::VectorXcd& lambdaComplex) const {
  const TriMesh& m = *mesh;
  const std::vector<int>& offset = reducedLayout.offset;
  const Eigen::MatrixX4d q = fromComplexForm(lambdaComplex);
  Eigen::VectorXd x(offset.back());
  for (int v = 0; v < m.nVertices(); ++v) {
    const Eigen::Vector4d l = q.row(v).transpose() / standardScale[v];
    if (m.isBoundaryVertex[v])
      x.segment<2>(offset[v]) = boundaryU[v].transpose() * l;
    else
      x.segment<4>(offset[v]) = l;
  }
  return x;
}

Eigen::VectorXcd SpinSolver::Internals::fromReduced(const Eigen::VectorXd& x) const {
  const TriMesh& m = *mesh;
  const std::vector<int>& offset = reducedLayout.offset;
  Eigen::MatrixX4d q(m.nVertices(), 4);
  for (int v = 0; v < m.nVertices(); ++v) {
    const Eigen::Vector4d l = m.isBoundaryVertex[v] ? Eigen::Vector4d(boundaryU[v] * x.segment<2>(offset[v]))
                                                    : Eigen::Vector4d(x.segment<4>(offset[v]));
    q.row(v) = l.transpose() * standardScale[v];
  }
  return toComplexForm(q);
}

namespace {
double meanDiagonalOf(const Eigen::SparseMatrix<double>& upper) {
  double diag = 0;
  for (int i = 0; i < upper.outerSize(); ++i) diag += upper.valuePtr()[upper.outerIndexPtr()[i + 1] - 1];
  return diag / upper.outerSize();
}
} // namespace

// The solves with the reduced matrix of these targets: by the boundary Schur complement (a factor of Er per rho,
// reused while only the targets change), or where that does not apply, a factor of the reduced matrix itself.
// `exactFor`: the rho the solves must be exact for (the factor is refreshed when it is of another); null: any
// factor will do (a preview's preconditioner). @return whether the solves are exact for the reduced matrix now
Status SpinSolver::Internals::prepareBoundarySolves(const ComplexMatrix& Ecur, const Eigen::VectorXd* exactFor,
                                                    SpinResult& result, bool& exact) {
  const TriMesh& m = *mesh;
  const int nV = m.nVertices();
  exact = false;
  if (!schurUnusable && !schur) {
    std::vector<int> boundary;
    for (const std::vector<int>& loop : m.boundaryLoops) boundary.insert(boundary.end(), loop.begin(), loop.end());
    // The Schur route keeps L22 and Z dense (4|B| square each): 2 x 180 MB at the default 1200 vertices.
    if (static_cast<int>(boundary.size()) <= schurLimit) {
      fullLayout.build(Ecur, std::vector<char>(nV, 0));
      schur = std::make_unique<BoundarySchur>();
      if (!schur->analyze(fullLayout.matrix, boundary, reducedLayout.offset).ok()) schur.reset();
    }
    schurUnusable = !schur;
  }
  if (schur) {
    const bool stale =
        !schur->factored() || !(exactFor && schurRho.size() == exactFor->size() && schurRho == *exactFor);
    if (stale && (exactFor || !schur->factored())) {
      if (!exactFor) return Status::fail(StatusCode::InternalError, "no boundary factor to precondition with");
      fullLayout.assemble(Ecur, boundaryU);
      const double diag = meanDiagonalOf(fullLayout.matrix);
      Status s;
      for (double relative : kShiftLadder) {
        s = schur->factorize(fullLayout.matrix, relative * diag);
        result.shift = relative * diag;
        if (s.ok()) break;
      }
      if (!s.ok()) return s;
      schurRho = *exactFor;
    }
    const Status s = schur->setColumns(boundaryU);
    if (!s.ok()) return s;
    exact = exactFor && schurRho.size() == exactFor->size() && schurRho == *exactFor;
    return Status::success();
  }
  // The reduced matrix's own factor (its analysis kept).
  if (!exactFor) {
    if (!boundaryFactorValid) return Status::fail(StatusCode::InternalError, "no boundary factor to precondition with");
    return Status::success();
  }
  if (!boundaryAnalyzed) {
    boundaryFactor.analyzePattern(reducedLayout.matrix);
    boundaryAnalyzed = boundaryFactor.info() == Eigen::Success;
    if (!boundaryAnalyzed)
      return Status::fail(StatusCode::FactorizationFailed,
                          "the symbolic analysis of the boundary-constrained E failed");
  }
  const double diag = meanDiagonalOf(reducedLayout.matrix);
  for (double relative : kShiftLadder) {
    boundaryFactor.setShift(relative * diag);
    countFactorization();
    limitCholmodOpenMPThreads();
    boundaryFactor.factorize(reducedLayout.matrix);
    result.shift = relative * diag;
    if (boundaryFactor.info() == Eigen::Success) break;
  }
  if (boundaryFactor.info() != Eigen::Success)
    return Status::fail(StatusCode::FactorizationFailed, "the boundary-constrained E could not be factorised");
  boundaryFactorValid = exact = true;
  return Status::success();
}

void SpinSolver::Internals::boundarySolve(const Eigen::VectorXd& y, Eigen::VectorXd& x) {
  if (schur)
    schur->solve(y, x);
  else
    x = boundaryFactor.solve(y);
}

void SpinSolver::Internals::solveWithBoundary(const Eigen::VectorXd& rho, const SpinOptions& options,
                                              const CancelToken& cancel, SpinResult& result, Stopwatch& sw) {
  const int nV = mesh->nVertices();
  Status s = boundaryColumns(options);
  if (!s.ok()) return void(result.status = s);
  if (!reducedLayout.ready) {
    std::vector<char> turned(mesh->isBoundaryVertex.begin(), mesh->isBoundaryVertex.end());
    reducedLayout.build(E, turned);
  }
  reducedLayout.assemble(E, boundaryU);
  result.times.assembly += sw.lap();
  if (cancel.cancelled()) return void(result.status = Status::cancelled());
  bool exact = false;
  s = prepareBoundarySolves(E, &rho, result, exact);
  result.times.factorization = sw.lap();
  if (!s.ok()) return void(result.status = s);
  const Eigen::SparseMatrix<double>& upper = reducedLayout.matrix;
  const double diag = meanDiagonalOf(upper);
  // From the last lambda when there is one (a drag moves the targets a little), else lambda = 1: (1, 0, 0, 0)
  // inside, (a, b) = (1, 0) at the boundary (exact when T~ = T).
  Eigen::VectorXd start;
  if (options.warmStart && haveLambda && lastLambda.size() == 2 * nV) start = toReduced(lastLambda);
  if (start.size() == 0 || !(start.norm() > 0) || !start.allFinite()) {
    start = Eigen::VectorXd::Zero(reducedLayout.offset.back());
    for (int v = 0; v < nV; ++v) start[reducedLayout.offset[v]] = 1.0;
  }
  const ComplexMatrix Ec = upper.cast<std::complex<double>>();
  // Lanczos keeps real vectors real here (a real start, a real operator): solve the real part, and the imaginary
  // part too should rounding ever put one there.
  Eigen::VectorXd re, im;
  const Apply applyInverse = [&](const Eigen::VectorXcd& in, Eigen::VectorXcd& out) {
    boundarySolve(in.real(), re);
    if (in.imag().cwiseAbs().maxCoeff() > 0)
      boundarySolve(in.imag(), im);
    else
      im.setZero(in.size());
    out = re.cast<std::complex<double>>() + std::complex<double>(0, 1) * im.cast<std::complex<double>>();
  };
  EigenRun run = lanczosSmallest(applyInverse, Ec, start.cast<std::complex<double>>(), options.tolerance,
                                 options.maxIterations, diag, cancel);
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
  boundaryFactorVector = xr.normalized();
  const Status keep = run.status;
  finish(fromReduced(xr), options, result, sw);
  if (result.status.ok() && !keep.ok()) result.status = keep;
}

// A live preview under a boundary condition: the reduced matrix of the new targets (and rho), and preconditioned
// Rayleigh-Ritz steps from the last lambda, as the free preview does (there the quaternionic line of x is
// searched too; here the boundary unknowns are real pairs, so the plain span {x, w, the previous step}). While
// rho is that of the last boundary factor (a drag of the targets) the solves are exact for the new targets (the
// Schur route) and the steps are those of inverse iteration; after a change of rho (painting under a boundary
// condition) they are preconditioned by the old factor, whose smallest eigenvector is deflated out of each
// correction (the factor amplifies it by 1 / gamma_old, and x is close to it).
void SpinSolver::Internals::previewWithBoundary(const Eigen::VectorXd& rho, const ComplexMatrix& Enew,
                                                const SpinOptions& options, const CancelToken& cancel,
                                                SpinResult& result, Stopwatch& sw) {
  Status s = boundaryColumns(options);
  if (!s.ok()) return void(result.status = s);
  reducedLayout.assemble(Enew, boundaryU);
  result.times.assembly += sw.lap();
  bool exact = false;
  const bool sameRho = schur && schur->factored() && schurRho.size() == rho.size() && schurRho == rho;
  s = prepareBoundarySolves(Enew, sameRho ? &rho : nullptr, result, exact);
  result.times.factorization = sw.lap();
  if (!s.ok()) return void(result.status = s);
  const Eigen::SparseMatrix<double>& upper = reducedLayout.matrix;
  const auto product = [&](const Eigen::VectorXd& v) -> Eigen::VectorXd {
    return upper.selfadjointView<Eigen::Upper>() * v;
  };
  const double diag = meanDiagonalOf(upper);
  Eigen::VectorXd x = toReduced(lastLambda).normalized(), Ex = product(x), previous, w;
  const Eigen::VectorXd& k0 = boundaryFactorVector;
  const bool deflate = !exact && k0.size() == x.size();
  for (int it = 0; it < options.previewIterations; ++it) {
    if (cancel.cancelled()) return void(result.status = Status::cancelled());
    const double mu = x.dot(Ex);
    const Eigen::VectorXd r = Ex - mu * x;
    cancel.report(result.iterations, safeRatio(r.norm(), std::abs(mu)));
    boundarySolve(r, w);
    ++result.iterations;
    if (deflate) w -= k0.dot(w) * k0;
    // An orthonormal basis of span {x, w, previous} and its products, then the smallest Ritz pair.
    std::vector<Eigen::VectorXd> basis = {x}, products = {Ex};
    for (Eigen::VectorXd* candidate : {&w, &previous}) {
      if (candidate->size() == 0) continue;
      Eigen::VectorXd u = *candidate;
      for (int pass = 0; pass < 2; ++pass)
        for (const Eigen::VectorXd& b : basis) u -= b.dot(u) * b;
      const double n = u.norm();
      if (!(n > 1e-12) || !std::isfinite(n)) continue;
      u /= n;
      basis.push_back(u);
      products.push_back(product(u));
    }
    const int n = static_cast<int>(basis.size());
    Eigen::MatrixXd H(n, n);
    for (int a = 0; a < n; ++a)
      for (int b = 0; b < n; ++b) H(a, b) = basis[a].dot(products[b]);
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> small(0.5 * (H + H.transpose()));
    const Eigen::VectorXd y = small.eigenvectors().col(0);
    Eigen::VectorXd next = Eigen::VectorXd::Zero(x.size()), Enext = Eigen::VectorXd::Zero(x.size());
    for (int a = 0; a < n; ++a) next += y[a] * basis[a], Enext += y[a] * products[a];
    previous = next - y[0] * x; // the step taken, for the next subspace (LOBPCG's conjugate direction)
    const double norm = next.norm();
    x = next / norm;
    Ex = Enext / norm;
  }
  Ex = product(x); // afresh, for the reported residual
  result.eigenvalue = x.dot(Ex);
  result.eigenResidual =
      (Ex - result.eigenvalue * x).norm() / std::max(std::abs(result.eigenvalue), kNearZeroEigenvalue * diag);
  result.converged = result.eigenResidual < options.tolerance;
  result.times.iterations = sw.lap();
  if (cancel.cancelled()) return void(result.status = Status::cancelled());
  finish(fromReduced(x), options, result, sw);
}

// Sec. 5.7 asks for boundary edges parallel to the prescribed tangents. lambda is prescribed at vertices, and
// Eq. 8 mixes the two ends of an edge, so the plain Poisson solve leaves them a few degrees off. Here the
// Poisson problem is solved with the edges as constraints: minimise sum_ij w_ij |f_j - f_i - e~_ij|^2 subject
// to n . (f_b - f_a) = 0 for the two unit normals n of the target d_a of every boundary edge a -> b (2 per edge,
// linear in f). With K the pinned Laplacian (one per coordinate) and C the constraint rows, the multipliers solve
// the Schur system (C K^-1 C^T) mu = C f0 (f0 the unconstrained solution) and f = f0 - K^-1 C^T mu. C K^-1 C^T
// needs L^-1 (e_b - e_a) only at the boundary vertices: one Laplacian solve per boundary edge, in blocks. A planar
// rim makes the normal constraints sum to zero (rank one short): the Schur system gets a tiny diagonal shift.
Status SpinSolver::Internals::constrainBoundaryEdges(Eigen::MatrixX3d& f, Eigen::MatrixX3d& multiplierTerm,
                                                     double weight) {
  const TriMesh& m = *mesh;
  const int nV = m.nVertices(), pinned = nV - 1;
  struct Edge {
    int a, b;
    Eigen::Vector3d n[2];
  };
  std::vector<Edge> edges;
  for (const std::vector<int>& loop : m.boundaryLoops)
    for (std::size_t i = 0; i < loop.size(); ++i) {
      // Every boundary edge v -> next, parallel to its target (boundaryEdgeTarget): T~_v for outgoing tangents,
      // the edge turned by the mean of its ends' turns for central ones. (Constraining the central chords
      // previous -> next instead leaves the even and the odd vertices of a loop free to slide against each
      // other: a zigzag that folded rim triangles at a 3 degree turn.)
      const int v = loop[i], next = loop[(i + 1) % loop.size()];
      Edge e{v, next, {}};
      if (!(boundaryTarget.row(v).norm() > 0.5) || !(boundaryTarget.row(next).norm() > 0.5)) continue; // no target
      const Eigen::Vector3d d =
          boundaryEdgeTarget((m.V.row(next) - m.V.row(v)).transpose(), boundaryTangentField.row(v).transpose(),
                             boundaryTarget.row(v).transpose(), boundaryTangentField.row(next).transpose(),
                             boundaryTarget.row(next).transpose(), boundaryTangentKind);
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
  // D[e, g] = G[b_e, g] - G[a_e, g] with G = L^-1 (e_b - e_a): the geometry of the edges' coupling, the same for
  // every rho and every set of targets, so kept per edge set (one Laplacian solve per boundary edge: 0.25 s at
  // 28k faces, once).
  std::vector<int> key;
  for (const Edge& e : edges) key.push_back(e.a), key.push_back(e.b);
  if (key != edgeCouplingKey) {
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
      if (lap.info() != Eigen::Success)
        return Status::fail(StatusCode::FactorizationFailed, "the Poisson solve failed");
      for (std::size_t r = 0; r < boundaryVertices.size(); ++r) {
        const int v = boundaryVertices[r];
        for (int k = 0; k < count; ++k) G(static_cast<Eigen::Index>(r), first + k) = v == pinned ? 0.0 : sol(v, k);
      }
    }
    edgeCoupling.resize(ne, ne);
    for (int e = 0; e < ne; ++e) edgeCoupling.row(e) = G.row(rowOf[edges[e].b]) - G.row(rowOf[edges[e].a]);
    edgeCouplingKey = std::move(key);
  }
  const Eigen::MatrixXd& D = edgeCoupling;
  // S[(e,i),(g,j)] = (n_ei . n_gj) D[e, g]; r[(e,i)] = n_ei . (f0_b - f0_a).
  Eigen::MatrixXd S(nc, nc);
  Eigen::VectorXd r(nc);
  for (int e = 0; e < ne; ++e)
    for (int i = 0; i < 2; ++i) {
      const Eigen::Vector3d& n = edges[e].n[i];
      r[2 * e + i] = n.dot((f.row(edges[e].b) - f.row(edges[e].a)).transpose());
      for (int g = 0; g < ne; ++g)
        for (int j = 0; j < 2; ++j) S(2 * e + i, 2 * g + j) = n.dot(edges[g].n[j]) * D(e, g);
    }
  // S is positive semi-definite; its null direction (a planar rim) meets a consistent right side (C^T maps it to
  // zero force), so a tiny diagonal shift makes it definite without changing f.
  Eigen::MatrixXd Ssym = 0.5 * (S + S.transpose());
  Ssym.diagonal().array() += 1e-12 * Ssym.diagonal().cwiseAbs().maxCoeff();
  // The faces at the rim, where targets that no closed boundary can meet (a uniform turn of a curved rim's
  // tangents) make exact constraints collapse or fold edges.
  std::vector<int> rimFaces;
  for (int face = 0; face < m.nFaces(); ++face)
    for (int c = 0; c < 3; ++c)
      if (m.isBoundaryVertex[m.F(face, c)]) {
        rimFaces.push_back(face);
        break;
      }
  Eigen::MatrixX3i rimF(static_cast<Eigen::Index>(rimFaces.size()), 3);
  for (std::size_t k = 0; k < rimFaces.size(); ++k) rimF.row(static_cast<Eigen::Index>(k)) = m.F.row(rimFaces[k]);
  const Eigen::MatrixX3d f0 = f;
  // A finite weight kappa: the penalty (kappa / 2) |C f|^2 instead of C f = 0, i.e. (S + I / kappa) mu = r
  // (Woodbury on K + kappa C^T C): kappa -> infinity is exact, kappa -> 0 the plain Poisson solve. The weight
  // asked for first; where it folds an edge against its target or makes a rim triangle degenerate (quasi-
  // conformal error above kMaxRimQ), ten times less, down to 1e-2 (about the plain solve): the compromise that
  // keeps the rim sound.
  constexpr double kMaxRimQ = 5.0;
  std::vector<double> weights = {weight};
  for (double w : {100.0, 10.0, 1.0, 0.1, 0.01})
    if (w < weight) weights.push_back(w);
  for (std::size_t attempt = 0; attempt < weights.size(); ++attempt) {
    const double w = weights[attempt];
    Eigen::MatrixXd A = Ssym;
    if (std::isfinite(w) && w > 0) A.diagonal().array() += 1.0 / w;
    const Eigen::LLT<Eigen::MatrixXd> llt(A);
    if (llt.info() != Eigen::Success)
      return Status::fail(StatusCode::NotConverged, "the boundary-edge constraints could not be solved");
    const Eigen::VectorXd mu = llt.solve(r);
    // f = f0 - K^-1 C^T mu, with C^T mu = sum over rows of mu n (at b) and -mu n (at a).
    multiplierTerm.setZero();
    for (int e = 0; e < ne; ++e)
      for (int i = 0; i < 2; ++i) {
        const Eigen::RowVector3d term = mu[2 * e + i] * edges[e].n[i].transpose();
        multiplierTerm.row(edges[e].b) += term;
        multiplierTerm.row(edges[e].a) -= term;
      }
    Eigen::MatrixX3d shiftTerm = multiplierTerm;
    shiftTerm.row(pinned).setZero();
    f = f0;
    f.topRows(nV - 1) -= lap.solve(shiftTerm.topRows(nV - 1));
    if (lap.info() != Eigen::Success || !f.allFinite())
      return Status::fail(StatusCode::FactorizationFailed, "the constrained Poisson solve failed");
    bool folded = false;
    for (const Edge& e : edges) {
      const Eigen::Vector3d d = (f.row(e.b) - f.row(e.a)).transpose();
      folded = folded || !(d.dot(e.n[0].cross(e.n[1])) > 0); // against (or across) its target
    }
    const double rimQ = rimFaces.empty() ? 1.0 : quasiConformalError(m.V, f, rimF).maxCoeff();
    boundaryEdgeWeightUsed = w;
    if (!folded && rimQ <= kMaxRimQ) break;
  }
  double worst = 0;
  for (const Edge& e : edges) {
    const Eigen::Vector3d d = (f.row(e.b) - f.row(e.a)).transpose();
    const Eigen::Vector3d target = e.n[0].cross(e.n[1]); // the edge's target direction
    worst = std::max(worst, safeRatio(d.cross(target).norm(), d.norm()));
  }
  constraintResidual = worst;
  return Status::success();
}

} // namespace spin
