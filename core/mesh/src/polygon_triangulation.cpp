// Polygon triangulation: loops at repeated vertices, then a fan for convex loops and ear clipping in the
// best-fit plane for the others (see polygon_triangulation.h).

#include "spin/mesh/polygon_triangulation.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <unordered_map>

namespace spin {

namespace {

struct VectorPositions {
  const std::vector<Eigen::Vector3d>& x;
  Eigen::Vector3d operator()(int v) const { return x[v]; }
};

struct MatrixPositions {
  const Eigen::MatrixX3d& x;
  Eigen::Vector3d operator()(int v) const { return x.row(v).transpose(); }
};

double cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  return (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
}

// Strictly convex at b (a -> b -> c turns left by more than a rounding error of the edge lengths).
bool convex(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  return cross2(a, b, c) > 1e-12 * (b - a).norm() * (c - b).norm();
}

// p inside or on the counter-clockwise triangle (a, b, c).
bool inTriangle(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c,
                const Eigen::Vector2d& p) {
  return cross2(a, b, p) >= 0 && cross2(b, c, p) >= 0 && cross2(c, a, p) >= 0;
}

} // namespace

const std::vector<std::array<int, 3>>& PolygonTriangulator::triangulate(const std::vector<Eigen::Vector3d>& positions,
                                                                        const int* v, int n) {
  return run(VectorPositions{positions}, v, n);
}

const std::vector<std::array<int, 3>>& PolygonTriangulator::triangulate(const Eigen::MatrixX3d& positions, const int* v,
                                                                        int n) {
  return run(MatrixPositions{positions}, v, n);
}

template <class Position>
const std::vector<std::array<int, 3>>& PolygonTriangulator::run(const Position& position, const int* v, int n) {
  v_ = v;
  triangles_.clear();
  loopList_.clear();
  dropped_ = 0;
  loops_ = 0;
  if (n < 3) {
    dropped_ = std::max(n, 0);
    return triangles_;
  }
  if (n == 3 && v[0] != v[1] && v[1] != v[2] && v[0] != v[2]) {
    triangles_.push_back({0, 1, 2});
    loops_ = 1;
    return triangles_;
  }

  // Does any vertex repeat? Sorting keeps this O(n log n) for a polygon of any size.
  stack_.assign(v, v + n);
  std::sort(stack_.begin(), stack_.end());
  if (std::adjacent_find(stack_.begin(), stack_.end()) == stack_.end()) {
    loopCorners_.resize(n);
    for (int c = 0; c < n; ++c) loopCorners_[c] = c;
    loop(position, loopCorners_);
    return triangles_;
  }

  // Cut into loops: walking the corners, a vertex met again closes the loop since its first visit.
  std::unordered_map<int, int> at; // vertex -> its place in stack_
  stack_.clear();
  std::vector<int> closed;
  for (int c = 0; c < n; ++c) {
    const auto it = at.find(v[c]);
    if (it == at.end()) {
      at.emplace(v[c], static_cast<int>(stack_.size()));
      stack_.push_back(c);
      continue;
    }
    const int j = it->second;
    closed.assign(stack_.begin() + j, stack_.end());
    for (size_t k = j + 1; k < stack_.size(); ++k) at.erase(v[stack_[k]]);
    stack_.resize(j + 1);
    if (closed.size() >= 3) loopList_.push_back(closed);
    loop(position, closed);
  }
  closed = stack_;
  if (closed.size() >= 3) loopList_.push_back(closed);
  loop(position, closed);
  return triangles_;
}

template <class Position>
void PolygonTriangulator::loop(const Position& position, const std::vector<int>& corners) {
  const int m = static_cast<int>(corners.size());
  if (m < 3) {
    dropped_ += m;
    return;
  }
  ++loops_;
  auto fan = [&] {
    for (int k = 1; k + 1 < m; ++k) triangles_.push_back({corners[0], corners[k], corners[k + 1]});
  };
  if (m == 3 || m > kMaxEarClipCorners) return fan();

  // The best-fit plane: Newell's normal about the centroid, and a right-handed basis (u, w, normal) in which the
  // loop runs counter-clockwise.
  points_.resize(m);
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (int k = 0; k < m; ++k) centroid += points_[k] = position(v_[corners[k]]);
  centroid /= m;
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  for (int k = 0; k < m; ++k) normal += (points_[k] - centroid).cross(points_[(k + 1) % m] - centroid);
  if (!(normal.norm() > 0) || !normal.allFinite()) return fan(); // no area: the zero-area checks see the fan
  normal.normalize();
  int least = 0;
  normal.cwiseAbs().minCoeff(&least);
  const Eigen::Vector3d u = normal.cross(Eigen::Vector3d::Unit(least)).normalized(), w = normal.cross(u);
  planar_.resize(m);
  for (int k = 0; k < m; ++k) planar_[k] = {(points_[k] - centroid).dot(u), (points_[k] - centroid).dot(w)};

  prev_.resize(m);
  next_.resize(m);
  reflex_.resize(m);
  for (int k = 0; k < m; ++k) prev_[k] = (k + m - 1) % m, next_[k] = (k + 1) % m;
  auto update = [&](int k) { reflex_[k] = !convex(planar_[prev_[k]], planar_[k], planar_[next_[k]]); };
  bool allConvex = true;
  for (int k = 0; k < m; ++k) update(k), allConvex = allConvex && !reflex_[k];
  if (allConvex) return fan();

  // Ear clipping: an ear is a convex corner whose triangle holds no other corner (only reflex corners can lie
  // in it). Corners at the same place as the ear's own (a polygon that touches itself) do not block it.
  auto isEar = [&](int k) {
    if (reflex_[k]) return false;
    const int a = prev_[k], c = next_[k];
    for (int r = next_[c]; r != a; r = next_[r]) {
      if (!reflex_[r]) continue;
      const Eigen::Vector2d& q = planar_[r];
      if (q == planar_[a] || q == planar_[k] || q == planar_[c]) continue;
      if (inTriangle(planar_[a], planar_[k], planar_[c], q)) return false;
    }
    return true;
  };
  auto clip = [&](int k) {
    const int a = prev_[k], c = next_[k];
    triangles_.push_back({corners[a], corners[k], corners[c]});
    next_[a] = c, prev_[c] = a;
    update(a), update(c);
  };
  int k = 0, left = m, sinceClip = 0;
  while (left > 3) {
    if (isEar(k)) {
      const int back = prev_[k];
      clip(k);
      --left;
      k = back;
      sinceClip = 0;
      continue;
    }
    k = next_[k];
    if (++sinceClip <= left) continue;
    // No ear: the projection crosses itself or is flat. Clip the most convex corner so the loop still gets
    // m - 2 triangles; the mesh's checks report any that come out flat.
    int best = k;
    double bestTurn = -INFINITY;
    for (int r = 0, at = k; r < left; ++r, at = next_[at]) {
      const double turn = cross2(planar_[prev_[at]], planar_[at], planar_[next_[at]]);
      if (turn > bestTurn) bestTurn = turn, best = at;
    }
    k = prev_[best];
    clip(best);
    --left;
    sinceClip = 0;
  }
  triangles_.push_back({corners[prev_[k]], corners[k], corners[next_[k]]});
}

} // namespace spin
