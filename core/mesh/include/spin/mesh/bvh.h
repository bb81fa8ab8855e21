#pragma once
// A bounding volume hierarchy over the triangles of a mesh for ray casts (the brush picks the surface under the
// cursor every frame; at a million faces the O(F) cast of raycast.h takes tens of milliseconds).
//
// Built once per connectivity (median split of face centroids on the longest axis, leaves of up to 4
// triangles); refit() updates the boxes for new positions of the same mesh in O(F) (the deformed surface after
// every solve), without rebuilding. Queries give exactly the hit of spin::raycast (same triangle test, same
// nearest-front-face rule).

#include "spin/mesh/raycast.h"

#include <Eigen/Core>
#include <vector>

namespace spin {

class TriangleBvh {
public:
  TriangleBvh() = default;
  /// Builds over faces F with positions V.
  TriangleBvh(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F);
  /// New positions of the same vertices (same F): boxes recomputed bottom-up, tree kept.
  void refit(const Eigen::MatrixX3d& V);
  /// The nearest hit as spin::raycast gives it, against the positions of the last build or refit.
  SurfaceHit raycast(const Ray& ray, bool frontFacesOnly = true) const;
  /// The point of the surface nearest to p (distance2 its squared distance, barycentric its coordinates in
  /// face), against the positions of the last build or refit. A hint face near p (-1: none) only makes the
  /// search faster: its distance bounds the boxes to visit. Ties go to the face visited first.
  SurfaceHit nearest(const Eigen::Vector3d& p, int hintFace = -1, double* distance2 = nullptr) const;
  bool empty() const { return nodes_.empty(); }
  int nFaces() const { return static_cast<int>(order_.size()); }

private:
  struct Node {
    Eigen::Vector3d lo, hi;
    int first = 0, count = 0; // leaf: faces order_[first, first + count); inner: count = 0
    int left = -1, right = -1;
  };
  int build(int first, int count, const Eigen::MatrixX3d& centroids);
  void bound(Node& n) const;
  Eigen::MatrixX3d V_;
  Eigen::MatrixX3i F_;
  std::vector<Node> nodes_; // parents before children
  std::vector<int> order_;
};

} // namespace spin
