#pragma once
// The small open mesh the fuzzers of per-mesh files use: a square of 4 x 4 quads (25 vertices, 32 faces).

#include "spin/mesh/tri_mesh.h"

#include <cstdlib>

namespace fuzz {
inline const spin::TriMesh& squareMesh() {
  static spin::TriMesh m = [] {
    const int n = 4;
    Eigen::MatrixX3d V((n + 1) * (n + 1), 3);
    Eigen::MatrixX3i F(2 * n * n, 3);
    for (int i = 0; i <= n; ++i)
      for (int j = 0; j <= n; ++j) V.row(i * (n + 1) + j) << j, i, 0;
    int f = 0;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        const int a = i * (n + 1) + j;
        F.row(f++) << a, a + 1, a + n + 2;
        F.row(f++) << a, a + n + 2, a + n + 1;
      }
    spin::TriMesh t;
    if (!spin::buildTriMesh(V, F, t).ok()) std::abort();
    return t;
  }();
  return m;
}
} // namespace fuzz
