// spinpaint-cli info: what a mesh is: counts, topology, materials

#include "cli.h"

#include "spin/mesh/geometry.h"

#include <cstdio>
#include <iostream>

namespace spin::cli {

// === info
int cmdInfo(int argc, char** argv) {
  const Args a = parseArgs(argc, argv, 2, {}, {"--json"});
  if (!a.error.empty()) return usageError(a.error);
  if (a.positional.size() != 1) return usageError("info takes one mesh");
  ObjModel model;
  TriMesh mesh;
  // What draws is described, problems and all (only what stops drawing is an error).
  Status s = readMesh(a.positional[0], model);
  if (s.ok()) s = buildTriMeshReporting(model, mesh);
  if (!s.ok()) return fail(exitCodeFor(s), s.message);
  printWarnings(model);
  json j = meshJson(mesh);
  j["command"] = "info";
  j["input"] = a.positional[0];
  j["area"] = totalArea(mesh.V, mesh.F);
  j["unused_vertices"] = static_cast<int>(model.positions.size()) - mesh.nVertices();
  j["polygons"] = model.nPolygons();
  j["materials"] = model.materialNames;
  j["problems"] = problemsJson(mesh.problems);
  j["solvable"] = mesh.solvable();
  if (a.flags.count("--json")) {
    std::cout << j.dump(2) << "\n";
  } else {
    std::printf("%s: %d vertices (%d unused), %d polygons -> %d triangles, %d edges\n", a.positional[0].c_str(),
                mesh.nVertices(), j["unused_vertices"].get<int>(), model.nPolygons(), mesh.nFaces(), mesh.nEdges());
    // Boundary loops need a manifold, consistently oriented surface: while there are problems they are not
    // counted (a "0" would read as a closed surface).
    const int loops = mesh.nBoundaryLoops();
    const std::string boundary = !mesh.genusDefined() ? "boundary loops not counted until the problems are repaired"
                                 : loops == 1         ? "1 boundary loop"
                                                      : std::to_string(loops) + " boundary loops";
    std::printf("  %s, %s, Euler characteristic %d, %s texture coordinates, area %.6g\n", boundary.c_str(),
                genusText(mesh).c_str(), mesh.eulerCharacteristic, mesh.hasUV ? "with" : "without",
                j["area"].get<double>());
    if (mesh.nComponents > 1) std::printf("  %d parts\n", mesh.nComponents);
    for (const MeshProblem& p : mesh.problems.problems) {
      std::printf("  %d %s, e.g.\n", p.count, problemTitle(p.kind));
      for (const ProblemExample& e : p.examples) std::printf("    %s\n", e.text.c_str());
    }
    if (!mesh.problems.empty()) std::printf("  (spinpaint-cli repair fixes these)\n");
  }
  return kExitOk;
}

} // namespace spin::cli
