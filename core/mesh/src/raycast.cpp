#include "spin/mesh/raycast.h"

#include <Eigen/Geometry>
#include <cmath>

namespace spin {

bool rayHitsTriangle(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c, const Ray& ray,
                     bool frontFacesOnly, double& t, double& u, double& v) {
  const Eigen::Vector3d& d = ray.direction;
  const Eigen::Vector3d e1 = b - a, e2 = c - a;
  if (frontFacesOnly && e1.cross(e2).dot(d) >= 0) return false; // the counter-clockwise side faces away
  const Eigen::Vector3d p = d.cross(e2);
  const double det = e1.dot(p);
  if (std::abs(det) < 1e-300) return false;
  const Eigen::Vector3d s = ray.origin - a;
  u = s.dot(p) / det;
  if (u < 0 || u > 1) return false;
  const Eigen::Vector3d q = s.cross(e1);
  v = d.dot(q) / det;
  if (v < 0 || u + v > 1) return false;
  t = e2.dot(q) / det;
  return t > 0;
}

SurfaceHit raycast(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, const Ray& ray, bool frontFacesOnly) {
  SurfaceHit best;
  for (int f = 0; f < F.rows(); ++f) {
    double t = 0, u = 0, v = 0;
    if (!rayHitsTriangle(V.row(F(f, 0)), V.row(F(f, 1)), V.row(F(f, 2)), ray, frontFacesOnly, t, u, v)) continue;
    if (best.hit && t >= best.t) continue; // ties: the lower face
    best.hit = true;
    best.face = f;
    best.t = t;
    best.barycentric = Eigen::Vector3d(1 - u - v, u, v);
    best.point = ray.origin + t * ray.direction;
  }
  return best;
}

Eigen::Vector3d closestPointOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                       const Eigen::Vector3d& c) {
  // Ericson, Real-Time Collision Detection, 5.1.5: the Voronoi regions of the vertices, edges and the face.
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + (d1 / (d1 - d3)) * ab;
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + (d2 / (d2 - d6)) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  const double denom = va + vb + vc;
  if (!(std::abs(denom) > 0)) return a; // a degenerate triangle
  return a + ab * (vb / denom) + ac * (vc / denom);
}

} // namespace spin
