#pragma once
// Picking a surface: rays against triangles (Moeller-Trumbore), the nearest hit of a ray on a mesh in O(F)
// (bvh.h does it in O(log F)), and the point of a triangle closest to a point.

#include <Eigen/Core>

namespace spin {

struct Ray {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  Eigen::Vector3d direction = Eigen::Vector3d::UnitZ(); // need not be unit
};

struct SurfaceHit {
  bool hit = false;
  int face = -1;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();       // on the surface that was hit
  Eigen::Vector3d barycentric = Eigen::Vector3d::Zero(); // of `point` in `face` (maps the hit to any surface)
  double t = 0;                                          // origin + t direction
};

/// Moeller-Trumbore: whether the ray hits triangle abc at origin + t direction with t > 0, at barycentric
/// (1 - u - v, u, v); with frontFacesOnly a triangle whose counter-clockwise side faces away is missed.
bool rayHitsTriangle(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c, const Ray& ray,
                     bool frontFacesOnly, double& t, double& u, double& v);

/// The nearest triangle of positions V on faces F that the ray hits (Moeller-Trumbore). With frontFacesOnly,
/// triangles whose counter-clockwise side faces away from the ray are skipped. O(F) per ray.
SurfaceHit raycast(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, const Ray& ray, bool frontFacesOnly = true);

/// The point of triangle abc closest to p.
Eigen::Vector3d closestPointOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                       const Eigen::Vector3d& c);

} // namespace spin
