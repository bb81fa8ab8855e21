#include "spin/mesh/geometry.h"

#include <Eigen/Dense>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace spin {

namespace {
Eigen::Vector3d row(const Eigen::MatrixX3d& V, int i) {
  return V.row(i).transpose();
}
} // namespace

Eigen::VectorXd faceAreas(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F) {
  Eigen::VectorXd areas(F.rows());
  for (int f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d a = row(V, F(f, 0)), b = row(V, F(f, 1)), c = row(V, F(f, 2));
    areas[f] = 0.5 * (b - a).cross(c - a).norm();
  }
  return areas;
}

Eigen::VectorXd vertexAreas(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F) {
  const Eigen::VectorXd areas = faceAreas(V, F);
  Eigen::VectorXd mass = Eigen::VectorXd::Zero(V.rows());
  for (int f = 0; f < F.rows(); ++f)
    for (int c = 0; c < 3; ++c) mass[F(f, c)] += areas[f] / 3.0;
  return mass;
}

Eigen::VectorXd cotanWeights(const TriMesh& mesh) {
  // Sorted (i,j) keys of the edges let each face corner find its edge by binary search.
  const int nE = mesh.nEdges();
  std::vector<long long> keys(nE);
  const long long n = mesh.nVertices();
  for (int e = 0; e < nE; ++e) keys[e] = mesh.edges(e, 0) * n + mesh.edges(e, 1);
  std::vector<int> order(nE);
  for (int e = 0; e < nE; ++e) order[e] = e;
  std::sort(order.begin(), order.end(), [&](int a, int b) { return keys[a] < keys[b]; });
  std::vector<long long> sortedKeys(nE);
  for (int e = 0; e < nE; ++e) sortedKeys[e] = keys[order[e]];

  Eigen::VectorXd w = Eigen::VectorXd::Zero(nE);
  for (int f = 0; f < mesh.nFaces(); ++f) {
    for (int c = 0; c < 3; ++c) {
      const int k = mesh.F(f, c), i = mesh.F(f, (c + 1) % 3), j = mesh.F(f, (c + 2) % 3);
      const Eigen::Vector3d u = row(mesh.V, i) - row(mesh.V, k), v = row(mesh.V, j) - row(mesh.V, k);
      const double cotangent = u.dot(v) / u.cross(v).norm();
      const long long key = std::min(i, j) * n + std::max(i, j);
      const auto it = std::lower_bound(sortedKeys.begin(), sortedKeys.end(), key);
      SPIN_ASSERT(it != sortedKeys.end() && *it == key, "face edge missing from the edge list");
      w[order[it - sortedKeys.begin()]] += 0.5 * cotangent;
    }
  }
  return w;
}

Eigen::SparseMatrix<double> cotanLaplacian(const TriMesh& mesh) {
  return cotanLaplacian(mesh, cotanWeights(mesh));
}

Eigen::SparseMatrix<double> cotanLaplacian(const TriMesh& mesh, const Eigen::VectorXd& w) {
  SPIN_ASSERT(w.size() == mesh.nEdges(), "one cotan weight per edge");
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(4 * mesh.nEdges());
  for (int e = 0; e < mesh.nEdges(); ++e) {
    const int i = mesh.edges(e, 0), j = mesh.edges(e, 1);
    triplets.emplace_back(i, j, -w[e]);
    triplets.emplace_back(j, i, -w[e]);
    triplets.emplace_back(i, i, w[e]);
    triplets.emplace_back(j, j, w[e]);
  }
  Eigen::SparseMatrix<double> L(mesh.nVertices(), mesh.nVertices());
  L.setFromTriplets(triplets.begin(), triplets.end());
  return L;
}

Eigen::MatrixX3d vertexNormals(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F) {
  Eigen::MatrixX3d N = Eigen::MatrixX3d::Zero(V.rows(), 3);
  for (int f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d a = row(V, F(f, 0)), b = row(V, F(f, 1)), c = row(V, F(f, 2));
    const Eigen::RowVector3d n = (b - a).cross(c - a).transpose(); // |n| = 2 area: area weighting
    for (int k = 0; k < 3; ++k) N.row(F(f, k)) += n;
  }
  for (int i = 0; i < N.rows(); ++i) {
    const double len = N.row(i).norm();
    if (len > 0) N.row(i) /= len;
  }
  return N;
}

double totalArea(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F) {
  return faceAreas(V, F).sum();
}

double enclosedVolume(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F) {
  double volume = 0.0;
  for (int f = 0; f < F.rows(); ++f) volume += row(V, F(f, 0)).dot(row(V, F(f, 1)).cross(row(V, F(f, 2)))) / 6.0;
  return volume;
}

Eigen::VectorXd quasiConformalError(const Eigen::MatrixX3d& original, const Eigen::MatrixX3d& deformed,
                                    const Eigen::MatrixX3i& F) {
  // Each triangle in complex coordinates of its own plane, first edge along the real axis and scaled by its
  // length (a scale common to both edges leaves the ratio alone): u1 = |e1|^2, u2 = e1.e2 + i|e1 x e2|, and
  // w1, w2 the same of the deformed edges. The affine map is z -> alpha z + beta conj(z), whose singular values
  // are |alpha| +- |beta|; solved from w_k = alpha u_k + beta conj(u_k), with the common denominator dropped,
  //   alpha ~ w1 conj(u2) - w2 u1,  beta ~ u1 w2 - u2 w1.
  // Their real parts agree up to sign; no step cancels as the map nears a similarity (beta -> 0). Dot and
  // cross products only, no frames: at a million faces 14 ms against 111 ms with orthonormal frames.
  // Each triangle's edges are first divided by their longest (the ratio does not change when either triangle
  // is scaled): the products below are of order 1, so a mesh of size 1e-50 or 1e200 neither underflows to a
  // collapse nor overflows.
  Eigen::VectorXd q(F.rows());
  const auto unitScale = [](Eigen::Vector3d& u, Eigen::Vector3d& v) {
    const double longest = std::max(u.lpNorm<Eigen::Infinity>(), v.lpNorm<Eigen::Infinity>());
    if (!(longest > 0) || !std::isfinite(longest)) return false;
    u /= longest;
    v /= longest;
    return true;
  };
  for (int f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d a = row(original, F(f, 0));
    Eigen::Vector3d e1 = row(original, F(f, 1)) - a, e2 = row(original, F(f, 2)) - a;
    const Eigen::Vector3d b = row(deformed, F(f, 0));
    Eigen::Vector3d d1 = row(deformed, F(f, 1)) - b, d2 = row(deformed, F(f, 2)) - b;
    if (!unitScale(e1, e2) || !unitScale(d1, d2)) {
      q[f] = std::numeric_limits<double>::infinity(); // a collapsed (or non-finite) triangle
      continue;
    }
    const double s11 = e1.squaredNorm(), s12 = e1.dot(e2), sA = e1.cross(e2).norm();
    const double t11 = d1.squaredNorm(), t12 = d1.dot(d2), tA = d1.cross(d2).norm();
    const double x = s11 * t12 - s12 * t11;
    const double alpha = std::sqrt(x * x + (t11 * sA + tA * s11) * (t11 * sA + tA * s11));
    const double beta = std::sqrt(x * x + (s11 * tA - sA * t11) * (s11 * tA - sA * t11));
    const double smin = std::abs(alpha - beta);
    q[f] = (smin > 0 && std::isfinite(alpha + beta)) ? (alpha + beta) / smin : std::numeric_limits<double>::infinity();
  }
  return q;
}

QuasiConformalStats quasiConformalStats(const Eigen::VectorXd& qPerFace, const Eigen::VectorXd& originalAreas) {
  QuasiConformalStats stats;
  if (qPerFace.size() == 0) return stats;
  // Areas relative to the largest: areas of a tiny mesh (1e-320) would sum to 0, and 0 / 0 is no mean.
  const double largest = originalAreas.size() ? originalAreas.maxCoeff() : 0.0;
  if (largest > 0 && std::isfinite(largest)) {
    const Eigen::VectorXd w = originalAreas / largest;
    stats.mean = qPerFace.dot(w) / w.sum();
  } else {
    stats.mean = qPerFace.mean();
  }
  stats.max = qPerFace.maxCoeff();
  return stats;
}

Eigen::MatrixX3d Similarity::apply(const Eigen::MatrixX3d& X) const {
  Eigen::MatrixX3d Y = (scale * (X * rotation.transpose())).rowwise() + translation.transpose();
  return Y;
}

Similarity bestSimilarity(const Eigen::MatrixX3d& moving, const Eigen::MatrixX3d& target,
                          const Eigen::VectorXd& weights, bool matchArea, double areaMoving, double areaTarget) {
  SPIN_ASSERT(moving.rows() == target.rows() && weights.size() == moving.rows(), "size mismatch");
  const double wSum = weights.sum();
  const Eigen::RowVector3d cm = (weights.transpose() * moving) / wSum;
  const Eigen::RowVector3d ct = (weights.transpose() * target) / wSum;
  const Eigen::MatrixX3d P = moving.rowwise() - cm, Q = target.rowwise() - ct;
  const Eigen::Matrix3d H = P.transpose() * weights.asDiagonal() * Q; // sum w p q^T
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  if ((svd.matrixV() * svd.matrixU().transpose()).determinant() < 0) D(2, 2) = -1.0;
  Similarity s;
  s.rotation = svd.matrixV() * D * svd.matrixU().transpose();
  if (matchArea) {
    s.scale = std::sqrt(areaTarget / areaMoving);
  } else {
    const double pp = (P.array().square().rowwise().sum().matrix().transpose() * weights)(0);
    s.scale = pp > 0 ? (svd.singularValues().asDiagonal() * D).trace() / pp : 1.0;
  }
  s.translation = ct.transpose() - s.scale * s.rotation * cm.transpose();
  return s;
}

double similarityAlignedError(const Eigen::MatrixX3d& a, const Eigen::MatrixX3d& b) {
  const Eigen::VectorXd w = Eigen::VectorXd::Ones(a.rows());
  const Similarity s = bestSimilarity(a, b, w, false);
  const Eigen::MatrixX3d aligned = s.apply(a);
  const Eigen::RowVector3d cb = b.colwise().mean();
  const double radius = (b.rowwise() - cb).rowwise().norm().maxCoeff();
  return (aligned - b).rowwise().norm().maxCoeff() / radius;
}

} // namespace spin
