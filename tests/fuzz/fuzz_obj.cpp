// libFuzzer: readObj, buildTriMesh, buildTriMeshReporting and repairModel on any bytes (a mesh file, with an .mtl
// beside it named "fuzz.mtl" that the input may reference): a Status, never a crash; an accepted mesh's faces
// index its vertices; whatever the repair leaves has no problem left (scripts/fuzz.sh).

#include "spin/io/obj_io.h"
#include "spin/mesh/mesh_repair.h"
#include "spin/mesh/tri_mesh.h"

#include <cstdio>
#include <cstdlib>
#include <string>
#include <unistd.h>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string dir = "/tmp/spin_fuzz_obj_" + std::to_string(getpid());
  static const bool made = [] {
    std::system(("mkdir -p " + dir).c_str());
    FILE* m = std::fopen((dir + "/fuzz.mtl").c_str(), "wb");
    if (m) std::fputs("newmtl a\nmap_Kd missing.png\n", m), std::fclose(m);
    return true;
  }();
  (void)made;
  const std::string path = dir + "/in.obj";
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return 0;
  std::fwrite(data, 1, size, f);
  std::fclose(f);
  spin::ObjModel model;
  spin::Status s = spin::readObj(path, model);
  if (!s.ok()) return s.message.empty() ? (std::abort(), 0) : 0;
  for (int v : model.cornerV)
    if (v < 0 || v >= static_cast<int>(model.positions.size())) std::abort();
  spin::TriMesh mesh;
  s = spin::buildTriMesh(model, mesh);
  if (!s.ok() && s.message.empty()) std::abort();
  if (s.ok() && mesh.F.size() && (mesh.F.minCoeff() < 0 || mesh.F.maxCoeff() >= mesh.nVertices())) std::abort();
  // What draws: every problem reported, and the repair's result has none left (several parts are allowed).
  spin::TriMesh drawn;
  s = spin::buildTriMeshReporting(model, drawn);
  if (!s.ok()) return s.message.empty() ? (std::abort(), 0) : 0;
  if (static_cast<int>(drawn.faceComponent.size()) != drawn.nFaces()) std::abort();
  spin::RepairOptions options;
  options.weld = size % 2 == 1; // both ways
  spin::ObjModel fixed;
  spin::RepairReport report;
  if (!spin::repairModel(model, options, fixed, report).ok()) return 0; // nothing left
  spin::TriMesh repaired;
  s = spin::buildTriMeshReporting(fixed, repaired);
  if (!s.ok() || !repaired.problems.empty()) {
    std::fprintf(stderr, "the repair left: %s%s\n", s.message.c_str(), repaired.problems.summary().c_str());
    std::abort();
  }
  return 0;
}
