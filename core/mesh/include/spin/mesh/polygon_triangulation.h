#pragma once
// Triangulation of one polygon face as modelling tools write them: convex or concave, planar or not, possibly
// touching itself at a vertex. Used by the triangle mesh, the repair and the OBJ writer alike, so each splits a
// polygon the same way.

#include <Eigen/Core>

#include <array>
#include <vector>

namespace spin {

/// Splits polygons into triangles, reusing its buffers from one polygon to the next.
///
/// A polygon that repeats a vertex is first cut into its loops at each repeat (a b X c d X e → X c d and
/// a b X e); loops of fewer than three corners (spurs such as a b a, or a corner written twice) have no area
/// and are left out, counted in droppedCorners(). Each loop of three or more corners is triangulated in its
/// best-fit plane (the Newell normal): a convex loop as a fan from its first corner, any other by ear clipping,
/// which gives m - 2 triangles that cover the loop once, none flipped, as long as the loop's projection does
/// not cross itself. Loops of more than kMaxEarClipCorners corners are fanned, so the cost of a hostile
/// polygon stays linear (ear clipping is quadratic to cubic in the corners).
class PolygonTriangulator {
public:
  static constexpr int kMaxEarClipCorners = 512;

  /// Triangulates the polygon whose n corners are the vertices v[0..n-1] of `positions`. Returns triangles as
  /// corner indices 0..n-1 (not vertex indices), in the polygon's own orientation; valid until the next call.
  const std::vector<std::array<int, 3>>& triangulate(const std::vector<Eigen::Vector3d>& positions, const int* v,
                                                     int n);
  /// The same for positions given as rows of a matrix.
  const std::vector<std::array<int, 3>>& triangulate(const Eigen::MatrixX3d& positions, const int* v, int n);

  /// Corners the last call left out because their loop had fewer than three corners.
  int droppedCorners() const { return dropped_; }
  /// Loops the last call found (1 for a polygon that repeats no vertex).
  int loops() const { return loops_; }
  /// The corners of each loop of three or more corners the last call found, when it had to cut the polygon
  /// (empty for a polygon that repeats no vertex).
  const std::vector<std::vector<int>>& loopCorners() const { return loopList_; }

private:
  template <class Position>
  const std::vector<std::array<int, 3>>& run(const Position& position, const int* v, int n);
  template <class Position>
  void loop(const Position& position, const std::vector<int>& corners);

  std::vector<std::array<int, 3>> triangles_;
  std::vector<std::vector<int>> loopList_;
  std::vector<int> stack_, loopCorners_, prev_, next_;
  const int* v_ = nullptr;
  std::vector<Eigen::Vector3d> points_;
  std::vector<Eigen::Vector2d> planar_;
  std::vector<char> reflex_;
  int dropped_ = 0, loops_ = 0;
};

} // namespace spin
