// spinpaint-cli flow: the conformal Willmore flow rho(t) = -t H (Sec. 7.3), one OBJ per step

#include "cli.h"
#include "spin/base/atomic_write.h"

#include "spin/solver/spin_solver.h"
#include "spin/solver/willmore.h"

#include <cstdio>
#include <iostream>

namespace spin::cli {

// === flow: the conformal Willmore flow rho(t) = -t H (Sec. 7.3), one OBJ per step
int cmdFlow(int argc, char** argv) {
  const Args a = parseArgs(argc, argv, 2, {"-o", "--steps", "--dt", "--boundary", "--tolerance"}, {"--json"});
  if (!a.error.empty()) return usageError(a.error);
  if (a.positional.size() != 1) return usageError("flow takes exactly one input mesh");
  if (!a.has("-o") || !a.has("--steps") || !a.has("--dt")) return usageError("flow needs --steps N --dt T -o PREFIX");
  int steps = 0;
  double dt = 0;
  if (!parseInt(a.get("--steps"), steps) || steps > 100000) return usageError("--steps needs a positive integer");
  if (!parseNumber(a.get("--dt"), dt) || dt <= 0) return usageError("--dt needs a positive number");
  std::vector<std::string> inputs = solveInputs(a);
  inputs.push_back(a.positional[0]);
  if (const std::string same = overwritesInputNumbered(a, a.get("-o"), 1, steps, inputs); !same.empty())
    return refuseOverwrite(same);
  SpinOptions options;
  double unusedScale = 5, unusedConst = 0;
  const std::string usage = parseSolveOptions(a, options, unusedScale, unusedConst);
  if (!usage.empty()) return usageError(usage);
  Loaded l;
  Status s = loadInput(a.positional[0], l);
  if (!s.ok()) return fail(exitCodeFor(s), s.message);
  SpinSolver solver(l.mesh);
  if (!solver.setupStatus().ok()) return fail(exitCodeFor(solver.setupStatus()), solver.setupStatus().message);
  s = loadBoundaryTangents(a, *l.mesh, solver, options);
  if (!s.ok()) return fail(exitCodeFor(s), s.message);
  const Eigen::VectorXd H = meanCurvaturePerFace(*l.mesh, l.mesh->V);
  json j = {{"command", "flow"}, {"steps", steps}, {"dt", dt}, {"willmore", {willmoreEnergy(*l.mesh, l.mesh->V)}}};
  json files = json::array(), qMean = json::array();
  OutputGroup written; // every step or none: a step that fails leaves the files as they were
  for (int k = 1; k <= steps; ++k) {
    const SpinResult r = solver.solve(-(k * dt) * H, options); // the disk's closed form, warm-started
    if (!r.status.ok()) return fail(exitCodeFor(r.status), "step " + std::to_string(k) + ": " + r.status.message);
    const std::vector<Eigen::Vector3d> positions = positionsInFileOrder(l.model, *l.mesh, r.positions);
    char name[32];
    std::snprintf(name, sizeof name, "_%03d.obj", k);
    const std::string file = a.get("-o") + name;
    s = writeObj(file, l.model, positions);
    if (!s.ok()) return fail(exitCodeFor(s), s.message + " (no step is written)");
    const double w = willmoreEnergy(*l.mesh, r.positions);
    j["willmore"].push_back(w);
    files.push_back(file);
    qMean.push_back(r.qMean);
    if (!a.flags.count("--json"))
      std::printf("%s: t = %.4g, Willmore energy %.6g, Q_mean %.5f\n", file.c_str(), k * dt, w, r.qMean);
  }
  s = written.commit();
  if (!s.ok()) return fail(exitCodeFor(s), s.message);
  j["files"] = files;
  j["q_mean"] = qMean;
  j.update(meshJson(*l.mesh));
  if (a.flags.count("--json")) std::cout << j.dump(2) << "\n";
  return kExitOk;
}

} // namespace spin::cli
