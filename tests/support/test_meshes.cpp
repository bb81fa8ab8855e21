#include "test_meshes.h"

#include "spin/io/obj_io.h"
#include "spin/mesh/primitives.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <mutex>
#include <utility>
#include <vector>

namespace spin::test_support {

namespace {

// The mesh of `key` from `make`, made once: each caller's lambda is its own type, so each has its own cache.
template <typename Key, typename Make>
std::shared_ptr<const TriMesh> cached(const Key& key, Make make) {
  static std::mutex mutex;
  static std::map<Key, std::shared_ptr<const TriMesh>> cache;
  const std::lock_guard<std::mutex> lock(mutex);
  std::shared_ptr<const TriMesh>& mesh = cache[key];
  if (!mesh) mesh = make();
  return mesh;
}

// The arrays of a generator of primitives.h.
struct Arrays {
  Eigen::MatrixX3d V;
  Eigen::MatrixX3i F;
};
Arrays generate(void (*generator)(int, Eigen::MatrixX3d&, Eigen::MatrixX3i&), int n) {
  Arrays a;
  generator(n, a.V, a.F);
  return a;
}

Eigen::Vector3d centroid(const TriMesh& mesh, int f) {
  return ((mesh.V.row(mesh.F(f, 0)) + mesh.V.row(mesh.F(f, 1)) + mesh.V.row(mesh.F(f, 2))) / 3.0).transpose();
}

} // namespace

std::shared_ptr<TriMesh> buildMesh(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F) {
  auto mesh = std::make_shared<TriMesh>();
  if (const Status s = buildTriMesh(V, F, *mesh); !s.ok()) {
    std::fprintf(stderr, "test_support: a generated mesh does not build: %s\n", s.message.c_str());
    std::abort();
  }
  return mesh;
}

std::shared_ptr<const TriMesh> icosahedralSphereMesh(int n) {
  return cached(n, [n] {
    const Arrays a = generate(icosahedralSphere, n);
    return buildMesh(a.V, a.F);
  });
}

std::shared_ptr<const TriMesh> cubeSphereMesh(int n) {
  return cached(n, [n] {
    const Arrays a = generate(cubeSphere, n);
    return buildMesh(a.V, a.F);
  });
}

std::shared_ptr<const TriMesh> squareMesh(int n) {
  return cached(n, [n] {
    const Arrays a = generate(squareGrid, n);
    return buildMesh(a.V, a.F);
  });
}

std::shared_ptr<const TriMesh> icosahedralCapMesh(int n, double zMin) {
  return cached(std::make_pair(n, zMin), [n, zMin] {
    const Arrays a = generate(icosahedralSphere, n);
    return buildMesh(a.V, facesAbove(a.V, a.F, zMin));
  });
}

std::shared_ptr<const TriMesh> cubeSphereCapMesh(int n, double zMin) {
  return cached(std::make_pair(n, zMin), [n, zMin] {
    const Arrays a = generate(cubeSphere, n);
    return buildMesh(a.V, facesAbove(a.V, a.F, zMin));
  });
}

Eigen::MatrixX3i facesAbove(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, double zMin) {
  std::vector<int> kept;
  for (int f = 0; f < F.rows(); ++f)
    if ((V(F(f, 0), 2) + V(F(f, 1), 2) + V(F(f, 2), 2)) / 3 > zMin) kept.push_back(f);
  Eigen::MatrixX3i G(static_cast<Eigen::Index>(kept.size()), 3);
  for (std::size_t i = 0; i < kept.size(); ++i) G.row(static_cast<Eigen::Index>(i)) = F.row(kept[i]);
  return G;
}

void dropUnusedVertices(Eigen::MatrixX3d& V, Eigen::MatrixX3i& F) {
  std::vector<int> index(V.rows(), -1);
  std::vector<Eigen::Vector3d> used;
  for (int f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      int& i = index[F(f, k)];
      if (i < 0) i = static_cast<int>(used.size()), used.push_back(V.row(F(f, k)).transpose());
      F(f, k) = i;
    }
  V.resize(static_cast<Eigen::Index>(used.size()), 3);
  for (std::size_t i = 0; i < used.size(); ++i) V.row(static_cast<Eigen::Index>(i)) = used[i].transpose();
}

Status writeTrianglesObj(const std::string& path, const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F) {
  const ObjModel model = modelFromArrays(V, F);
  return writeObj(path, model, model.positions);
}

Eigen::VectorXd twoBumpRho(const TriMesh& mesh) {
  Eigen::VectorXd rho(mesh.nFaces());
  for (int f = 0; f < mesh.nFaces(); ++f) {
    const Eigen::Vector3d p = centroid(mesh, f);
    rho[f] = 3.0 * std::exp(-(p - Eigen::Vector3d(0, 0, 1)).squaredNorm() / 0.3) -
             2.0 * std::exp(-(p - Eigen::Vector3d(1, 0, 0)).squaredNorm() / 0.2);
  }
  return rho;
}

Eigen::VectorXd bumpRho(const TriMesh& mesh, const Eigen::Vector3d& center, double amplitude, double width) {
  Eigen::VectorXd rho(mesh.nFaces());
  const Eigen::Vector3d c = center.normalized();
  for (int f = 0; f < mesh.nFaces(); ++f) {
    const Eigen::Vector3d p = centroid(mesh, f);
    const double angle = std::acos(std::max(-1.0, std::min(1.0, p.normalized().dot(c))));
    rho[f] = amplitude * std::exp(-(angle / width) * (angle / width));
  }
  return rho;
}

Eigen::VectorXd cornerBumpRho(const TriMesh& mesh, double amplitude) {
  Eigen::VectorXd rho(mesh.nFaces());
  for (int f = 0; f < mesh.nFaces(); ++f)
    rho[f] = amplitude * std::exp(-(mesh.V.row(mesh.F(f, 0)) - Eigen::RowVector3d(0.3, 0, 0.95)).squaredNorm() / 0.1);
  return rho;
}

} // namespace spin::test_support
