// spinpaint-cli: headless spin transformations (Crane, Pinkall, Schröder 2011) of OBJ meshes.
// Exit codes: 0 ok, 2 usage, 3 bad input, 4 solve failed, 5 output could not be written.

#include "spin/atomic_write.h"
#include "spin/dirac_spectrum.h"
#include "spin/geometry.h"
#include "spin/obj_io.h"
#include "spin/primitives.h"
#include "spin/projection.h"
#include "spin/rho_filters.h"
#include "spin/rho_source.h"
#include "spin/spin_solver.h"
#include "spin/tri_mesh.h"
#include "spin/willmore.h"

#include <nlohmann/json.hpp>

#ifdef SPIN_HAVE_RENDER
#include "render_command.h"
#endif

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace {

using nlohmann::json;
using namespace spin;

constexpr int kExitOk = 0, kExitUsage = 2, kExitBadInput = 3, kExitSolveFailed = 4, kExitWriteFailed = 5;

const char* kUsage = R"(usage:
  spinpaint-cli apply IN.obj -o OUT.obj (--rho-image IMG [--scale S] | --rho-file F | --rho-const C)
                [--variant standard|generalized|spinxform] [--place original|unit] [--tolerance T]
                [--max-iterations N] [--boundary free|keep|rotate:DEGREES|file:PATH]
                [--boundary-edges exact|soft] [--json]
  spinpaint-cli render IN.obj -o OUT.png [--deformed-with] [the apply options: --rho-image IMG | --rho-file F |
                --rho-const C, --scale, --variant, --place, --tolerance] [--view texture|checker|grid|rho|qc|shaded|flat]
                [--surface original|deformed|both] [--wireframe] [--size WxH] [--azimuth A] [--elevation E]
                [--ortho] [--uv-scale S] [--clamp] [--transparent]
  spinpaint-cli filter IN.obj (--rho-image IMG [--scale S] | --rho-file F | --displacement-image IMG [--amplitude A])
                -o RHO.txt
                [--lowpass T | --highpass T | --unsharp AMOUNT,T] [--clamp MIN,MAX] [--gain G] [--invert] [--json]
  spinpaint-cli spectrum IN.obj [--count K] [--spheres PREFIX] [--json]
  spinpaint-cli project ORIGINAL.obj DEFORMED.obj -o OUT.obj [--blend T] [--variant V] [--json]
  spinpaint-cli flow IN.obj --steps N --dt T -o PREFIX [--boundary B] [--json]
  spinpaint-cli validate -o FOLDER [--json]   (Figure 8 and Figure 12 as CSV, PNG plots with gnuplot)
  spinpaint-cli stats ORIGINAL.obj DEFORMED.obj [--json]
  spinpaint-cli info IN.obj [--json]
  spinpaint-cli generate uv-sphere|icosphere|cube-sphere [--resolution N] -o OUT.obj
  spinpaint-cli generate bumps-image [--resolution PIXELS] -o OUT.png
  spinpaint-cli generate demo [--resolution N] -o FOLDER   (demo.obj, demo.mtl, demo_texture.png, demo_rho.png)
  spinpaint-cli --help

exit codes: 0 ok, 2 usage, 3 bad input, 4 solve failed, 5 output could not be written
)";

double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// === Arguments: positionals, --key value options and --flags, checked against what a command accepts.
struct Args {
  std::vector<std::string> positional;
  std::map<std::string, std::string> options;
  std::set<std::string> flags;
  std::string error;

  bool has(const std::string& k) const { return options.count(k) > 0; }
  std::string get(const std::string& k, const std::string& fallback = "") const {
    auto it = options.find(k);
    return it == options.end() ? fallback : it->second;
  }
};

Args parseArgs(int argc, char** argv, int first, const std::set<std::string>& valueOptions,
               const std::set<std::string>& flagOptions) {
  Args a;
  for (int i = first; i < argc; ++i) {
    const std::string s = argv[i];
    if (s.size() > 1 && s[0] == '-' && !(s.size() > 1 && (std::isdigit(s[1]) || s[1] == '.'))) {
      if (valueOptions.count(s)) {
        if (i + 1 >= argc) return a.error = s + " needs a value", a;
        if (a.options.count(s)) return a.error = s + " given twice", a;
        a.options[s] = argv[++i];
      } else if (flagOptions.count(s)) {
        a.flags.insert(s);
      } else {
        return a.error = "unknown option " + s, a;
      }
    } else {
      a.positional.push_back(s);
    }
  }
  return a;
}

bool parseNumber(const std::string& s, double& out) {
  char* end = nullptr;
  out = std::strtod(s.c_str(), &end);
  return !s.empty() && end && *end == '\0' && std::isfinite(out);
}
bool parseInt(const std::string& s, int& out) {
  char* end = nullptr;
  const long v = std::strtol(s.c_str(), &end, 10);
  out = static_cast<int>(v);
  return !s.empty() && end && *end == '\0' && v > 0 && v < (1 << 30);
}

int usageError(const std::string& message) {
  std::cerr << "spinpaint-cli: " << message << "\n" << kUsage;
  return kExitUsage;
}
int fail(int code, const std::string& message) {
  std::cerr << "spinpaint-cli: " << message << "\n";
  return code;
}
int exitCodeFor(const Status& s) {
  switch (s.code) {
  case StatusCode::Ok:
    return kExitOk;
  case StatusCode::InvalidInput:
    return kExitBadInput;
  case StatusCode::IoError:
    return kExitWriteFailed;
  default:
    return kExitSolveFailed;
  }
}

json meshJson(const TriMesh& m) {
  return {{"vertices", m.nVertices()},
          {"faces", m.nFaces()},
          {"edges", m.nEdges()},
          {"boundary_loops", m.nBoundaryLoops()},
          {"genus", m.genus},
          {"components", m.nComponents},
          {"euler_characteristic", m.eulerCharacteristic},
          {"has_uv", m.hasUV}};
}

void printWarnings(const ObjModel& model) {
  for (const std::string& w : model.warnings) std::cerr << "spinpaint-cli: warning: " << w << "\n";
}

// === Shared by apply and render: the solve options, loading and rho.
const std::set<std::string> kSolveOptions = {"--rho-image", "--scale",         "--rho-file",  "--rho-const",
                                             "--variant",   "--place",         "--tolerance", "--max-iterations",
                                             "--boundary",  "--boundary-edges"};

// Parses the solve options; returns a usage message or "".
std::string parseSolveOptions(const Args& a, SpinOptions& options, double& scale, double& rhoConst) {
  if (a.has("--scale") && !a.has("--rho-image")) return "--scale applies to --rho-image only";
  if (a.has("--variant") && !parseVariant(a.get("--variant"), options.variant))
    return "unknown variant '" + a.get("--variant") + "' (standard, generalized, spinxform)";
  if (a.has("--place") && !parsePlacement(a.get("--place"), options.placement))
    return "unknown placement '" + a.get("--place") + "' (original, unit)";
  if (a.has("--tolerance") && (!parseNumber(a.get("--tolerance"), options.tolerance) || options.tolerance <= 0))
    return "--tolerance needs a positive number";
  if (a.has("--max-iterations") && !parseInt(a.get("--max-iterations"), options.maxIterations))
    return "--max-iterations needs a positive integer";
  if (a.has("--scale") && !parseNumber(a.get("--scale"), scale)) return "--scale needs a number";
  if (a.has("--rho-const") && !parseNumber(a.get("--rho-const"), rhoConst)) return "--rho-const needs a finite number";
  if (a.has("--boundary")) {
    const std::string b = a.get("--boundary");
    if (b == "free") {
      options.boundary = BoundaryCondition::Free;
    } else if (b == "keep") {
      options.boundary = BoundaryCondition::Keep;
    } else if (b.rfind("rotate:", 0) == 0 && parseNumber(b.substr(7), options.rotateDegrees)) {
      options.boundary = BoundaryCondition::Rotate;
    } else if (b.rfind("file:", 0) == 0 && b.size() > 5) {
      options.boundary = BoundaryCondition::Given; // the file is read once the mesh is loaded
    } else {
      return "--boundary is free, keep, rotate:DEGREES or file:PATH";
    }
  }
  if (a.has("--boundary-edges")) {
    const std::string e = a.get("--boundary-edges");
    if (e != "exact" && e != "soft") return "--boundary-edges is exact or soft";
    options.exactBoundaryEdges = e == "exact";
  }
  return "";
}

// Target tangents from `vertex tx ty tz` lines (vertex numbered as in the OBJ file, 1-based); boundary vertices
// without a line keep their tangent. Non-unit tangents are normalised; zero or non-finite ones are errors.
Status loadTangents(const std::string& path, const TriMesh& mesh, const Eigen::MatrixX3d& current,
                    std::vector<Eigen::Vector3d>& out) {
  std::ifstream in(path);
  if (!in) return Status::invalid(path + ": cannot open the tangent file");
  out.assign(mesh.nVertices(), Eigen::Vector3d::Zero());
  for (int v = 0; v < mesh.nVertices(); ++v) out[v] = current.row(v).transpose();
  std::string line;
  for (int lineNo = 1; std::getline(in, line); ++lineNo) {
    const size_t first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    long vertex = 0;
    double t[3];
    char extra = 0;
    if (std::sscanf(line.c_str(), "%ld %lf %lf %lf %c", &vertex, &t[0], &t[1], &t[2], &extra) != 4)
      return Status::invalid(path + ":" + std::to_string(lineNo) + ": expected 'vertex tx ty tz'");
    const std::string where = path + ":" + std::to_string(lineNo) + ": ";
    if (vertex < 1 || vertex > static_cast<long>(mesh.objToVertex.size()) || mesh.objToVertex[vertex - 1] < 0)
      return Status::invalid(where + "vertex " + std::to_string(vertex) + " is not a vertex of the mesh");
    const int v = mesh.objToVertex[vertex - 1];
    if (!mesh.isBoundaryVertex[v])
      return Status::invalid(where + "vertex " + std::to_string(vertex) + " is not on the boundary");
    const Eigen::Vector3d tangent(t[0], t[1], t[2]);
    if (!tangent.allFinite() || tangent.norm() < 1e-12)
      return Status::invalid(where + "the tangent of vertex " + std::to_string(vertex) + " is zero or not finite");
    out[v] = tangent.normalized();
  }
  return Status::success();
}

struct Loaded {
  ObjModel model;
  std::shared_ptr<TriMesh> mesh = std::make_shared<TriMesh>();
  Eigen::VectorXd rho;
  double tRead = 0, tBuild = 0, tRho = 0;
};

Status loadInput(const std::string& input, Loaded& l) {
  double t0 = now();
  Status s = readObj(input, l.model);
  l.tRead = now() - t0;
  if (!s.ok()) return s;
  printWarnings(l.model);
  t0 = now();
  s = buildTriMesh(l.model, *l.mesh);
  l.tBuild = now() - t0;
  return s;
}

Status loadRho(const Args& a, double scale, double rhoConst, Loaded& l) {
  const double t0 = now();
  Status s;
  if (a.has("--rho-image")) {
    GrayImage image;
    s = loadGrayImage(a.get("--rho-image"), image);
    if (s.ok()) s = rhoFromImage(*l.mesh, image, scale, l.rho);
  } else if (a.has("--rho-file")) {
    s = rhoFromFile(a.get("--rho-file"), l.mesh->nFaces(), l.rho);
  } else {
    l.rho = Eigen::VectorXd::Constant(l.mesh->nFaces(), rhoConst);
  }
  l.tRho = now() - t0;
  return s;
}

// === apply
int cmdApply(int argc, char** argv) {
  std::set<std::string> valueOptions = kSolveOptions;
  valueOptions.insert("-o");
  const Args a = parseArgs(argc, argv, 2, valueOptions, {"--json"});
  if (!a.error.empty()) return usageError(a.error);
  if (a.positional.size() != 1) return usageError("apply takes exactly one input mesh");
  if (!a.has("-o")) return usageError("apply needs -o OUT.obj");
  const int nSources = a.has("--rho-image") + a.has("--rho-file") + a.has("--rho-const");
  if (nSources != 1) return usageError("give exactly one of --rho-image, --rho-file, --rho-const");
  SpinOptions options;
  double scale = 5.0, rhoConst = 0.0;
  const std::string usage = parseSolveOptions(a, options, scale, rhoConst);
  if (!usage.empty()) return usageError(usage);
  const bool asJson = a.flags.count("--json") > 0;
  const std::string input = a.positional[0], output = a.get("-o");

  Loaded l;
  Status s = loadInput(input, l);
  if (!s.ok()) return fail(exitCodeFor(s), s.message);
  s = loadRho(a, scale, rhoConst, l);
  if (!s.ok()) return fail(exitCodeFor(s), s.message);
  ObjModel& model = l.model;
  const std::shared_ptr<TriMesh>& mesh = l.mesh;
  const Eigen::VectorXd& rho = l.rho;
  const double tRead = l.tRead, tBuild = l.tBuild, tRho = l.tRho;
  double t0 = 0;

  if (!mesh->closed() && options.boundary == BoundaryCondition::Free)
    std::cerr << "spinpaint-cli: warning: the mesh has " << mesh->nBoundaryLoops()
              << " boundary loop(s); with the free (natural) boundary the smallest eigenvalue is not isolated, so "
                 "the result may not be conformal near the boundary: try --boundary keep (README, \"Boundaries\")\n";

  // Solve
  SpinSolver solver(mesh);
  if (!solver.setupStatus().ok()) return fail(exitCodeFor(solver.setupStatus()), solver.setupStatus().message);
  if (options.boundary == BoundaryCondition::Given) {
    s = loadTangents(a.get("--boundary").substr(5), *mesh, solver.boundaryTangents(), options.targetTangents);
    if (!s.ok()) return fail(exitCodeFor(s), s.message);
  }
  const SpinResult r = solver.solve(rho, options);
  if (!r.status.ok()) return fail(exitCodeFor(r.status), "solve failed: " + r.status.message);

  // Write: the result in the file's vertex order; unused `v` keep their position.
  t0 = now();
  std::vector<Eigen::Vector3d> positions = model.positions;
  for (int v = 0; v < mesh->nVertices(); ++v) positions[mesh->vertexToObj[v]] = r.positions.row(v).transpose();
  s = writeObj(output, model, positions);
  const double tWrite = now() - t0;
  if (!s.ok()) return fail(exitCodeFor(s), s.message);

  const SetupTimes& st = solver.setupTimes();
  json j = {{"command", "apply"},
            {"input", input},
            {"output", output},
            {"variant", variantName(options.variant)},
            {"placement", placementName(options.placement)},
            {"boundary", a.get("--boundary", "free")},
            {"tolerance", options.tolerance},
            {"eigenvalue", r.eigenvalue},
            {"eigen_residual", r.eigenResidual},
            {"residual_floor", r.residualFloor},
            {"iterations", r.iterations},
            {"converged", r.converged},
            {"shift", r.shift},
            {"poisson_residual", r.poissonResidual},
            {"integrability_residual", r.integrabilityResidual},
            {"q_mean", r.qMean},
            {"q_max", r.qMax},
            {"rho_min", rho.minCoeff()},
            {"rho_max", rho.maxCoeff()}};
  j.update(meshJson(*mesh));
  const double load = tRead + tBuild + tRho;
  j["seconds"] = {
      {"load", {{"total", load}, {"read", tRead}, {"build", tBuild}, {"rho", tRho}}},
      {"setup",
       {{"total", st.total()}, {"pattern", st.pattern}, {"analysis", st.analysis}, {"laplacian", st.laplacian}}},
      {"update",
       {{"total", r.times.total()},
        {"assembly", r.times.assembly},
        {"factorization", r.times.factorization},
        {"iterations", r.times.iterations},
        {"poisson", r.times.poisson},
        {"quality", r.times.quality}}},
      {"write", {{"total", tWrite}}},
      {"total", load + st.total() + r.times.total() + tWrite}};
  if (asJson) {
    std::cout << j.dump(2) << "\n";
  } else {
    std::printf("%s -> %s\n", input.c_str(), output.c_str());
    std::printf("  mesh        %d vertices, %d faces, %d boundary loops, genus %d%s\n", mesh->nVertices(),
                mesh->nFaces(), mesh->nBoundaryLoops(), mesh->genus, mesh->hasUV ? ", texture coordinates" : "");
    std::printf("  rho         [%.4g, %.4g]\n", rho.minCoeff(), rho.maxCoeff());
    std::printf("  eigen       %s: gamma = %.10g, residual %.3g after %d solves%s\n", variantName(options.variant),
                r.eigenvalue, r.eigenResidual, r.iterations, r.converged ? " (converged)" : "");
    std::printf("  poisson     residual %.3g, integrability residual %.3g\n", r.poissonResidual,
                r.integrabilityResidual);
    std::printf("  conformal   Q_mean %.6f, Q_max %.6f (1 is ideal)\n", r.qMean, r.qMax);
    std::printf("  seconds     load %.3f, setup %.3f (pattern %.3f, analysis %.3f, laplacian %.3f),\n", load,
                st.total(), st.pattern, st.analysis, st.laplacian);
    std::printf("              update %.3f (assembly %.3f, factorization %.3f, iterations %.3f, poisson %.3f), "
                "write %.3f\n",
                r.times.total(), r.times.assembly, r.times.factorization, r.times.iterations, r.times.poisson, tWrite);
  }
  return kExitOk;
}

#ifdef SPIN_HAVE_RENDER
// === render: a picture without a display (OSMesa)
int cmdRender(int argc, char** argv) {
  std::set<std::string> valueOptions = kSolveOptions;
  valueOptions.insert({"-o", "--view", "--surface", "--size", "--azimuth", "--elevation", "--uv-scale"});
  const Args a =
      parseArgs(argc, argv, 2, valueOptions, {"--deformed-with", "--wireframe", "--ortho", "--transparent", "--clamp"});
  if (!a.error.empty()) return usageError(a.error);
  if (a.positional.size() != 1) return usageError("render takes exactly one input mesh");
  if (!a.has("-o")) return usageError("render needs -o OUT.png");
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
  for (const std::string& t : l.model.diffuseTextures)
    if (!t.empty()) {
      req.texturePath = t;
      break;
    }
  SpinResult result;
  if (nSources) {
    s = loadRho(a, scale, rhoConst, l);
    if (!s.ok()) return fail(exitCodeFor(s), s.message);
    req.rho = l.rho;
    SpinSolver solver(l.mesh);
    if (!solver.setupStatus().ok()) return fail(exitCodeFor(solver.setupStatus()), solver.setupStatus().message);
    if (options.boundary == BoundaryCondition::Given) {
      s = loadTangents(a.get("--boundary").substr(5), *l.mesh, solver.boundaryTangents(), options.targetTangents);
      if (!s.ok()) return fail(exitCodeFor(s), s.message);
    }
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
    std::printf("%s: %s view of the %s surface, rho in [%.4g, %.4g], Q_mean %.5f, Q_max %.5f\n", a.get("-o").c_str(),
                render::viewName(req.options.view), surface.c_str(), l.rho.minCoeff(), l.rho.maxCoeff(), result.qMean,
                result.qMax);
  else
    std::printf("%s: %s view of the original surface\n", a.get("-o").c_str(), render::viewName(req.options.view));
  return kExitOk;
}
#endif

// === filter: rho over the surface (Sec. 7.1, Figure 13)
int cmdFilter(int argc, char** argv) {
  const Args a = parseArgs(argc, argv, 2,
                           {"-o", "--rho-image", "--scale", "--rho-file", "--lowpass", "--highpass", "--unsharp",
                            "--clamp", "--gain", "--displacement-image", "--amplitude"},
                           {"--invert", "--json"});
  if (!a.error.empty()) return usageError(a.error);
  if (a.positional.size() != 1) return usageError("filter takes exactly one input mesh");
  if (!a.has("-o")) return usageError("filter needs -o RHO.txt");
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
    Eigen::VectorXd g = Eigen::VectorXd::Zero(l.mesh->nVertices()), count = g;
    for (int f = 0; f < l.mesh->nFaces(); ++f)
      for (int c = 0; c < 3; ++c) {
        const int v = l.mesh->F(f, c);
        g[v] += image.sampleBilinear(l.mesh->cornerUV(f, 2 * c) * image.width,
                                     l.mesh->cornerUV(f, 2 * c + 1) * image.height);
        count[v] += 1;
      }
    l.rho = rhoFromDisplacement(*l.mesh, amplitude * g.cwiseQuotient(count));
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
  out *= a.flags.count("--invert") ? -gain : gain;
  out = out.cwiseMax(lo).cwiseMin(hi);
  s = writeRhoFile(a.get("-o"), out);
  if (!s.ok()) return fail(exitCodeFor(s), s.message);
  json j = {{"command", "filter"},
            {"output", a.get("-o")},
            {"faces", l.mesh->nFaces()},
            {"mean_before", areaWeightedMean(*l.mesh, rho)},
            {"mean_after", areaWeightedMean(*l.mesh, out)},
            {"dirichlet_before", dirichletEnergy(*l.mesh, rho)},
            {"dirichlet_after", dirichletEnergy(*l.mesh, out)},
            {"rho_min", out.minCoeff()},
            {"rho_max", out.maxCoeff()}};
  if (a.flags.count("--json"))
    std::cout << j.dump(2) << "\n";
  else
    std::printf("%s: %d faces, mean %.6g -> %.6g, Dirichlet energy %.6g -> %.6g, rho in [%.4g, %.4g]\n",
                a.get("-o").c_str(), l.mesh->nFaces(), j["mean_before"].get<double>(), j["mean_after"].get<double>(),
                j["dirichlet_before"].get<double>(), j["dirichlet_after"].get<double>(), out.minCoeff(),
                out.maxCoeff());
  return kExitOk;
}

// === spectrum: the Dirac operator's smallest eigenvalues (Sec. 6.2, Figure 8) and the Dirac spheres (Figure 9)
int cmdSpectrum(int argc, char** argv) {
  const Args a = parseArgs(argc, argv, 2, {"--count", "--spheres"}, {"--json"});
  if (!a.error.empty()) return usageError(a.error);
  if (a.positional.size() != 1) return usageError("spectrum takes exactly one input mesh");
  int K = 20;
  if (a.has("--count") && !parseInt(a.get("--count"), K)) return usageError("--count needs a positive integer");
  Loaded l;
  Status s = loadInput(a.positional[0], l);
  if (!s.ok()) return fail(exitCodeFor(s), s.message);
  const DiracSpectrum spec = diracSpectrum(*l.mesh, K);
  if (!spec.status.ok()) return fail(exitCodeFor(spec.status), spec.status.message);
  std::vector<double> real;
  for (double g : spec.eigenvalues) real.insert(real.end(), 4, g); // lambda q for every quaternion q
  json j = {{"command", "spectrum"}, {"input", a.positional[0]},         {"count", K},
            {"eigenvalues", real},   {"quaternionic", spec.eigenvalues}, {"residuals", spec.residuals},
            {"solves", spec.solves}, {"seconds", spec.seconds}};
  j.update(meshJson(*l.mesh));
  if (a.has("--spheres")) {
    // Each eigenvector (its constant part removed) as a spin transformation of the input: the Dirac spheres.
    SpinSolver solver(l.mesh);
    if (!solver.setupStatus().ok()) return fail(exitCodeFor(solver.setupStatus()), solver.setupStatus().message);
    SpinOptions o;
    o.placement = Placement::Unit;
    std::vector<std::string> files;
    for (size_t k = 1; k < spec.vectors.size(); ++k) {
      Eigen::MatrixX4d lambda = spec.vectors[k];
      lambda.rowwise() -= lambda.colwise().mean();
      const SpinResult r = solver.reconstruct(lambda, o);
      if (!r.status.ok()) return fail(exitCodeFor(r.status), r.status.message);
      std::vector<Eigen::Vector3d> positions = l.model.positions;
      for (int v = 0; v < l.mesh->nVertices(); ++v) positions[l.mesh->vertexToObj[v]] = r.positions.row(v).transpose();
      char name[32];
      std::snprintf(name, sizeof name, "_%03zu.obj", k);
      files.push_back(a.get("--spheres") + name);
      s = writeObj(files.back(), l.model, positions);
      if (!s.ok()) return fail(exitCodeFor(s), s.message);
    }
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

// === project: the nearest spin transformation to an arbitrary deformation (Sec. 7.2)
int cmdProject(int argc, char** argv) {
  const Args a =
      parseArgs(argc, argv, 2, {"-o", "--blend", "--variant", "--tolerance", "--max-iterations"}, {"--json"});
  if (!a.error.empty()) return usageError(a.error);
  if (a.positional.size() != 2) return usageError("project takes ORIGINAL.obj DEFORMED.obj");
  if (!a.has("-o")) return usageError("project needs -o OUT.obj");
  SpinOptions options; // standard: the paper preferred Eq. 6 here, but its pencil iteration can stall (README)
  double blend = 0;
  if (a.has("--blend") && (!parseNumber(a.get("--blend"), blend) || blend < 0 || blend > 1))
    return usageError("--blend needs a number in [0, 1]");
  if (a.has("--variant") && !parseVariant(a.get("--variant"), options.variant))
    return usageError("unknown variant '" + a.get("--variant") + "'");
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
  std::vector<Eigen::Vector3d> positions = original.model.positions;
  for (int v = 0; v < original.mesh->nVertices(); ++v)
    positions[original.mesh->vertexToObj[v]] = p.positions.row(v).transpose();
  s = writeObj(a.get("-o"), original.model, positions);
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
  SpinOptions options;
  double unusedScale = 5, unusedConst = 0;
  const std::string usage = parseSolveOptions(a, options, unusedScale, unusedConst);
  if (!usage.empty()) return usageError(usage);
  Loaded l;
  Status s = loadInput(a.positional[0], l);
  if (!s.ok()) return fail(exitCodeFor(s), s.message);
  SpinSolver solver(l.mesh);
  if (!solver.setupStatus().ok()) return fail(exitCodeFor(solver.setupStatus()), solver.setupStatus().message);
  if (options.boundary == BoundaryCondition::Given) {
    s = loadTangents(a.get("--boundary").substr(5), *l.mesh, solver.boundaryTangents(), options.targetTangents);
    if (!s.ok()) return fail(exitCodeFor(s), s.message);
  }
  const Eigen::VectorXd H = meanCurvaturePerFace(*l.mesh, l.mesh->V);
  json j = {{"command", "flow"}, {"steps", steps}, {"dt", dt}, {"willmore", {willmoreEnergy(*l.mesh, l.mesh->V)}}};
  json files = json::array(), qMean = json::array();
  for (int k = 1; k <= steps; ++k) {
    const SpinResult r = solver.solve(-(k * dt) * H, options); // the disk's closed form, warm-started
    if (!r.status.ok()) return fail(exitCodeFor(r.status), "step " + std::to_string(k) + ": " + r.status.message);
    std::vector<Eigen::Vector3d> positions = l.model.positions;
    for (int v = 0; v < l.mesh->nVertices(); ++v) positions[l.mesh->vertexToObj[v]] = r.positions.row(v).transpose();
    char name[32];
    std::snprintf(name, sizeof name, "_%03d.obj", k);
    const std::string file = a.get("-o") + name;
    s = writeObj(file, l.model, positions);
    if (!s.ok()) return fail(exitCodeFor(s), s.message);
    const double w = willmoreEnergy(*l.mesh, r.positions);
    j["willmore"].push_back(w);
    files.push_back(file);
    qMean.push_back(r.qMean);
    if (!a.flags.count("--json"))
      std::printf("%s: t = %.4g, Willmore energy %.6g, Q_mean %.5f\n", file.c_str(), k * dt, w, r.qMean);
  }
  j["files"] = files;
  j["q_mean"] = qMean;
  j.update(meshJson(*l.mesh));
  if (a.flags.count("--json")) std::cout << j.dump(2) << "\n";
  return kExitOk;
}

// === validate: the paper's Figure 8 (Dirac spectrum of the sphere) and Figure 12 (convergence) as CSV
int cmdValidate(int argc, char** argv) {
  const Args a = parseArgs(argc, argv, 2, {"-o"}, {"--json"});
  if (!a.error.empty()) return usageError(a.error);
  if (!a.positional.empty() || !a.has("-o")) return usageError("validate takes -o FOLDER");
  const std::string dir = a.get("-o");
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) return fail(kExitWriteFailed, dir + ": cannot create folder (" + ec.message() + ")");

  // Figure 8: the 120 quaternionic eigenvalues of the 8000-face icosahedral unit sphere.
  Eigen::MatrixX3d V;
  Eigen::MatrixX3i F;
  icosahedralSphere(20, V, F);
  TriMesh sphere;
  Status s = buildTriMesh(V, F, sphere);
  if (!s.ok()) return fail(kExitSolveFailed, s.message);
  const DiracSpectrum spec = diracSpectrum(sphere, 120);
  if (!spec.status.ok()) return fail(exitCodeFor(spec.status), spec.status.message);
  std::string fig8 = "index,eigenvalue,nearest_integer,relative_error,residual\n";
  for (size_t k = 0; k < spec.eigenvalues.size(); ++k) {
    const double g = spec.eigenvalues[k], n = std::round(g);
    char row[160];
    std::snprintf(row, sizeof row, "%zu,%.12g,%d,%.6g,%.3g\n", k, g, static_cast<int>(n),
                  n != 0 ? std::abs(g - n) / std::abs(n) : std::abs(g), spec.residuals[k]);
    fig8 += row;
  }
  s = writeTextAtomically(dir + "/figure8_spectrum.csv", fig8);
  if (!s.ok()) return fail(exitCodeFor(s), s.message);

  // Figure 12: a smooth bump on refined spheres: Q_mean - 1 against the mean edge length, with the fitted slope.
  std::string fig12 = "subdivision,faces,mean_edge_length,q_mean_minus_1,q_max\n";
  std::vector<double> lh, lq;
  for (int n : {4, 8, 16, 32, 64}) {
    icosahedralSphere(n, V, F);
    auto mesh = std::make_shared<TriMesh>();
    s = buildTriMesh(V, F, *mesh);
    if (!s.ok()) return fail(kExitSolveFailed, s.message);
    Eigen::VectorXd rho(mesh->nFaces());
    for (int f = 0; f < mesh->nFaces(); ++f) {
      const Eigen::Vector3d c = ((V.row(F(f, 0)) + V.row(F(f, 1)) + V.row(F(f, 2))) / 3.0).transpose().normalized();
      const double angle = std::acos(std::min(1.0, c.z()));
      rho[f] = 4.0 * std::exp(-(angle / 0.6) * (angle / 0.6));
    }
    SpinSolver solver(mesh);
    const SpinResult r = solver.solve(rho, SpinOptions{});
    if (!r.status.ok()) return fail(exitCodeFor(r.status), r.status.message);
    double h = 0;
    for (int e = 0; e < mesh->nEdges(); ++e) h += (V.row(mesh->edges(e, 0)) - V.row(mesh->edges(e, 1))).norm();
    h /= mesh->nEdges();
    lh.push_back(std::log(h));
    lq.push_back(std::log(r.qMean - 1.0));
    char row[160];
    std::snprintf(row, sizeof row, "%d,%d,%.8g,%.8g,%.8g\n", n, mesh->nFaces(), h, r.qMean - 1.0, r.qMax);
    fig12 += row;
  }
  double mx = 0, my = 0, sxy = 0, sxx = 0;
  for (size_t i = 0; i < lh.size(); ++i) mx += lh[i] / lh.size(), my += lq[i] / lq.size();
  for (size_t i = 0; i < lh.size(); ++i) sxy += (lh[i] - mx) * (lq[i] - my), sxx += (lh[i] - mx) * (lh[i] - mx);
  const double slope = sxy / sxx;
  s = writeTextAtomically(dir + "/figure12_convergence.csv", fig12);
  if (!s.ok()) return fail(exitCodeFor(s), s.message);

  // Plots, where gnuplot is installed.
  bool plotted = false;
  if (std::system("command -v gnuplot > /dev/null 2>&1") == 0) {
    const std::string script = "set terminal png size 900,600\nset datafile separator ','\n"
                               "set output '" +
                               dir +
                               "/figure8_spectrum.png'\nset xlabel 'index'\nset ylabel 'eigenvalue'\n"
                               "plot '" +
                               dir +
                               "/figure8_spectrum.csv' every ::1 using 1:2 with points pt 7 title 'discrete', "
                               "'' every ::1 using 1:3 with points pt 6 title 'smooth (integers)'\n"
                               "set output '" +
                               dir +
                               "/figure12_convergence.png'\nset logscale xy\nset xlabel 'mean edge length'\n"
                               "set ylabel 'Q_mean - 1'\nplot '" +
                               dir +
                               "/figure12_convergence.csv' every ::1 using 3:4 with linespoints "
                               "pt 7 title 'bump on the sphere'\n";
    s = writeTextAtomically(dir + "/plots.gnuplot", script);
    plotted = s.ok() && std::system(("gnuplot '" + dir + "/plots.gnuplot' > /dev/null 2>&1").c_str()) == 0;
  }
  json j = {{"command", "validate"},
            {"figure8", dir + "/figure8_spectrum.csv"},
            {"figure12", dir + "/figure12_convergence.csv"},
            {"figure12_slope", slope},
            {"spectrum_seconds", spec.seconds},
            {"plots", plotted}};
  if (a.flags.count("--json"))
    std::cout << j.dump(2) << "\n";
  else
    std::printf("%s: Figure 8 (120 eigenvalues, %.1f s) and Figure 12 (fitted slope %.3f)%s\n", dir.c_str(),
                spec.seconds, slope, plotted ? ", with PNG plots" : " (install gnuplot for PNG plots)");
  return kExitOk;
}

// === stats
int cmdStats(int argc, char** argv) {
  const Args a = parseArgs(argc, argv, 2, {}, {"--json"});
  if (!a.error.empty()) return usageError(a.error);
  if (a.positional.size() != 2) return usageError("stats takes ORIGINAL.obj DEFORMED.obj");
  ObjModel m0, m1;
  TriMesh t0, t1;
  Status s = loadMesh(a.positional[0], m0, t0);
  if (!s.ok()) return fail(exitCodeFor(s), s.message);
  s = loadMesh(a.positional[1], m1, t1);
  if (!s.ok()) return fail(exitCodeFor(s), s.message);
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

// === info
int cmdInfo(int argc, char** argv) {
  const Args a = parseArgs(argc, argv, 2, {}, {"--json"});
  if (!a.error.empty()) return usageError(a.error);
  if (a.positional.size() != 1) return usageError("info takes one mesh");
  ObjModel model;
  TriMesh mesh;
  const Status s = loadMesh(a.positional[0], model, mesh);
  if (!s.ok()) return fail(exitCodeFor(s), s.message);
  printWarnings(model);
  json j = meshJson(mesh);
  j["command"] = "info";
  j["input"] = a.positional[0];
  j["area"] = totalArea(mesh.V, mesh.F);
  j["unused_vertices"] = static_cast<int>(model.positions.size()) - mesh.nVertices();
  j["polygons"] = model.nPolygons();
  j["materials"] = model.materialNames;
  if (a.flags.count("--json")) {
    std::cout << j.dump(2) << "\n";
  } else {
    std::printf("%s: %d vertices (%d unused), %d polygons -> %d triangles, %d edges\n", a.positional[0].c_str(),
                mesh.nVertices(), j["unused_vertices"].get<int>(), model.nPolygons(), mesh.nFaces(), mesh.nEdges());
    std::printf("  %d boundary loops, genus %d, Euler characteristic %d, %s texture coordinates, area %.6g\n",
                mesh.nBoundaryLoops(), mesh.genus, mesh.eulerCharacteristic, mesh.hasUV ? "with" : "without",
                j["area"].get<double>());
  }
  return kExitOk;
}

// === generate demo: a textured sphere, its texture (a graticule) and a rho image of bumps, both painted on
// the sphere through the stereographic atlas.

Status generateDemo(const std::string& folder, int N) {
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);
  if (ec) return Status::fail(StatusCode::IoError, folder + ": cannot create folder (" + ec.message() + ")");
  const ObjModel model = texturedSphere(N, "demo.mtl", "demo");
  Status s = writeObj(folder + "/demo.obj", model, model.positions);
  if (!s.ok()) return s;
  s = writeTextAtomically(folder + "/demo.mtl", "# SpinPaint demo material (spinpaint-cli generate demo)\n"
                                                "newmtl demo\nKa 0 0 0\nKd 1 1 1\nKs 0 0 0\n"
                                                "map_Kd demo_texture.png\n");
  if (!s.ok()) return s;
  const int cell = 768, w = 2 * cell, h = 2 * cell; // two discs in the lower half; the top half is unused
  std::vector<unsigned char> rgb(static_cast<size_t>(w) * h * 3);
  GrayImage rho;
  rho.width = w / 2;
  rho.height = h / 2;
  rho.values.assign(static_cast<size_t>(rho.width) * rho.height, 0.5);
  // Bumps of rho at 14 points spread over the sphere (a Fibonacci lattice): raised and lowered in turn.
  std::vector<std::array<double, 5>> bumps;
  for (int i = 0; i < 14; ++i) {
    const double y = 1.0 - (i + 0.5) / 7.0, r = std::sqrt(1.0 - y * y), phi = i * M_PI * (3.0 - std::sqrt(5.0));
    bumps.push_back({r * std::cos(phi), y, r * std::sin(phi), i % 2 ? -0.25 : 0.38, 0.12});
  }
  auto rhoGray = [&](const Eigen::Vector3d& d) {
    double g = 0.5;
    for (const auto& b : bumps) {
      const double angle =
          std::acos(std::max(-1.0, std::min(1.0, d.dot(Eigen::Vector3d(b[0], b[1], b[2]).normalized()))));
      g += b[3] * std::exp(-angle * angle / (2 * b[4] * b[4]));
    }
    return g;
  };
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      Eigen::Vector3d d;
      const double u = (x + 0.5) / w, v = 1.0 - (y + 0.5) / h; // PNG rows run top to bottom
      stereographicAtlasDirection(u, v, d);
      // A graticule: hue by longitude, bands by latitude, white lines every 15 degrees (+Y is north).
      const double lon = std::atan2(d.x(), d.z()), lat = std::asin(std::max(-1.0, std::min(1.0, d.y())));
      const double hue = (lon + M_PI) / (2 * M_PI);
      double r = 0.5 + 0.38 * std::cos(2 * M_PI * (hue - 0.0)), g = 0.5 + 0.38 * std::cos(2 * M_PI * (hue - 1.0 / 3));
      double b = 0.5 + 0.38 * std::cos(2 * M_PI * (hue - 2.0 / 3));
      const double band = 0.82 + 0.18 * (static_cast<int>(std::floor(lat / (M_PI / 12) + 12)) % 2);
      const double step = M_PI / 12, pixel = M_PI / (2 * cell) * 1.5;
      const double dLat = std::abs(std::remainder(lat, step)),
                   dLon = std::abs(std::remainder(lon, step)) * std::cos(lat);
      const double line = std::max(0.0, 1.0 - std::min(dLat, dLon) / pixel);
      unsigned char* p = &rgb[(static_cast<size_t>(y) * w + x) * 3];
      const double c[3] = {r * band, g * band, b * band};
      for (int k = 0; k < 3; ++k)
        p[k] = static_cast<unsigned char>(std::lround(255 * (c[k] * (1 - line) + 0.97 * line)));
    }
  s = writeRgbPng(folder + "/demo_texture.png", w, h, rgb);
  if (!s.ok()) return s;
  for (int y = 0; y < rho.height; ++y) // GrayImage rows count from the bottom, like v
    for (int x = 0; x < rho.width; ++x) {
      Eigen::Vector3d d;
      stereographicAtlasDirection((x + 0.5) / rho.width, (y + 0.5) / rho.height, d);
      rho.values[static_cast<size_t>(y) * rho.width + x] = rhoGray(d);
    }
  return writeGrayPng(folder + "/demo_rho.png", rho);
}

// === generate
int cmdGenerate(int argc, char** argv) {
  const Args a = parseArgs(argc, argv, 2, {"-o", "--resolution"}, {});
  if (!a.error.empty()) return usageError(a.error);
  if (a.positional.size() != 1 || !a.has("-o")) return usageError("generate takes a kind and -o OUT.obj");
  int n = 0;
  if (a.has("--resolution") && !parseInt(a.get("--resolution"), n)) return usageError("--resolution needs N > 0");
  const std::string kind = a.positional[0];
  if (kind == "demo") {
    if (n % 2) return usageError("generate demo needs an even --resolution");
    const Status s = generateDemo(a.get("-o"), n ? n : 32);
    if (!s.ok()) return fail(exitCodeFor(s), s.message);
    return kExitOk;
  }
  ObjModel model;
  Eigen::MatrixX3d V;
  Eigen::MatrixX3i F;
  if (kind == "uv-sphere") {
    n = n ? n : 32;
    model = uvSphere(2 * n, n);
  } else if (kind == "icosphere") {
    icosahedralSphere(n ? n : 20, V, F);
    model = modelFromArrays(V, F);
  } else if (kind == "bumps-image") {
    // A demo rho image: gray 0.5 (no change) with raised and lowered smooth bumps away from the poles.
    GrayImage img;
    img.width = img.height = n ? n : 512;
    img.values.assign(static_cast<size_t>(img.width) * img.height, 0.5);
    const double bumps[][4] = {{0.12, 0.55, 0.06, 0.45}, {0.37, 0.42, 0.05, -0.35}, {0.62, 0.6, 0.07, 0.4},
                               {0.87, 0.45, 0.05, 0.35}, {0.5, 0.3, 0.04, -0.3},    {0.25, 0.7, 0.04, 0.3}};
    for (int y = 0; y < img.height; ++y)
      for (int x = 0; x < img.width; ++x) {
        const double u = (x + 0.5) / img.width, v = (y + 0.5) / img.height;
        double g = 0.5;
        for (const auto& b : bumps) {
          const double du = std::min(std::abs(u - b[0]), 1.0 - std::abs(u - b[0])) * 2.0; // longitude wraps
          g += b[3] * std::exp(-(du * du + (v - b[1]) * (v - b[1])) / (2 * b[2] * b[2]));
        }
        img.values[static_cast<size_t>(y) * img.width + x] = g;
      }
    const Status s = writeGrayPng(a.get("-o"), img);
    if (!s.ok()) return fail(exitCodeFor(s), s.message);
    return kExitOk;
  } else if (kind == "cube-sphere") {
    cubeSphere(n ? n : 48, V, F);
    model = modelFromArrays(V, F);
  } else {
    return usageError("unknown kind '" + kind + "' (uv-sphere, icosphere, cube-sphere, bumps-image, demo)");
  }
  const Status s = writeObj(a.get("-o"), model, model.positions);
  if (!s.ok()) return fail(exitCodeFor(s), s.message);
  return kExitOk;
}

} // namespace

int main(int argc, char** argv) {
  if (argc < 2) return usageError("no command");
  const std::string cmd = argv[1];
  if (cmd == "--help" || cmd == "-h" || cmd == "help") return std::cout << kUsage, kExitOk;
  try {
    if (cmd == "apply") return cmdApply(argc, argv);
    if (cmd == "stats") return cmdStats(argc, argv);
    if (cmd == "filter") return cmdFilter(argc, argv);
    if (cmd == "spectrum") return cmdSpectrum(argc, argv);
    if (cmd == "project") return cmdProject(argc, argv);
    if (cmd == "flow") return cmdFlow(argc, argv);
    if (cmd == "validate") return cmdValidate(argc, argv);
#ifdef SPIN_HAVE_RENDER
    if (cmd == "render") return cmdRender(argc, argv);
#endif
    if (cmd == "info") return cmdInfo(argc, argv);
    if (cmd == "generate") return cmdGenerate(argc, argv);
  } catch (const std::bad_alloc&) {
    return fail(kExitSolveFailed, "out of memory");
  } catch (const std::exception& e) {
    return fail(kExitSolveFailed, std::string("internal error: ") + e.what());
  }
  return usageError("unknown command '" + cmd + "'");
}
