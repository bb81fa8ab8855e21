#pragma once
// The meshes and rho fields the tests and the benchmarks share (tests/support, no GoogleTest): generated spheres,
// caps and squares, built once per size in a process and shared read-only after that, and smooth fields of rho.

#include "spin/base/status.h"
#include "spin/mesh/tri_mesh.h"

#include <Eigen/Core>
#include <memory>
#include <string>

namespace spin::test_support {

// === Built meshes, cached by size: the first call builds the mesh, later calls (from any thread) return the same
// one. A caller that changes a mesh changes a copy (a TriMesh is a value). A generated mesh that does not build
// ends the program with the message: it is a broken generator, not a result.

/// The icosahedral unit sphere, each icosahedron edge split into n (10 n^2 + 2 vertices, 20 n^2 faces).
std::shared_ptr<const TriMesh> icosahedralSphereMesh(int n);
/// The cube sphere (6 n^2 + 2 vertices, 12 n^2 faces).
std::shared_ptr<const TriMesh> cubeSphereMesh(int n);
/// The open square [0,1]^2 of squareGrid (primitives.h): (n + 1)^2 vertices, 2 n^2 faces, one boundary loop.
std::shared_ptr<const TriMesh> squareMesh(int n);
/// The cap of the icosahedral sphere (edges split into n): the faces whose centroid has z > zMin.
std::shared_ptr<const TriMesh> icosahedralCapMesh(int n, double zMin);
/// The cap of the cube sphere: the faces whose centroid has z > zMin (zMin = 0: the upper half, 6 n^2 faces).
std::shared_ptr<const TriMesh> cubeSphereCapMesh(int n, double zMin = 0);

/// A mesh built from arrays, not cached; ends the program with the message where it does not build.
std::shared_ptr<TriMesh> buildMesh(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F);

// === Arrays: for meshes a caller changes before building them, or writes as files

/// The faces of F whose centroid (the mean of its corners) has z > zMin; V keeps every vertex, used or not.
Eigen::MatrixX3i facesAbove(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, double zMin);
/// Drops the vertices no face uses; the others are numbered in the order the faces (row by row) first use them.
void dropUnusedVertices(Eigen::MatrixX3d& V, Eigen::MatrixX3i& F);
/// Writes positions and triangles as an OBJ (no texture coordinates); every `v` of V, used or not.
Status writeTrianglesObj(const std::string& path, const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F);

// === Fields of rho, one value per face

/// Two smooth bumps at the face centroids p: 3 exp(-|p - z|^2 / 0.3) - 2 exp(-|p - x|^2 / 0.2), one up at +z and
/// one down at +x: what a user paints.
Eigen::VectorXd twoBumpRho(const TriMesh& mesh);
/// A smooth bump around the direction `center`: amplitude * exp(-(angle / width)^2) at the face centroids.
Eigen::VectorXd bumpRho(const TriMesh& mesh, const Eigen::Vector3d& center, double amplitude, double width);
/// amplitude * exp(-|p - (0.3, 0, 0.95)|^2 / 0.1) at each face's first corner p: a bump near the top of a cap.
Eigen::VectorXd cornerBumpRho(const TriMesh& mesh, double amplitude);

} // namespace spin::test_support
