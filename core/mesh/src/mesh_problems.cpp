#include "spin/mesh/mesh_problems.h"

#include <algorithm>

namespace spin {

const char* problemKey(ProblemKind kind) {
  switch (kind) {
  case ProblemKind::RepeatedVertex:
    return "repeated_vertex";
  case ProblemKind::ZeroArea:
    return "zero_area";
  case ProblemKind::NonManifoldEdge:
    return "non_manifold_edge";
  case ProblemKind::InconsistentOrientation:
    return "inconsistent_orientation";
  case ProblemKind::NonManifoldVertex:
    return "non_manifold_vertex";
  }
  return "unknown";
}

const char* problemTitle(ProblemKind kind) {
  switch (kind) {
  case ProblemKind::RepeatedVertex:
    return "faces that repeat a vertex";
  case ProblemKind::ZeroArea:
    return "zero-area faces";
  case ProblemKind::NonManifoldEdge:
    return "edges shared by more than two faces";
  case ProblemKind::InconsistentOrientation:
    return "edges with inconsistent orientation";
  case ProblemKind::NonManifoldVertex:
    return "non-manifold vertices";
  }
  return "problems";
}

int MeshReport::count(ProblemKind kind) const {
  for (const MeshProblem& p : problems)
    if (p.kind == kind) return p.count;
  return 0;
}

std::string MeshReport::summary() const {
  std::string s;
  for (const MeshProblem& p : problems)
    s += (s.empty() ? "" : ", ") + std::to_string(p.count) + " " + problemTitle(p.kind);
  return s;
}

void MeshReport::add(ProblemKind kind, ProblemExample example) {
  auto it = std::find_if(problems.begin(), problems.end(), [&](const MeshProblem& p) { return p.kind == kind; });
  if (it == problems.end()) {
    MeshProblem p;
    p.kind = kind;
    // Keep the kinds in their enum order.
    it = problems.insert(std::upper_bound(problems.begin(), problems.end(), p,
                                          [](const MeshProblem& a, const MeshProblem& b) { return a.kind < b.kind; }),
                         p);
  }
  ++it->count;
  if (static_cast<int>(it->examples.size()) < kMaxExamples) it->examples.push_back(std::move(example));
}

} // namespace spin
