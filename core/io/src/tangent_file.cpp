#include "spin/io/tangent_file.h"

#include "spin/base/atomic_write.h"
#include "spin/base/file_read.h"

#include <cstdio>

namespace spin {

// Target tangents from `vertex tx ty tz` lines (vertex numbered as in the OBJ file, 1-based); boundary vertices
// without a line keep their tangent. Non-unit tangents are normalised; zero or non-finite ones are errors.
Status readTangentFile(const std::string& path, const TriMesh& mesh, const Eigen::MatrixX3d& current,
                       std::vector<Eigen::Vector3d>& out) {
  std::string text;
  if (Status s = readFileBounded(path, kMaxTangentFileBytes, text, "tangent file"); !s.ok()) return s;
  out.assign(mesh.nVertices(), Eigen::Vector3d::Zero());
  for (int v = 0; v < mesh.nVertices(); ++v) out[v] = current.row(v).transpose();
  std::string line;
  std::size_t pos = 0;
  for (int lineNo = 1; nextLine(text, pos, line); ++lineNo) {
    const size_t first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    long vertex = 0;
    double t[3];
    char extra = 0;
    if (std::sscanf(line.c_str(), "%ld %lf %lf %lf %c", &vertex, &t[0], &t[1], &t[2], &extra) != 4)
      return Status::invalid(path + ":" + std::to_string(lineNo) + ": expected 'vertex tx ty tz'");
    const std::string where = path + ":" + std::to_string(lineNo) + ": ";
    if (vertex < 1 || vertex > static_cast<long>(mesh.objToVertex.size()) || mesh.objToVertex[vertex - 1] < 0)
      return Status::invalid(where + "vertex " + std::to_string(vertex) + " is not a vertex of the mesh");
    const int v = mesh.objToVertex[vertex - 1];
    if (!mesh.isBoundaryVertex[v])
      return Status::invalid(where + "vertex " + std::to_string(vertex) + " is not on the boundary");
    const Eigen::Vector3d tangent(t[0], t[1], t[2]);
    if (!tangent.allFinite() || tangent.stableNorm() < 1e-12)
      return Status::invalid(where + "the tangent of vertex " + std::to_string(vertex) + " is zero or not finite");
    out[v] = tangent.stableNormalized(); // 1e300 would overflow the plain norm (found by fuzz_tangent_file)
  }
  return Status::success();
}

Status writeTangentFile(const std::string& path, const TriMesh& mesh, const std::vector<Eigen::Vector3d>& tangents) {
  if (static_cast<int>(tangents.size()) != mesh.nVertices())
    return Status::invalid(path + ": one tangent per vertex is needed");
  std::string text = "# SpinPaint boundary tangents: vertex (as numbered in the OBJ file) tx ty tz\n";
  char line[160];
  for (const std::vector<int>& loop : mesh.boundaryLoops)
    for (int v : loop) {
      const Eigen::Vector3d& t = tangents[v];
      if (!t.allFinite() || t.norm() < 1e-12)
        return Status::invalid(path + ": the tangent of vertex " + std::to_string(mesh.vertexToObj[v] + 1) +
                               " is zero or not finite");
      std::snprintf(line, sizeof line, "%d %.17g %.17g %.17g\n", mesh.vertexToObj[v] + 1, t.x(), t.y(), t.z());
      text += line;
    }
  return writeTextAtomically(path, text);
}

} // namespace spin
