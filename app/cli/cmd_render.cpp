// spinpaint-cli render: a picture without a display (OSMesa)

#include "cli.h"

#include "render_command.h"
#include "spin/solver/spin_solver.h"

#include <cstdio>
#include <iostream>

namespace spin::cli {

// === render: a picture without a display (OSMesa)
int cmdRender(int argc, char** argv) {
  std::set<std::string> valueOptions = kSolveOptions;
  valueOptions.insert({"-o", "--view", "--surface", "--size", "--azimuth", "--elevation", "--uv-scale"});
  const Args a =
      parseArgs(argc, argv, 2, valueOptions, {"--deformed-with", "--wireframe", "--ortho", "--transparent", "--clamp"});
  if (!a.error.empty()) return usageError(a.error);
  if (a.positional.size() != 1) return usageError("render takes exactly one input mesh");
  if (!a.has("-o")) return usageError("render needs -o OUT.png");
  std::vector<std::string> inputs = solveInputs(a);
  inputs.push_back(a.positional[0]);
  if (const std::string same = overwritesInput(a, a.get("-o"), inputs); !same.empty()) return refuseOverwrite(same);
  const int nSources = a.has("--rho-image") + a.has("--rho-file") + a.has("--rho-const");
  if (nSources > 1) return usageError("give at most one of --rho-image, --rho-file, --rho-const");
  if (a.flags.count("--deformed-with") && nSources == 0) return usageError("--deformed-with needs a rho source");
  SpinOptions options;
  double scale = 5.0, rhoConst = 0.0;
  const std::string usage = parseSolveOptions(a, options, scale, rhoConst);
  if (!usage.empty()) return usageError(usage);

  cli::RenderRequest req;
  if (a.has("--view") && !render::parseView(a.get("--view"), req.options.view))
    return usageError("unknown view '" + a.get("--view") + "' (texture, checker, grid, rho, qc, shaded, flat)");
  if (a.has("--size") && std::sscanf(a.get("--size").c_str(), "%dx%d", &req.width, &req.height) != 2)
    return usageError("--size needs WIDTHxHEIGHT");
  if (req.width <= 0 || req.height <= 0 || req.width > 16384 || req.height > 16384)
    return usageError("--size must be between 1x1 and 16384x16384");
  double az = req.azimuth, el = req.elevation, uvScale = req.options.uvScale;
  if (a.has("--azimuth") && !parseNumber(a.get("--azimuth"), az)) return usageError("--azimuth needs degrees");
  if (a.has("--elevation") && !parseNumber(a.get("--elevation"), el)) return usageError("--elevation needs degrees");
  if (a.has("--uv-scale") && (!parseNumber(a.get("--uv-scale"), uvScale) || uvScale <= 0))
    return usageError("--uv-scale needs a positive number");
  const std::string surface = a.get("--surface", nSources ? "deformed" : "original");
  if (surface != "original" && surface != "deformed" && surface != "both")
    return usageError("--surface is original, deformed or both");
  if (surface != "original" && nSources == 0) return usageError("--surface " + surface + " needs a rho source");
  req.azimuth = static_cast<float>(az);
  req.elevation = static_cast<float>(el);
  req.options.uvScale = static_cast<float>(uvScale);
  req.options.wireframe = a.flags.count("--wireframe") > 0;
  req.options.transparentBackground = a.flags.count("--transparent") > 0;
  req.options.textureRepeat = a.flags.count("--clamp") == 0;
  req.orthographic = a.flags.count("--ortho") > 0;
  req.sideBySide = surface == "both";
  req.options.surface = surface == "original" ? render::Surface::Original : render::Surface::Deformed;

  Loaded l;
  Status s = loadInput(a.positional[0], l);
  if (!s.ok()) return fail(exitCodeFor(s), s.message);
  req.mesh = l.mesh.get();
  req.materials = render::materialsOf(l.model);
  req.faceMaterial = render::faceMaterialsOf(l.model, *l.mesh);
  SpinResult result;
  if (nSources) {
    s = loadRho(a, scale, rhoConst, l);
    if (!s.ok()) return fail(exitCodeFor(s), s.message);
    req.rho = l.rho;
    SpinSolver solver(l.mesh);
    if (!solver.setupStatus().ok()) return fail(exitCodeFor(solver.setupStatus()), solver.setupStatus().message);
    s = loadBoundaryTangents(a, *l.mesh, solver, options);
    if (!s.ok()) return fail(exitCodeFor(s), s.message);
    result = solver.solve(l.rho, options);
    if (!result.status.ok()) return fail(exitCodeFor(result.status), "solve failed: " + result.status.message);
    req.deformed = &result.positions;
    req.quality = result.qcPerFace;
  }
  std::string warning;
  s = cli::renderToPng(req, a.get("-o"), &warning);
  if (!warning.empty()) std::cerr << "spinpaint-cli: warning: " << warning << "\n";
  if (!s.ok()) return fail(s.code == StatusCode::IoError ? kExitWriteFailed : kExitSolveFailed, s.message);
  if (nSources)
    std::printf("%s: %s view of %s, rho in [%.4g, %.4g], Q_mean %.5f, Q_max %.5f\n", a.get("-o").c_str(),
                render::viewName(req.options.view),
                surface == "both" ? "the original and the deformed surface" : ("the " + surface + " surface").c_str(),
                l.rho.minCoeff(), l.rho.maxCoeff(), result.qMean, result.qMax);
  else
    std::printf("%s: %s view of the original surface\n", a.get("-o").c_str(), render::viewName(req.options.view));
  return kExitOk;
}

} // namespace spin::cli
