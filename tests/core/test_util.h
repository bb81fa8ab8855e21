#pragma once
// Shared fixtures for the core tests: generated meshes and smooth rho fields.

#include "spin/primitives.h"
#include "spin/tri_mesh.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace spin::test {

/// A mesh from a generator of (V, F), checked.
template <typename Generate>
std::shared_ptr<TriMesh> generatedMesh(int n, Generate generate) {
  Eigen::MatrixX3d V;
  Eigen::MatrixX3i F;
  generate(n, V, F);
  auto mesh = std::make_shared<TriMesh>();
  const Status s = buildTriMesh(V, F, *mesh);
  EXPECT_TRUE(s.ok()) << s.message;
  return mesh;
}

/// The icosahedral unit sphere (each icosahedron edge split into n).
inline std::shared_ptr<TriMesh> sphereMesh(int n) {
  return generatedMesh(n, icosahedralSphere);
}

/// The cube sphere (6 n^2 + 2 vertices).
inline std::shared_ptr<TriMesh> cubeSphereMesh(int n) {
  return generatedMesh(n, cubeSphere);
}

/// An open square grid in the z = 0 plane, [0,1]^2, n x n quads split alternately (squareGrid).
inline std::shared_ptr<TriMesh> diskMesh(int n) {
  return generatedMesh(n, squareGrid);
}

/// The part of the icosahedral unit sphere (edges split into n) whose faces' centroids lie above z = zMin: an
/// open cap with one boundary loop.
inline std::shared_ptr<TriMesh> capMesh(int n = 24, double zMin = 0.2) {
  Eigen::MatrixX3d V;
  Eigen::MatrixX3i F;
  icosahedralSphere(n, V, F);
  std::vector<Eigen::Vector3i> kept;
  for (int f = 0; f < F.rows(); ++f)
    if ((V(F(f, 0), 2) + V(F(f, 1), 2) + V(F(f, 2), 2)) / 3 > zMin) kept.push_back(F.row(f).transpose());
  Eigen::MatrixX3i Fc(kept.size(), 3);
  for (size_t i = 0; i < kept.size(); ++i) Fc.row(i) = kept[i].transpose();
  auto cap = std::make_shared<TriMesh>();
  const Status s = buildTriMesh(V, Fc, *cap);
  EXPECT_TRUE(s.ok()) << s.message;
  EXPECT_EQ(cap->nBoundaryLoops(), 1);
  return cap;
}

/// A smooth bump of rho around the direction `center`: amplitude * exp(-(angle / width)^2) at face centroids.
inline Eigen::VectorXd bumpRho(const TriMesh& mesh, const Eigen::Vector3d& center, double amplitude, double width) {
  Eigen::VectorXd rho(mesh.nFaces());
  const Eigen::Vector3d c = center.normalized();
  for (int f = 0; f < mesh.nFaces(); ++f) {
    const Eigen::Vector3d p =
        ((mesh.V.row(mesh.F(f, 0)) + mesh.V.row(mesh.F(f, 1)) + mesh.V.row(mesh.F(f, 2))) / 3.0).transpose();
    const double angle = std::acos(std::max(-1.0, std::min(1.0, p.normalized().dot(c))));
    rho[f] = amplitude * std::exp(-(angle / width) * (angle / width));
  }
  return rho;
}

/// Two smooth bumps of rho, one up at +z and one down at +x (the benchmarks' paintedRho): what a user paints.
inline Eigen::VectorXd twoBumpRho(const TriMesh& mesh) {
  Eigen::VectorXd rho(mesh.nFaces());
  for (int f = 0; f < mesh.nFaces(); ++f) {
    const Eigen::Vector3d p =
        ((mesh.V.row(mesh.F(f, 0)) + mesh.V.row(mesh.F(f, 1)) + mesh.V.row(mesh.F(f, 2))) / 3.0).transpose();
    rho[f] = 3.0 * std::exp(-(p - Eigen::Vector3d(0, 0, 1)).squaredNorm() / 0.3) -
             2.0 * std::exp(-(p - Eigen::Vector3d(1, 0, 0)).squaredNorm() / 0.2);
  }
  return rho;
}

inline std::string tmpDir(const std::string& name) {
  const std::string dir = std::string(SPIN_TEST_TMP_DIR) + "/" + name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

} // namespace spin::test
