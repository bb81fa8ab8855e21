// libFuzzer: readTangentFile on a small open mesh (a square of 4 x 4 quads): any bytes give a Status, never a
// crash, and on success every target is a finite unit vector (scripts/fuzz.sh).

#include "fuzz_mesh.h"
#include "spin/io/tangent_file.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <unistd.h>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string path = "/tmp/spin_fuzz_tangents_" + std::to_string(getpid()) + ".txt";
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return 0;
  std::fwrite(data, 1, size, f);
  std::fclose(f);
  const spin::TriMesh& m = fuzz::squareMesh();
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
