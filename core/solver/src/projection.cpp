#include "spin/solver/projection.h"

#include "spin/base/tolerances.h"
#include "spin/mesh/geometry.h"
#include "spin/numerics/quaternion.h"

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <cmath>

namespace spin {

namespace {

// The unit quaternion q with conj(q) v q = R v (the convention of d f~ = conj(lambda) d f lambda).
Quaternion rotationQuaternion(const Eigen::Matrix3d& R) {
  const Eigen::Quaterniond e(R); // e v e^-1 = R v
  return Quaternion(e.w(), -e.x(), -e.y(), -e.z());
}

// Per face: the best-fit similarity as a quaternion lambda_f with |lambda_f|^2 the scale.
std::vector<Quaternion> faceSimilarities(const TriMesh& m, const Eigen::MatrixX3d& target) {
  std::vector<Quaternion> q(m.nFaces());
  for (int f = 0; f < m.nFaces(); ++f) {
    const Eigen::Vector3d a = m.V.row(m.F(f, 0)), b = m.V.row(m.F(f, 1)), c = m.V.row(m.F(f, 2));
    const Eigen::Vector3d A = target.row(m.F(f, 0)), B = target.row(m.F(f, 1)), C = target.row(m.F(f, 2));
    const Eigen::Vector3d n0 = (b - a).cross(c - a).normalized(), n1 = (B - A).cross(C - A).normalized();
    Eigen::Matrix3d from, to;
    from << b - a, c - a, n0;
    to << B - A, C - A, n1;
    const Eigen::Matrix3d M = to * from.inverse(); // the affine map's linear part, normals to normals
    Eigen::JacobiSVD<Eigen::Matrix3d> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Eigen::Matrix3d R = svd.matrixU() * svd.matrixV().transpose(); // polar decomposition M = R Y
    if (R.determinant() < 0) {
      Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
      D(2, 2) = -1;
      R = svd.matrixU() * D * svd.matrixV().transpose();
    }
    // sqrt(det Y) in the plane: the geometric mean of the principal stretches = sqrt(area ratio).
    const double scale = std::sqrt((B - A).cross(C - A).norm() / (b - a).cross(c - a).norm());
    q[f] = rotationQuaternion(R) * std::sqrt(scale);
  }
  return q;
}

// Area-weighted average of the face quaternions at each vertex, signs aligned (q and -q are one rotation).
Eigen::MatrixX4d averageToVertices(const TriMesh& m, const std::vector<Quaternion>& q) {
  const Eigen::VectorXd area = faceAreas(m.V, m.F);
  std::vector<Quaternion> reference(m.nVertices()), sum(m.nVertices());
  std::vector<char> seen(m.nVertices(), 0);
  for (int f = 0; f < m.nFaces(); ++f)
    for (int c = 0; c < 3; ++c) {
      const int v = m.F(f, c);
      if (!seen[v]) reference[v] = q[f], seen[v] = 1;
      const Quaternion& r = reference[v];
      const double dot = r.w * q[f].w + r.x * q[f].x + r.y * q[f].y + r.z * q[f].z;
      sum[v] += q[f] * (dot < 0 ? -area[f] : area[f]);
    }
  // Neighbouring vertices must agree in sign too: propagate a consistent sign over the mesh by breadth-first
  // search along edges.
  Eigen::MatrixX4d mu(m.nVertices(), 4);
  std::vector<std::vector<int>> adj(m.nVertices());
  for (int e = 0; e < m.nEdges(); ++e)
    adj[m.edges(e, 0)].push_back(m.edges(e, 1)), adj[m.edges(e, 1)].push_back(m.edges(e, 0));
  std::vector<char> done(m.nVertices(), 0);
  std::vector<int> queue = {0};
  done[0] = 1;
  for (size_t k = 0; k < queue.size(); ++k) {
    const int v = queue[k];
    for (int w : adj[v]) {
      if (done[w]) continue;
      const double dot = sum[v].w * sum[w].w + sum[v].x * sum[w].x + sum[v].y * sum[w].y + sum[v].z * sum[w].z;
      if (dot < 0) sum[w] = -sum[w];
      done[w] = 1;
      queue.push_back(w);
    }
  }
  const Eigen::VectorXd mass = vertexAreas(m.V, m.F); // a third of the incident areas: the weights' sum / 3
  for (int v = 0; v < m.nVertices(); ++v) mu.row(v) << sum[v].w, sum[v].x, sum[v].y, sum[v].z;
  for (int v = 0; v < m.nVertices(); ++v) mu.row(v) /= 3.0 * mass[v];
  return mu;
}

// rho_i = Re(conj((B mu)_i) (D mu)_i) / |(B mu)_i|^2 per face.
Eigen::VectorXd fittedRho(const TriMesh& m, const Eigen::MatrixX4d& mu) {
  Eigen::VectorXd rho(m.nFaces());
  for (int f = 0; f < m.nFaces(); ++f) {
    Quaternion Dmu, Bmu;
    const Eigen::Vector3d p[3] = {m.V.row(m.F(f, 0)), m.V.row(m.F(f, 1)), m.V.row(m.F(f, 2))};
    const double area = 0.5 * (p[1] - p[0]).cross(p[2] - p[0]).norm();
    for (int c = 0; c < 3; ++c) {
      const int v = m.F(f, c);
      const Quaternion q(mu(v, 0), mu(v, 1), mu(v, 2), mu(v, 3));
      const Eigen::Vector3d e = p[(c + 2) % 3] - p[(c + 1) % 3]; // opposite edge, counter-clockwise
      Dmu += Quaternion::imaginary(-e / (2 * area)) * q;
      Bmu += q * (1.0 / 3.0);
    }
    rho[f] = safeRatio((Bmu.conj() * Dmu).w, Bmu.norm2());
  }
  return rho;
}

ProjectionResult finishProjection(const std::shared_ptr<const TriMesh>& mesh, const Eigen::MatrixX3d& target,
                                  SpinSolver& solver, const Eigen::MatrixX4d& lambda, ProjectionResult p) {
  SpinOptions o;
  o.placement = Placement::Unit;
  const SpinResult r = solver.reconstruct(lambda, o);
  if (!r.status.ok()) return p.status = r.status, p;
  p.positions = placeOnto(*mesh, r.positions, target);
  const QuasiConformalStats q =
      quasiConformalStats(quasiConformalError(mesh->V, p.positions, mesh->F), faceAreas(mesh->V, mesh->F));
  p.qMean = q.mean;
  p.qMax = q.max;
  p.distance = relativeDistance(p.positions, target);
  return p;
}

} // namespace

Status fitSimilarities(const TriMesh& mesh, const Eigen::MatrixX3d& target, Eigen::MatrixX4d& mu,
                       Eigen::VectorXd& rho) {
  if (target.rows() != mesh.nVertices() || !target.allFinite())
    return Status::invalid("the deformed mesh needs one finite position per vertex");
  const Eigen::VectorXd areas = faceAreas(target, mesh.F);
  for (int f = 0; f < mesh.nFaces(); ++f)
    if (!(areas[f] > 1e-14 * areas.mean()))
      return Status::invalid("face " + std::to_string(f + 1) + " of the deformed mesh has zero area");
  mu = averageToVertices(mesh, faceSimilarities(mesh, target));
  rho = fittedRho(mesh, mu);
  return Status::success();
}

Eigen::MatrixX4d alignToSimilarities(const Eigen::MatrixX4d& lambdaIn, const Eigen::MatrixX4d& mu) {
  Eigen::MatrixX4d lambda = lambdaIn;
  const double mean = lambda.rowwise().squaredNorm().mean();
  if (mean > 0) lambda *= std::sqrt(mu.rowwise().squaredNorm().mean() / mean);
  // lambda q is a solution for every unit quaternion q: take the q that brings lambda closest to mu, the
  // maximiser of sum_v <lambda_v q, mu_v> = q . sum_v L(lambda_v)^T mu_v.
  Eigen::Vector4d g = Eigen::Vector4d::Zero();
  for (Eigen::Index v = 0; v < lambda.rows(); ++v) {
    const Quaternion l(lambda(v, 0), lambda(v, 1), lambda(v, 2), lambda(v, 3));
    g += l.leftMatrix().transpose() * mu.row(v).transpose();
  }
  const Eigen::Vector4d best = g.norm() > 0 ? Eigen::Vector4d(g.normalized()) : Eigen::Vector4d(1, 0, 0, 0);
  const Quaternion qb(best[0], best[1], best[2], best[3]);
  for (Eigen::Index v = 0; v < lambda.rows(); ++v) {
    const Quaternion l = Quaternion(lambda(v, 0), lambda(v, 1), lambda(v, 2), lambda(v, 3)) * qb;
    lambda.row(v) << l.w, l.x, l.y, l.z;
  }
  return lambda;
}

Eigen::MatrixX3d placeOnto(const TriMesh& mesh, const Eigen::MatrixX3d& positions, const Eigen::MatrixX3d& target) {
  const Eigen::VectorXd w = vertexAreas(target, mesh.F);
  return bestSimilarity(positions, target, w, false).apply(positions);
}

double relativeDistance(const Eigen::MatrixX3d& positions, const Eigen::MatrixX3d& target) {
  const double radius = (target.rowwise() - target.colwise().mean()).rowwise().norm().maxCoeff();
  return std::sqrt((positions - target).rowwise().squaredNorm().mean()) / radius;
}

ProjectionResult projectDeformation(const std::shared_ptr<const TriMesh>& mesh, const Eigen::MatrixX3d& target,
                                    double blend, SpinOptions options) {
  ProjectionResult p;
  if (!(blend >= 0 && blend <= 1)) return p.status = Status::invalid("the blend must be in [0, 1]"), p;
  p.status = fitSimilarities(*mesh, target, p.mu, p.rho);
  if (!p.status.ok()) return p;
  SpinSolver solver(mesh);
  if (!solver.setupStatus().ok()) return p.status = solver.setupStatus(), p;
  options.placement = Placement::Unit;
  p.spin = solver.solve(p.rho, options);
  if (!p.spin.status.ok()) return p.status = p.spin.status, p;
  const Eigen::MatrixX4d mixed = (1 - blend) * alignToSimilarities(p.spin.lambda, p.mu) + blend * p.mu;
  return finishProjection(mesh, target, solver, mixed, p);
}

ProjectionResult leastSquaresFromSimilarities(const std::shared_ptr<const TriMesh>& mesh,
                                              const Eigen::MatrixX3d& target) {
  ProjectionResult p;
  p.mu = averageToVertices(*mesh, faceSimilarities(*mesh, target));
  SpinSolver solver(mesh);
  if (!solver.setupStatus().ok()) return p.status = solver.setupStatus(), p;
  return finishProjection(mesh, target, solver, p.mu, p);
}

} // namespace spin
