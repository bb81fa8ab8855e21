// spinpaint-cli spectrum: the Dirac operator's smallest eigenvalues (Sec. 6.2, Figure 8) and the Dirac spheres (Figure
// 9)

#include "cli.h"
#include "spin/base/atomic_write.h"

#include "spin/solver/dirac_spectrum.h"
#include "spin/solver/spin_solver.h"

#include <cstdio>
#include <iostream>

namespace spin::cli {

// === spectrum: the Dirac operator's smallest eigenvalues (Sec. 6.2, Figure 8) and the Dirac spheres (Figure 9)
int cmdSpectrum(int argc, char** argv) {
  const Args a = parseArgs(argc, argv, 2, {"--count", "--spheres"}, {"--json"});
  if (!a.error.empty()) return usageError(a.error);
  if (a.positional.size() != 1) return usageError("spectrum takes exactly one input mesh");
  int K = 20;
  if (a.has("--count") && !parseInt(a.get("--count"), K)) return usageError("--count needs a positive integer");
  if (a.has("--spheres"))
    if (const std::string same = overwritesInputNumbered(a, a.get("--spheres"), 1, K - 1, {a.positional[0]});
        !same.empty())
      return refuseOverwrite(same);
  Loaded l;
  Status s = loadInput(a.positional[0], l);
  if (!s.ok()) return fail(exitCodeFor(s), s.message);
  const DiracSpectrum spec = diracSpectrum(*l.mesh, K);
  if (!spec.status.ok()) return fail(exitCodeFor(spec.status), spec.status.message);
  json j = json::parse(spectrumJson(spec, *l.mesh, a.positional[0], K));
  if (a.has("--spheres")) {
    // Each eigenvector (its constant part removed) as a spin transformation of the input: the Dirac spheres.
    SpinSolver solver(l.mesh);
    if (!solver.setupStatus().ok()) return fail(exitCodeFor(solver.setupStatus()), solver.setupStatus().message);
    SpinOptions o;
    o.placement = Placement::Unit;
    std::vector<std::string> files;
    OutputGroup written; // every sphere or none: one that fails leaves the files as they were
    for (size_t k = 1; k < spec.vectors.size(); ++k) {
      Eigen::MatrixX4d lambda = spec.vectors[k];
      lambda.rowwise() -= lambda.colwise().mean();
      const SpinResult r = solver.reconstruct(lambda, o);
      if (!r.status.ok()) return fail(exitCodeFor(r.status), r.status.message);
      const std::vector<Eigen::Vector3d> positions = positionsInFileOrder(l.model, *l.mesh, r.positions);
      char name[32];
      std::snprintf(name, sizeof name, "_%03zu.obj", k);
      files.push_back(a.get("--spheres") + name);
      s = writeObj(files.back(), l.model, positions);
      if (!s.ok()) return fail(exitCodeFor(s), s.message + " (no sphere is written)");
    }
    s = written.commit();
    if (!s.ok()) return fail(exitCodeFor(s), s.message);
    j["spheres"] = files;
  }
  if (a.flags.count("--json")) {
    std::cout << j.dump(2) << "\n";
  } else {
    std::printf("%d quaternionic eigenvalues in %.2f s (%d solves), ascending by |gamma|:\n", K, spec.seconds,
                spec.solves);
    for (size_t k = 0; k < spec.eigenvalues.size(); ++k)
      std::printf("  %3zu  %+.6f  (residual %.1e)\n", k, spec.eigenvalues[k], spec.residuals[k]);
  }
  return kExitOk;
}

} // namespace spin::cli
