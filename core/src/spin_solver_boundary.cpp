// Boundary conditions (paper Sec. 4.3, 5.7): the eigenproblem on the reduced unknowns of U and the Poisson
// reconstruction with every boundary edge parallel to its prescribed tangent.

#include "spin_solver_internals.h"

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
// cannot express, so this path works on the real 4|V| form (stored as complex with zero imaginary parts to
// reuse the Lanczos solver); it is correct rather than fast.
void SpinSolver::Internals::solveWithBoundary(const SpinOptions& options, const CancelToken& cancel, SpinResult& result,
                                              Stopwatch& sw) {
  const TriMesh& m = *mesh;
  const int nV = m.nVertices();
  const Eigen::MatrixX3d T = tangents(options.boundaryTangent);
  boundaryTangentKind = options.boundaryTangent;
  boundaryTangentField = T;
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
          // Every entry of an off-diagonal block, zero or not: the pattern must not depend on rho (a component
          // that is exactly 0 for one rho and not for the next would change it under the kept analysis).
          if (j == k && r != c) continue; // a diagonal block is real: the identity's pattern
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
  // The analysis is kept while the pattern is the same (it depends on which vertices are boundary, and now on
  // nothing else; checked, so a change can never meet a stale analysis).
  const bool samePattern =
      boundaryAnalyzed && boundaryFactorSize == upper.rows() && boundaryPatternNonZeros == upper.nonZeros() &&
      std::equal(upper.outerIndexPtr(), upper.outerIndexPtr() + upper.outerSize() + 1, boundaryPatternOuter.begin()) &&
      std::equal(upper.innerIndexPtr(), upper.innerIndexPtr() + upper.nonZeros(), boundaryPatternInner.begin());
  if (!samePattern) {
    f.analyzePattern(upper);
    boundaryAnalyzed = f.info() == Eigen::Success;
    boundaryFactorSize = upper.rows();
    boundaryPatternNonZeros = upper.nonZeros();
    boundaryPatternOuter.assign(upper.outerIndexPtr(), upper.outerIndexPtr() + upper.outerSize() + 1);
    boundaryPatternInner.assign(upper.innerIndexPtr(), upper.innerIndexPtr() + upper.nonZeros());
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
    worst = std::max(worst, d.cross(target).norm() / std::max(d.norm(), 1e-300));
  }
  constraintResidual = worst;
  return Status::success();
}

} // namespace spin
