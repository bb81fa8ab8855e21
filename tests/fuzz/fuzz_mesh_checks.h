#pragma once
// What every mesh reader's fuzz target checks of a model it accepted (fuzz_ply, fuzz_stl, fuzz_off, fuzz_gltf, as
// fuzz_obj does for OBJ): its corners index its vertices and texture coordinates, buildTriMesh and
// buildTriMeshReporting give a Status with a message or a mesh whose faces index its vertices, and whatever the
// repair leaves has no problem left. A broken promise aborts (libFuzzer reports it).

#include "spin/io/mesh_io.h"
#include "spin/mesh/mesh_repair.h"
#include "spin/mesh/tri_mesh.h"

#include <cstdio>
#include <cstdlib>
#include <string>

namespace spin::fuzz {

inline void checkRead(const Status& s, const ObjModel& model, std::size_t size) {
  if (!s.ok()) {
    if (s.message.empty()) std::abort();
    return;
  }
  for (int v : model.cornerV)
    if (v < 0 || v >= static_cast<int>(model.positions.size())) std::abort();
  for (int t : model.cornerVT)
    if (t < -1 || t >= static_cast<int>(model.texcoords.size())) std::abort();
  for (int m : model.polyMaterial)
    if (m < -1 || m >= static_cast<int>(model.materialNames.size())) std::abort();
  if (model.polyStart.back() != static_cast<int>(model.cornerV.size())) std::abort();
  TriMesh mesh;
  Status b = buildTriMesh(model, mesh);
  if (!b.ok() && b.message.empty()) std::abort();
  if (b.ok() && mesh.F.size() && (mesh.F.minCoeff() < 0 || mesh.F.maxCoeff() >= mesh.nVertices())) std::abort();
  TriMesh drawn;
  b = buildTriMeshReporting(model, drawn);
  if (!b.ok()) {
    if (b.message.empty()) std::abort();
    return;
  }
  RepairOptions options;
  options.weld = size % 2 == 1;
  ObjModel fixed;
  RepairReport report;
  if (!repairModel(model, options, fixed, report).ok()) return;
  TriMesh repaired;
  b = buildTriMeshReporting(fixed, repaired);
  if (!b.ok() || !repaired.problems.empty()) {
    std::fprintf(stderr, "the repair left: %s%s\n", b.message.c_str(), repaired.problems.summary().c_str());
    std::abort();
  }
}

} // namespace spin::fuzz
