#pragma once
// What is wrong with a mesh, all of it: the problems that stop the solve (degenerate faces, non-manifold edges
// and vertices, inconsistent orientation, non-orientable parts) each with a count and the first few places
// (file line, OBJ vertex numbers, the triangles to highlight). A mesh with such problems still opens and draws;
// painting and solving wait for a repair (mesh_repair.h). Problems that stop drawing (an unreadable file, no
// faces, an index out of range, a non-finite coordinate) are errors of readObj / buildTriMesh instead.

#include <string>
#include <vector>

namespace spin {

enum class ProblemKind {
  RepeatedVertex,          // a face that uses one vertex twice
  ZeroArea,                // a face whose corners span no area (relative to its longest edge)
  NonManifoldEdge,         // an edge shared by more than two faces
  InconsistentOrientation, // two faces traversing an edge in the same direction
  NonManifoldVertex,       // a vertex whose faces form several fans
};
constexpr int kProblemKinds = 5;

/// "repeated_vertex", "zero_area", ... (the JSON names of `spinpaint-cli info --json`).
const char* problemKey(ProblemKind kind);
/// "faces that repeat a vertex", "zero-area faces", ... (for people).
const char* problemTitle(ProblemKind kind);

struct ProblemExample {
  std::string text;             // "line 12: vertices 488, 491, 510 span no area"
  int line = 0;                 // 1-based line of the file (0 when unknown)
  std::vector<int> objVertices; // 1-based OBJ vertex numbers involved
  std::vector<int> triangles;   // TriMesh faces involved (to frame and highlight)
};

struct MeshProblem {
  ProblemKind kind{};
  int count = 0;
  std::vector<ProblemExample> examples; // the first kMaxExamples
};

struct MeshReport {
  static constexpr int kMaxExamples = 5;
  std::vector<MeshProblem> problems; // kinds with count > 0, in the order of ProblemKind

  bool empty() const { return problems.empty(); }
  int count(ProblemKind kind) const;
  /// "56 zero-area faces, 3 inconsistent orientations": one line for status texts.
  std::string summary() const;
  /// Adds one occurrence; the example is kept while fewer than kMaxExamples are.
  void add(ProblemKind kind, ProblemExample example);
};

} // namespace spin
