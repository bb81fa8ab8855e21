#pragma once
// Generated meshes: test and benchmark surfaces and the demo asset.

#include "spin/obj_io.h"

#include <Eigen/Core>

namespace spin {

/// Unit sphere from the icosahedron with every edge split into n segments (20 n^2 faces, 10 n^2 + 2 vertices),
/// vertices projected to the sphere, faces counter-clockwise seen from outside.
void icosahedralSphere(int n, Eigen::MatrixX3d& V, Eigen::MatrixX3i& F);

/// Unit sphere from a cube with every face split into an N x N grid of quads (two triangles each) and projected
/// to the sphere: 6 N^2 + 2 vertices, 12 N^2 faces.
void cubeSphere(int N, Eigen::MatrixX3d& V, Eigen::MatrixX3i& F);

/// Latitude-longitude unit sphere with texture coordinates (u = longitude / 2 pi, v = latitude from the south
/// pole), a seam at u = 0 = 1 (its vertices welded, its texture coordinates not) and one vertex per pole.
ObjModel uvSphere(int nLongitude, int nLatitude);

/// A model holding just positions and triangles (no texture coordinates), e.g. to write generated meshes.
ObjModel modelFromArrays(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F);

} // namespace spin
