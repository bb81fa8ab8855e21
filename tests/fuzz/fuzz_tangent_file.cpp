// libFuzzer: readTangentFile on a small open mesh (a square of 4 x 4 quads): any bytes give a Status, never a
// crash, and on success every target is a finite unit vector (scripts/fuzz.sh).

#include "spin/tangent_file.h"
#include "spin/tri_mesh.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <unistd.h>

namespace {
spin::TriMesh& mesh() {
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
} // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string path = "/tmp/spin_fuzz_tangents_" + std::to_string(getpid()) + ".txt";
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return 0;
  std::fwrite(data, 1, size, f);
  std::fclose(f);
  const spin::TriMesh& m = mesh();
  std::vector<Eigen::Vector3d> out;
  const spin::Status s = spin::readTangentFile(path, m, Eigen::MatrixX3d::Ones(m.nVertices(), 3), out);
  if (s.ok()) {
    if (static_cast<int>(out.size()) != m.nVertices()) std::abort();
    for (int v = 0; v < m.nVertices(); ++v)
      if (m.isBoundaryVertex[v] && !(std::abs(out[v].norm() - 1) < 1e-9 || out[v] == Eigen::Vector3d::Ones()))
        std::abort();
  } else if (s.message.empty()) {
    std::abort(); // a failure says what
  }
  return 0;
}
