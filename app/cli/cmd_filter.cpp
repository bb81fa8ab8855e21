// spinpaint-cli filter: rho filtered over the surface (Sec. 7.1, Figure 13), and conformal bumps (Figure 20)

#include "cli.h"

#include "spin/io/rho_source.h"
#include "spin/solver/rho_filters.h"

#include <cmath>
#include <cstdio>
#include <iostream>

namespace spin::cli {

namespace {
std::string shortNumber(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%.4g", x);
  return text;
}
} // namespace

// === filter: rho over the surface (Sec. 7.1, Figure 13)
int cmdFilter(int argc, char** argv) {
  const Args a = parseArgs(argc, argv, 2,
                           {"-o", "--rho-image", "--scale", "--rho-file", "--lowpass", "--highpass", "--unsharp",
                            "--clamp", "--gain", "--displacement-image", "--amplitude"},
                           {"--invert", "--json", "--overwrite-input"});
  if (!a.error.empty()) return usageError(a.error);
  if (a.positional.size() != 1) return usageError("filter takes exactly one input mesh");
  if (!a.has("-o")) return usageError("filter needs -o RHO.txt");
  if (const std::string same = overwritesInput(
          a, a.get("-o"), {a.positional[0], a.get("--rho-file"), a.get("--rho-image"), a.get("--displacement-image")});
      !same.empty())
    return refuseOverwrite(same);
  if (a.has("--rho-image") + a.has("--rho-file") + a.has("--displacement-image") != 1)
    return usageError("give exactly one of --rho-image, --rho-file, --displacement-image");
  if (a.has("--lowpass") + a.has("--highpass") + a.has("--unsharp") > 1)
    return usageError("give at most one of --lowpass, --highpass, --unsharp");
  double scale = 5.0, t = 0, amount = 0, lo = -HUGE_VAL, hi = HUGE_VAL, gain = 1.0;
  if (a.has("--scale") && !parseNumber(a.get("--scale"), scale)) return usageError("--scale needs a number");
  const std::string timeArg = a.has("--lowpass") ? a.get("--lowpass") : a.get("--highpass");
  if ((a.has("--lowpass") || a.has("--highpass")) && (!parseNumber(timeArg, t) || t < 0))
    return usageError("--lowpass/--highpass need a time >= 0");
  if (a.has("--unsharp") && (std::sscanf(a.get("--unsharp").c_str(), "%lf,%lf", &amount, &t) != 2 || t < 0 ||
                             !std::isfinite(amount) || !std::isfinite(t)))
    return usageError("--unsharp needs AMOUNT,TIME");
  if (a.has("--clamp") && (std::sscanf(a.get("--clamp").c_str(), "%lf,%lf", &lo, &hi) != 2 || !(lo <= hi)))
    return usageError("--clamp needs MIN,MAX with MIN <= MAX");
  if (a.has("--gain") && !parseNumber(a.get("--gain"), gain)) return usageError("--gain needs a number");
  Loaded l;
  Status s = loadInput(a.positional[0], l);
  if (!s.ok()) return fail(exitCodeFor(s), s.message);
  if (a.has("--displacement-image")) {
    // Conformal bumps (Figure 20): g = amplitude * gray through the UVs (corner samples averaged per vertex).
    double amplitude = 0.1;
    if (a.has("--amplitude") && !parseNumber(a.get("--amplitude"), amplitude))
      return usageError("--amplitude needs a number");
    if (!l.mesh->hasUV) return fail(kExitBadInput, "the mesh has no texture coordinates for --displacement-image");
    GrayImage image;
    s = loadGrayImage(a.get("--displacement-image"), image);
    if (!s.ok()) return fail(exitCodeFor(s), s.message);
    l.rho = rhoFromDisplacement(*l.mesh, displacementFromImage(*l.mesh, image, amplitude));
  } else {
    s = loadRho(a, scale, 0.0, l);
    if (!s.ok()) return fail(exitCodeFor(s), s.message);
  }
  const Eigen::VectorXd& rho = l.rho;
  Eigen::VectorXd out = rho;
  RhoFilter filter(*l.mesh);
  if (a.has("--lowpass")) s = filter.lowPass(rho, t, out);
  if (a.has("--highpass")) s = filter.highPass(rho, t, out);
  if (a.has("--unsharp")) s = filter.unsharpMask(rho, amount, t, out);
  if (!s.ok()) return fail(exitCodeFor(s), s.message);
  // A result that is not finite is never written: the first step whose values overflowed is named.
  const auto overflowed = [&](const std::string& what) {
    return fail(kExitSolveFailed, what + " gives values that are not finite (rho of the input in [" +
                                      shortNumber(rho.minCoeff()) + ", " + shortNumber(rho.maxCoeff()) +
                                      "]): nothing is written");
  };
  const char* filterName = a.has("--lowpass")    ? "--lowpass"
                           : a.has("--highpass") ? "--highpass"
                           : a.has("--unsharp")  ? "--unsharp"
                                                 : nullptr;
  if (filterName && !out.allFinite()) return overflowed(std::string("the filter ") + filterName);
  out *= a.flags.count("--invert") ? -gain : gain;
  if (!out.allFinite()) return overflowed("--gain " + shortNumber(gain) + (filterName ? " after the filter" : ""));
  out = out.cwiseMax(lo).cwiseMin(hi);
  json j = {{"command", "filter"},
            {"output", a.get("-o")},
            {"faces", l.mesh->nFaces()},
            {"mean_before", areaWeightedMean(*l.mesh, rho)},
            {"mean_after", areaWeightedMean(*l.mesh, out)},
            {"dirichlet_before", dirichletEnergy(*l.mesh, rho)},
            {"dirichlet_after", dirichletEnergy(*l.mesh, out)},
            {"rho_min", out.minCoeff()},
            {"rho_max", out.maxCoeff()}};
  for (const char* key : {"mean_before", "mean_after", "dirichlet_before", "dirichlet_after"})
    if (!std::isfinite(j[key].get<double>()))
      return fail(kExitSolveFailed, std::string("the ") + (key[0] == 'm' ? "mean" : "Dirichlet energy") + " of rho " +
                                        (std::string(key).find("before") != std::string::npos ? "before" : "after") +
                                        " the filter overflows (rho in [" + shortNumber(out.minCoeff()) + ", " +
                                        shortNumber(out.maxCoeff()) + "]): nothing is written");
  s = writeRhoFile(a.get("-o"), out);
  if (!s.ok()) return fail(exitCodeFor(s), s.message);
  if (a.flags.count("--json"))
    std::cout << j.dump(2) << "\n";
  else
    std::printf("%s: %d faces, mean %.6g -> %.6g, Dirichlet energy %.6g -> %.6g, rho in [%.4g, %.4g]\n",
                a.get("-o").c_str(), l.mesh->nFaces(), j["mean_before"].get<double>(), j["mean_after"].get<double>(),
                j["dirichlet_before"].get<double>(), j["dirichlet_after"].get<double>(), out.minCoeff(),
                out.maxCoeff());
  return kExitOk;
}

} // namespace spin::cli
