#pragma once
// Boundary tangent files (paper Sec. 7.4): one `vertex tx ty tz` line per prescribed boundary vertex, the vertex
// numbered as in the OBJ file (1-based), '#' comments and blank lines skipped.

#include "spin/base/status.h"
#include "spin/mesh/tri_mesh.h"

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace spin {

/// The largest tangent file read (readFileBounded: a regular file, never a FIFO or a device).
constexpr std::uint64_t kMaxTangentFileBytes = std::uint64_t(1) << 30;

/// Target tangents from a file: every vertex starts at `current` (#V by 3, e.g. SpinSolver::boundaryTangents()),
/// and each line replaces one boundary vertex's. Non-unit tangents are normalised; a zero or non-finite tangent,
/// a vertex that is not on the boundary or not in the mesh, and a malformed line are errors naming the line; a
/// path that is not a readable regular file of at most kMaxTangentFileBytes is an error naming the path.
Status readTangentFile(const std::string& path, const TriMesh& mesh, const Eigen::MatrixX3d& current,
                       std::vector<Eigen::Vector3d>& out);

/// Writes one `vertex tx ty tz` line per boundary vertex (OBJ numbering, loop order), the file readTangentFile
/// reads back: written to a temporary file and renamed, so a failure leaves no partial file.
Status writeTangentFile(const std::string& path, const TriMesh& mesh, const std::vector<Eigen::Vector3d>& tangents);

} // namespace spin
