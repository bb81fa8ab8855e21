// spinpaint-cli stats: two immersions of one mesh compared: conformal error, area, volume

#include "cli.h"

#include "spin/mesh/geometry.h"

#include <cstdio>
#include <iostream>

namespace spin::cli {

// === stats
int cmdStats(int argc, char** argv) {
  const Args a = parseArgs(argc, argv, 2, {}, {"--json"});
  if (!a.error.empty()) return usageError(a.error);
  if (a.positional.size() != 2) return usageError("stats takes ORIGINAL.obj DEFORMED.obj");
  // As apply reads its input: several parts are fine, what blocks a solve is named.
  Loaded l0, l1;
  Status s = loadInput(a.positional[0], l0, nullptr);
  if (!s.ok()) return fail(exitCodeFor(s), s.message);
  s = loadInput(a.positional[1], l1, nullptr);
  if (!s.ok()) return fail(exitCodeFor(s), s.message);
  const TriMesh &t0 = *l0.mesh, &t1 = *l1.mesh;
  if (t0.nVertices() != t1.nVertices() || t0.F != t1.F)
    return fail(kExitBadInput, a.positional[1] + ": does not have the same vertices and faces as " + a.positional[0] +
                                   " (stats compares two immersions of one mesh)");
  const Eigen::VectorXd q = quasiConformalError(t0.V, t1.V, t0.F);
  const QuasiConformalStats qs = quasiConformalStats(q, faceAreas(t0.V, t0.F));
  const double area0 = totalArea(t0.V, t0.F), area1 = totalArea(t1.V, t1.F);
  json j = {{"command", "stats"},
            {"original", a.positional[0]},
            {"deformed", a.positional[1]},
            {"q_mean", qs.mean},
            {"q_max", qs.max},
            {"area_original", area0},
            {"area_deformed", area1},
            {"area_change", area1 / area0 - 1.0}};
  j.update(meshJson(t0));
  if (t0.closed()) {
    const double vol0 = enclosedVolume(t0.V, t0.F), vol1 = enclosedVolume(t1.V, t1.F);
    j["volume_original"] = vol0;
    j["volume_deformed"] = vol1;
    j["volume_change"] = vol1 / vol0 - 1.0;
  } else {
    j["volume_original"] = j["volume_deformed"] = j["volume_change"] = nullptr; // no volume with boundary
  }
  if (a.flags.count("--json")) {
    std::cout << j.dump(2) << "\n";
  } else {
    std::printf("  conformal  Q_mean %.6f, Q_max %.6f (1 is ideal)\n", qs.mean, qs.max);
    std::printf("  area       %.6g -> %.6g (%+.3f %%)\n", area0, area1, 100.0 * (area1 / area0 - 1.0));
    if (t0.closed())
      std::printf("  volume     %.6g -> %.6g (%+.3f %%)\n", j["volume_original"].get<double>(),
                  j["volume_deformed"].get<double>(), 100.0 * j["volume_change"].get<double>());
    else
      std::printf("  volume     (mesh has boundary: no enclosed volume)\n");
  }
  return kExitOk;
}

} // namespace spin::cli
