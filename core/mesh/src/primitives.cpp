#include "spin/mesh/primitives.h"

#include "spin/base/status.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <vector>

namespace spin {

void icosahedralSphere(int n, Eigen::MatrixX3d& V, Eigen::MatrixX3i& F) {
  SPIN_ASSERT(n >= 1, "n must be positive");
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  const std::array<Eigen::Vector3d, 12> ico = {{{-1, t, 0},
                                                {1, t, 0},
                                                {-1, -t, 0},
                                                {1, -t, 0},
                                                {0, -1, t},
                                                {0, 1, t},
                                                {0, -1, -t},
                                                {0, 1, -t},
                                                {t, 0, -1},
                                                {t, 0, 1},
                                                {-t, 0, -1},
                                                {-t, 0, 1}}};
  const int faces[20][3] = {{0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                            {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
                            {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  // A point is keyed by its integer barycentric weights on the icosahedron's vertices, so points on shared
  // edges and corners are welded exactly.
  std::map<std::array<int, 6>, int> index;
  std::vector<Eigen::Vector3d> points;
  std::vector<Eigen::Vector3i> tris;
  auto vertex = [&](const int c[3], int a, int b) {
    const int w[3] = {n - a - b, a, b};
    std::array<std::pair<int, int>, 3> key3 = {{{c[0], w[0]}, {c[1], w[1]}, {c[2], w[2]}}};
    std::sort(key3.begin(), key3.end());
    std::array<int, 6> key{};
    int k = 0;
    for (auto& [id, weight] : key3)
      if (weight != 0) key[k++] = id, key[k++] = weight;
    for (; k < 6; ++k) key[k] = -1;
    auto it = index.find(key);
    if (it != index.end()) return it->second;
    const Eigen::Vector3d p = (w[0] * ico[c[0]] + w[1] * ico[c[1]] + w[2] * ico[c[2]]).normalized();
    points.push_back(p);
    return index[key] = static_cast<int>(points.size()) - 1;
  };
  for (const auto& c : faces) {
    for (int a = 0; a < n; ++a) {
      for (int b = 0; a + b < n; ++b) {
        const int p0 = vertex(c, a, b), p1 = vertex(c, a + 1, b), p2 = vertex(c, a, b + 1);
        tris.emplace_back(p0, p1, p2);
        if (a + b + 1 < n) tris.emplace_back(p1, vertex(c, a + 1, b + 1), p2);
      }
    }
  }
  V.resize(points.size(), 3);
  for (size_t i = 0; i < points.size(); ++i) V.row(i) = points[i].transpose();
  F.resize(tris.size(), 3);
  for (size_t i = 0; i < tris.size(); ++i) F.row(i) = tris[i].transpose();
}

void cubeSphere(int N, Eigen::MatrixX3d& V, Eigen::MatrixX3i& F) {
  SPIN_ASSERT(N >= 1, "N must be positive");
  std::map<std::array<int, 3>, int> index;
  std::vector<Eigen::Vector3d> points;
  std::vector<Eigen::Vector3i> tris;
  auto vertex = [&](const std::array<int, 3>& g) {
    auto it = index.find(g);
    if (it != index.end()) return it->second;
    // Equal-angle projection gives more uniform triangles than normalising the cube point.
    Eigen::Vector3d p;
    for (int k = 0; k < 3; ++k) p[k] = std::tan(M_PI / 4.0 * (2.0 * g[k] / N - 1.0));
    points.push_back(p.normalized());
    return index[g] = static_cast<int>(points.size()) - 1;
  };
  for (int axis = 0; axis < 3; ++axis) {
    for (int side = 0; side < 2; ++side) {
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      for (int i = 0; i < N; ++i) {
        for (int j = 0; j < N; ++j) {
          // Quad corners as grid coordinates, counter-clockwise seen from outside.
          std::array<std::array<int, 2>, 4> q = {{{i, j}, {i + 1, j}, {i + 1, j + 1}, {i, j + 1}}};
          if (side == 0) std::swap(q[1], q[3]);
          auto emit = [&](int c0, int c1, int c2) {
            Eigen::Vector3i t;
            const int cs[3] = {c0, c1, c2};
            for (int k = 0; k < 3; ++k) {
              std::array<int, 3> p{};
              p[axis] = side * N;
              p[u] = q[cs[k]][0];
              p[v] = q[cs[k]][1];
              t[k] = vertex(p);
            }
            tris.push_back(t);
          };
          // Alternate the diagonal so the triangulation has no preferred direction.
          if ((i + j) % 2 == 0) {
            emit(0, 1, 2);
            emit(0, 2, 3);
          } else {
            emit(0, 1, 3);
            emit(1, 2, 3);
          }
        }
      }
    }
  }
  V.resize(points.size(), 3);
  for (size_t i = 0; i < points.size(); ++i) V.row(i) = points[i].transpose();
  F.resize(tris.size(), 3);
  for (size_t i = 0; i < tris.size(); ++i) F.row(i) = tris[i].transpose();
}

void squareGrid(int n, Eigen::MatrixX3d& V, Eigen::MatrixX3i& F) {
  SPIN_ASSERT(n >= 1, "n must be positive");
  V.resize((n + 1) * (n + 1), 3);
  F.resize(2 * n * n, 3);
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j) V.row(i * (n + 1) + j) << double(j) / n, double(i) / n, 0.0;
  int f = 0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const int a = i * (n + 1) + j, b = a + 1, c = a + n + 2, d = a + n + 1;
      if ((i + j) % 2) {
        F.row(f++) << a, b, c;
        F.row(f++) << a, c, d;
      } else {
        F.row(f++) << a, b, d;
        F.row(f++) << b, c, d;
      }
    }
}

// The stereographic atlas: two discs in the lower half of [0, 1]^2, centred at (0.25, 0.25) (north, y >= 0)
// and (0.75, 0.25) (south), radius 0.24 at the equator.
namespace {
constexpr double kDiscRadius = 0.24;
}

Eigen::Vector2d stereographicAtlasUV(const Eigen::Vector3d& p, bool north) {
  // Projection from the opposite pole onto the equatorial plane: conformal, the equator at radius 1.
  const double denom = north ? 1.0 + p.y() : 1.0 - p.y();
  // Signs chosen so both discs keep the surface's orientation (u x v along the outward normal).
  const double x = p.x() / denom, z = (north ? -1.0 : 1.0) * p.z() / denom;
  return {(north ? 0.25 : 0.75) + kDiscRadius * x, 0.25 + kDiscRadius * z};
}

bool stereographicAtlasDirection(double u, double v, Eigen::Vector3d& direction) {
  const bool north = u < 0.5;
  double x = (u - (north ? 0.25 : 0.75)) / kDiscRadius, z = (v - 0.25) / kDiscRadius;
  const double r2 = x * x + z * z;
  const bool inside = r2 <= 1.0 + 1e-9;
  if (r2 > 1.0) x /= std::sqrt(r2), z /= std::sqrt(r2); // outside the disc: its nearest equator point
  const double rr = std::min(r2, 1.0);
  const double y = (1.0 - rr) / (1.0 + rr);
  const double scale = 2.0 / (1.0 + rr);
  direction = Eigen::Vector3d(scale * x, north ? y : -y, (north ? -1.0 : 1.0) * scale * z);
  direction.normalize();
  return inside;
}

ObjModel texturedSphere(int N, const std::string& mtllib, const std::string& material) {
  SPIN_ASSERT(N >= 2 && N % 2 == 0, "N must be even, so the equator is an edge loop");
  Eigen::MatrixX3d V;
  Eigen::MatrixX3i F;
  cubeSphere(N, V, F);
  ObjModel m = modelFromArrays(V, F);
  m.texcoords.clear();
  for (int f = 0; f < F.rows(); ++f) {
    const bool north = (V(F(f, 0), 1) + V(F(f, 1), 1) + V(F(f, 2), 1)) > 0; // the equator is an edge loop
    for (int c = 0; c < 3; ++c) {
      m.texcoords.push_back(stereographicAtlasUV(V.row(F(f, c)).transpose(), north));
      m.cornerVT[3 * f + c] = 3 * f + c;
    }
  }
  if (!mtllib.empty()) {
    m.mtllibs = {mtllib};
    m.materialNames = {material};
    m.diffuseTextures = {""};
    m.polyMaterial.assign(m.nPolygons(), 0);
  }
  return m;
}

ObjModel modelFromArrays(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F) {
  ObjModel m;
  for (int i = 0; i < V.rows(); ++i) m.positions.push_back(V.row(i).transpose());
  m.positionLine.assign(V.rows(), 0);
  m.polyStart.assign(1, 0);
  for (int f = 0; f < F.rows(); ++f) {
    for (int c = 0; c < 3; ++c) {
      m.cornerV.push_back(F(f, c));
      m.cornerVT.push_back(-1);
      m.cornerVN.push_back(-1);
    }
    m.polyStart.push_back(static_cast<int>(m.cornerV.size()));
    m.polyMaterial.push_back(-1);
    m.polyLine.push_back(0);
  }
  return m;
}

ObjModel uvSphere(int nLon, int nLat) {
  SPIN_ASSERT(nLon >= 3 && nLat >= 2, "too few segments");
  ObjModel m;
  // Positions: south pole, rings 1..nLat-1 (nLon each), north pole.
  m.positions.push_back({0, 0, -1});
  for (int r = 1; r < nLat; ++r) {
    const double theta = M_PI * r / nLat - M_PI / 2; // latitude
    for (int k = 0; k < nLon; ++k) {
      const double phi = 2 * M_PI * k / nLon;
      m.positions.push_back({std::cos(theta) * std::cos(phi), std::cos(theta) * std::sin(phi), std::sin(theta)});
    }
  }
  m.positions.push_back({0, 0, 1});
  m.positionLine.assign(m.positions.size(), 0);
  const int north = static_cast<int>(m.positions.size()) - 1;
  auto ring = [&](int r, int k) { return 1 + (r - 1) * nLon + (k % nLon); };
  // Texture coordinates: a (nLon+1) x (nLat+1) grid; the pole rows have one vt per triangle (at its middle).
  auto vt = [&](int r, int k) { return r * (nLon + 1) + k; };
  for (int r = 0; r <= nLat; ++r)
    for (int k = 0; k <= nLon; ++k) {
      const double u = static_cast<double>(k) / nLon, v = static_cast<double>(r) / nLat;
      m.texcoords.push_back({r == 0 || r == nLat ? std::min(1.0, u + 0.5 / nLon) : u, v});
    }
  auto tri = [&](int a, int ta, int b, int tb, int c, int tc) {
    m.cornerV.insert(m.cornerV.end(), {a, b, c});
    m.cornerVT.insert(m.cornerVT.end(), {ta, tb, tc});
    m.cornerVN.insert(m.cornerVN.end(), {-1, -1, -1});
    m.polyStart.push_back(static_cast<int>(m.cornerV.size()));
    m.polyMaterial.push_back(-1);
    m.polyLine.push_back(0);
  };
  for (int k = 0; k < nLon; ++k) tri(0, vt(0, k), ring(1, k + 1), vt(1, k + 1), ring(1, k), vt(1, k));
  for (int r = 1; r < nLat - 1; ++r)
    for (int k = 0; k < nLon; ++k) {
      // quad (r,k) (r,k+1) (r+1,k+1) (r+1,k), counter-clockwise seen from outside
      tri(ring(r, k), vt(r, k), ring(r, k + 1), vt(r, k + 1), ring(r + 1, k + 1), vt(r + 1, k + 1));
      tri(ring(r, k), vt(r, k), ring(r + 1, k + 1), vt(r + 1, k + 1), ring(r + 1, k), vt(r + 1, k));
    }
  for (int k = 0; k < nLon; ++k)
    tri(ring(nLat - 1, k), vt(nLat - 1, k), ring(nLat - 1, k + 1), vt(nLat - 1, k + 1), north, vt(nLat, k));
  return m;
}

} // namespace spin
