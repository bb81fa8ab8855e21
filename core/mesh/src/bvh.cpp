#include "spin/mesh/bvh.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace spin {

namespace {

constexpr int kLeafSize = 4;

/// Moeller-Trumbore, the test of spin::raycast: updates best when the triangle is hit nearer.
void intersect(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, int f, const Ray& ray, bool frontFacesOnly,
               SurfaceHit& best) {
  double t = 0, u = 0, v = 0;
  if (!rayHitsTriangle(V.row(F(f, 0)), V.row(F(f, 1)), V.row(F(f, 2)), ray, frontFacesOnly, t, u, v)) return;
  if (best.hit && (t > best.t || (t == best.t && f > best.face))) return; // ties: the lower face
  best.hit = true;
  best.face = f;
  best.t = t;
  best.barycentric = Eigen::Vector3d(1 - u - v, u, v);
  best.point = ray.origin + t * ray.direction;
}

/// Entry distance of the ray into the box, +inf when it misses (slabs; inverse direction precomputed).
double entry(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, const Eigen::Vector3d& o,
             const Eigen::Vector3d& inv) {
  double t0 = 0, t1 = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k) {
    double a = (lo[k] - o[k]) * inv[k], b = (hi[k] - o[k]) * inv[k];
    if (std::isnan(a) || std::isnan(b)) { // the ray lies in the slab's plane (0 * inf)
      if (o[k] < lo[k] || o[k] > hi[k]) return std::numeric_limits<double>::infinity();
      continue;
    }
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
    if (t0 > t1) return std::numeric_limits<double>::infinity();
  }
  return t0;
}

/// Squared distance from p to the box (0 inside).
double boxDistance2(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, const Eigen::Vector3d& p) {
  return (lo - p).cwiseMax(p - hi).cwiseMax(0.0).squaredNorm();
}

/// Barycentric coordinates of q (a point of triangle abc) for a, b, c; the centroid's for a degenerate one.
Eigen::Vector3d barycentricOf(const Eigen::Vector3d& q, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                              const Eigen::Vector3d& c) {
  const Eigen::Vector3d e0 = b - a, e1 = c - a, w = q - a;
  const double d00 = e0.dot(e0), d01 = e0.dot(e1), d11 = e1.dot(e1), d20 = w.dot(e0), d21 = w.dot(e1);
  const double det = d00 * d11 - d01 * d01;
  if (!(det > 1e-300)) return Eigen::Vector3d::Constant(1.0 / 3.0);
  const double v = std::clamp((d11 * d20 - d01 * d21) / det, 0.0, 1.0);
  const double u = std::clamp((d00 * d21 - d01 * d20) / det, 0.0, 1.0 - v);
  return Eigen::Vector3d(1 - v - u, v, u);
}

} // namespace

TriangleBvh::TriangleBvh(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F) : V_(V), F_(F) {
  const int nF = static_cast<int>(F.rows());
  if (nF == 0) return;
  Eigen::MatrixX3d centroids(nF, 3);
  for (int f = 0; f < nF; ++f) centroids.row(f) = (V.row(F(f, 0)) + V.row(F(f, 1)) + V.row(F(f, 2))) / 3.0;
  order_.resize(nF);
  for (int f = 0; f < nF; ++f) order_[f] = f;
  nodes_.reserve(2 * (nF / kLeafSize + 1));
  build(0, nF, centroids);
}

int TriangleBvh::build(int first, int count, const Eigen::MatrixX3d& centroids) {
  const int index = static_cast<int>(nodes_.size());
  nodes_.emplace_back();
  Node n;
  n.first = first;
  n.count = count;
  bound(n);
  if (count > kLeafSize) {
    // Split at the median of the centroids along the longest axis of their box.
    Eigen::Vector3d lo = centroids.row(order_[first]).transpose(), hi = lo;
    for (int i = first; i < first + count; ++i) {
      lo = lo.cwiseMin(centroids.row(order_[i]).transpose());
      hi = hi.cwiseMax(centroids.row(order_[i]).transpose());
    }
    int axis = 0;
    (hi - lo).maxCoeff(&axis);
    const int half = count / 2;
    std::nth_element(order_.begin() + first, order_.begin() + first + half, order_.begin() + first + count,
                     [&](int a, int b) { return centroids(a, axis) < centroids(b, axis); });
    n.count = 0;
    n.left = build(first, half, centroids);
    n.right = build(first + half, count - half, centroids);
    n.first = first;
  }
  nodes_[index] = n;
  return index;
}

void TriangleBvh::bound(Node& n) const {
  if (n.count == 0) { // inner: the union of the children (built or refit before the parent)
    n.lo = nodes_[n.left].lo.cwiseMin(nodes_[n.right].lo);
    n.hi = nodes_[n.left].hi.cwiseMax(nodes_[n.right].hi);
    return;
  }
  n.lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  n.hi = -n.lo;
  for (int i = n.first; i < n.first + n.count; ++i)
    for (int c = 0; c < 3; ++c) {
      n.lo = n.lo.cwiseMin(V_.row(F_(order_[i], c)).transpose());
      n.hi = n.hi.cwiseMax(V_.row(F_(order_[i], c)).transpose());
    }
}

void TriangleBvh::refit(const Eigen::MatrixX3d& V) {
  if (V.rows() != V_.rows()) return;
  V_ = V;
  for (int i = static_cast<int>(nodes_.size()) - 1; i >= 0; --i) bound(nodes_[i]); // children come after parents
}

SurfaceHit TriangleBvh::raycast(const Ray& ray, bool frontFacesOnly) const {
  SurfaceHit best;
  if (nodes_.empty()) return best;
  const Eigen::Vector3d inv = ray.direction.cwiseInverse();
  int stack[128];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& n = nodes_[stack[--top]];
    const double t = entry(n.lo, n.hi, ray.origin, inv);
    if (t == std::numeric_limits<double>::infinity() || (best.hit && t > best.t)) continue;
    if (n.count > 0) {
      for (int i = n.first; i < n.first + n.count; ++i) intersect(V_, F_, order_[i], ray, frontFacesOnly, best);
    } else if (top + 2 <= 128) {
      // The nearer child last, so it is visited first.
      const double tl = entry(nodes_[n.left].lo, nodes_[n.left].hi, ray.origin, inv);
      const double tr = entry(nodes_[n.right].lo, nodes_[n.right].hi, ray.origin, inv);
      stack[top++] = tl < tr ? n.right : n.left;
      stack[top++] = tl < tr ? n.left : n.right;
    }
  }
  return best;
}

SurfaceHit TriangleBvh::nearest(const Eigen::Vector3d& p, int hintFace, double* distance2) const {
  SurfaceHit best;
  double bestD2 = std::numeric_limits<double>::infinity();
  const auto visit = [&](int f) {
    const Eigen::Vector3d a = V_.row(F_(f, 0)), b = V_.row(F_(f, 1)), c = V_.row(F_(f, 2));
    const Eigen::Vector3d q = closestPointOnTriangle(p, a, b, c);
    const double d2 = (q - p).squaredNorm();
    if (d2 >= bestD2) return;
    bestD2 = d2;
    best.hit = true;
    best.face = f;
    best.point = q;
    best.barycentric = barycentricOf(q, a, b, c);
  };
  if (hintFace >= 0 && hintFace < F_.rows()) visit(hintFace);
  if (!nodes_.empty()) {
    int stack[128];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
      const Node& n = nodes_[stack[--top]];
      if (boxDistance2(n.lo, n.hi, p) >= bestD2) continue;
      if (n.count > 0) {
        for (int i = n.first; i < n.first + n.count; ++i) visit(order_[i]);
      } else if (top + 2 <= 128) {
        const double dl = boxDistance2(nodes_[n.left].lo, nodes_[n.left].hi, p);
        const double dr = boxDistance2(nodes_[n.right].lo, nodes_[n.right].hi, p);
        stack[top++] = dl < dr ? n.right : n.left; // the nearer child last, so it is visited first
        stack[top++] = dl < dr ? n.left : n.right;
      }
    }
  }
  if (distance2) *distance2 = bestD2;
  return best;
}

} // namespace spin
