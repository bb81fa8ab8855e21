// spinpaint-cli project: the nearest spin transformation to an arbitrary deformation (Sec. 7.2)

#include "cli.h"

#include "spin/mesh/geometry.h"
#include "spin/solver/projection.h"

#include <cstdio>
#include <iostream>

namespace spin::cli {

// === project: the nearest spin transformation to an arbitrary deformation (Sec. 7.2)
int cmdProject(int argc, char** argv) {
  const Args a = parseArgs(argc, argv, 2, {"-o", "--blend", "--variant", "--tolerance", "--max-iterations"},
                           {"--json", "--overwrite-input"});
  if (!a.error.empty()) return usageError(a.error);
  if (a.positional.size() != 2) return usageError("project takes ORIGINAL.obj DEFORMED.obj");
  if (!a.has("-o")) return usageError("project needs -o OUT.obj");
  if (const std::string same = overwritesInput(a, a.get("-o"), a.positional); !same.empty())
    return refuseOverwrite(same);
  SpinOptions options; // standard: the paper preferred Eq. 6 here, but its pencil iteration can stall (docs/method.md)
  double blend = 0;
  if (a.has("--blend") && (!parseNumber(a.get("--blend"), blend) || blend < 0 || blend > 1))
    return usageError("--blend needs a number in [0, 1]");
  if (a.has("--variant") && !parseVariant(a.get("--variant"), options.variant))
    return usageError(unknownVariantMessage(a.get("--variant")));
  if (a.has("--tolerance") && (!parseNumber(a.get("--tolerance"), options.tolerance) || options.tolerance <= 0))
    return usageError("--tolerance needs a positive number");
  if (a.has("--max-iterations") && !parseInt(a.get("--max-iterations"), options.maxIterations))
    return usageError("--max-iterations needs a positive integer");
  Loaded original, deformed;
  Status s = loadInput(a.positional[0], original);
  if (!s.ok()) return fail(exitCodeFor(s), s.message);
  s = loadInput(a.positional[1], deformed);
  if (!s.ok()) return fail(exitCodeFor(s), s.message);
  if (original.mesh->nVertices() != deformed.mesh->nVertices() || original.mesh->F != deformed.mesh->F)
    return fail(kExitBadInput, a.positional[1] + ": does not have the same vertices and faces as " + a.positional[0]);
  const ProjectionResult p = projectDeformation(original.mesh, deformed.mesh->V, blend, options);
  if (!p.status.ok()) return fail(exitCodeFor(p.status), "projection failed: " + p.status.message);
  s = writeMesh(a.get("-o"), original.model, positionsInFileOrder(original.model, *original.mesh, p.positions));
  if (!s.ok()) return fail(exitCodeFor(s), s.message);
  const QuasiConformalStats target =
      quasiConformalStats(quasiConformalError(original.mesh->V, deformed.mesh->V, original.mesh->F),
                          faceAreas(original.mesh->V, original.mesh->F));
  json j = {{"command", "project"},
            {"output", a.get("-o")},
            {"blend", blend},
            {"variant", variantName(options.variant)},
            {"q_mean", p.qMean},
            {"q_max", p.qMax},
            {"q_mean_target", target.mean},
            {"distance", p.distance},
            {"eigenvalue", p.spin.eigenvalue},
            {"eigen_residual", p.spin.eigenResidual},
            {"iterations", p.spin.iterations},
            {"rho_min", p.rho.minCoeff()},
            {"rho_max", p.rho.maxCoeff()}};
  j.update(meshJson(*original.mesh));
  if (a.flags.count("--json"))
    std::cout << j.dump(2) << "\n";
  else
    std::printf("%s: Q_mean %.5f (the deformation itself %.5f), Q_max %.4f, rms distance to it %.4g of its radius\n",
                a.get("-o").c_str(), p.qMean, target.mean, p.qMax, p.distance);
  return kExitOk;
}

} // namespace spin::cli
