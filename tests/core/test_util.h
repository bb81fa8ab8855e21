#pragma once
// What the core tests share: the generated meshes and rho fields of tests/support (test_meshes.h), each mesh a
// fresh copy of the shared one (a test may change its own) and checked with GoogleTest, and scratch folders.

#include "spin/mesh/primitives.h"
#include "spin/mesh/tri_mesh.h"
#include "test_meshes.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace spin::test {

/// A copy of a shared mesh of tests/support that the caller owns and may change.
inline std::shared_ptr<TriMesh> copyOf(const std::shared_ptr<const TriMesh>& mesh) {
  return std::make_shared<TriMesh>(*mesh);
}

/// The icosahedral unit sphere (each icosahedron edge split into n).
inline std::shared_ptr<TriMesh> sphereMesh(int n) {
  return copyOf(test_support::icosahedralSphereMesh(n));
}

/// The cube sphere (6 n^2 + 2 vertices).
inline std::shared_ptr<TriMesh> cubeSphereMesh(int n) {
  return copyOf(test_support::cubeSphereMesh(n));
}

/// An open square grid in the z = 0 plane, [0,1]^2, n x n quads split alternately (squareGrid).
inline std::shared_ptr<TriMesh> diskMesh(int n) {
  return copyOf(test_support::squareMesh(n));
}

/// The part of the icosahedral unit sphere (edges split into n) whose faces' centroids lie above z = zMin: an
/// open cap with one boundary loop.
inline std::shared_ptr<TriMesh> capMesh(int n = 24, double zMin = 0.2) {
  auto cap = copyOf(test_support::icosahedralCapMesh(n, zMin));
  EXPECT_EQ(cap->nBoundaryLoops(), 1);
  return cap;
}

/// A smooth bump of rho around the direction `center`: amplitude * exp(-(angle / width)^2) at face centroids.
using test_support::bumpRho;
/// Two smooth bumps of rho, one up at +z and one down at +x (the benchmarks' too): what a user paints.
using test_support::twoBumpRho;

inline std::string tmpDir(const std::string& name) {
  const std::string dir = std::string(SPIN_TEST_TMP_DIR) + "/" + name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

} // namespace spin::test
