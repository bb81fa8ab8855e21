#pragma once
// Generated meshes: test and benchmark surfaces and the demo asset.

#include "spin/mesh/obj_model.h"

#include <Eigen/Core>
#include <string>

namespace spin {

/// Unit sphere from the icosahedron with every edge split into n segments (20 n^2 faces, 10 n^2 + 2 vertices),
/// vertices projected to the sphere, faces counter-clockwise seen from outside.
void icosahedralSphere(int n, Eigen::MatrixX3d& V, Eigen::MatrixX3i& F);

/// Unit sphere from a cube with every face split into an N x N grid of quads (two triangles each) and projected
/// to the sphere: 6 N^2 + 2 vertices, 12 N^2 faces.
void cubeSphere(int N, Eigen::MatrixX3d& V, Eigen::MatrixX3i& F);

/// The unit square [0,1]^2 in the plane z = 0, an open flat disk with one boundary loop: (n + 1)^2 vertices on a
/// grid (row i, column j at (j / n, i / n, 0), index i (n + 1) + j) and n x n quads, each split into two triangles
/// along alternating diagonals (a checkerboard, so no direction is preferred): 2 n^2 faces, counter-clockwise seen
/// from +z.
void squareGrid(int n, Eigen::MatrixX3d& V, Eigen::MatrixX3i& F);

/// The cube sphere (N even) with conformal texture coordinates: each hemisphere is mapped by stereographic
/// projection onto a disc of the atlas (north y >= 0 centred at (0.25, 0.25), south at (0.75, 0.25), radius
/// 0.24; the top half of the atlas is unused), with the seam on the equator, an edge loop of the mesh. A
/// checkerboard is conformal: its squares stay squares (they grow by 2x from pole to equator). One `vt` per
/// face corner. With a non-empty mtllib every face uses `material` from it.
ObjModel texturedSphere(int N, const std::string& mtllib = "", const std::string& material = "");
/// The atlas coordinates of a unit direction on one hemisphere, and back: the direction of atlas point (u, v)
/// (false outside the discs, with the nearest equator point).
Eigen::Vector2d stereographicAtlasUV(const Eigen::Vector3d& direction, bool north);
bool stereographicAtlasDirection(double u, double v, Eigen::Vector3d& direction);

/// Latitude-longitude unit sphere with texture coordinates (u = longitude / 2 pi, v = latitude from the south
/// pole), a seam at u = 0 = 1 (its vertices welded, its texture coordinates not) and one vertex per pole.
ObjModel uvSphere(int nLongitude, int nLatitude);

/// A model holding just positions and triangles (no texture coordinates), e.g. to write generated meshes.
ObjModel modelFromArrays(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F);

} // namespace spin
