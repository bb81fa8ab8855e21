#include "cli.h"

#include <filesystem>

#include "spin/io/rho_source.h"
#include "spin/io/tangent_file.h"
#include "spin/solver/boundary_edit.h"
#include "spin/solver/dirac_spectrum.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>

namespace spin::cli {

double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

Args parseArgs(int argc, char** argv, int first, const std::set<std::string>& valueOptions,
               const std::set<std::string>& flagOptions) {
  Args a;
  a.accepted = flagOptions;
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
  std::cerr << "spinpaint-cli: " << message << "\n" << usageText();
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
  return json::parse(meshSummaryJson(m));
}

void printWarnings(const ObjModel& model) {
  for (const std::string& w : model.warnings) std::cerr << "spinpaint-cli: warning: " << w << "\n";
}

// === Shared by apply, render and flow: the solve options, loading and rho.
const std::set<std::string> kSolveOptions = {"--rho-image", "--scale",          "--rho-file",        "--rho-const",
                                             "--variant",   "--place",          "--tolerance",       "--max-iterations",
                                             "--boundary",  "--boundary-edges", "--boundary-tangent"};

// Parses the solve options; returns a usage message or "".
std::string parseSolveOptions(const Args& a, SpinOptions& options, double& scale, double& rhoConst) {
  if (a.has("--scale") && !a.has("--rho-image")) return "--scale applies to --rho-image only";
  if (a.has("--variant") && !parseVariant(a.get("--variant"), options.variant))
    return unknownVariantMessage(a.get("--variant"));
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
    } else if ((b.rfind("file:", 0) == 0 && b.size() > 5) || (b.rfind("mesh:", 0) == 0 && b.size() > 5) ||
               b == "flatten") {
      options.boundary = BoundaryCondition::Given; // the targets are made once the mesh is loaded
    } else {
      return "--boundary is free, keep, rotate:DEGREES, flatten, file:PATH or mesh:PATH";
    }
  }
  if (a.has("--boundary-tangent")) {
    const std::string t = a.get("--boundary-tangent");
    if (t != "outgoing" && t != "central") return "--boundary-tangent is outgoing or central";
    options.boundaryTangent = t == "central" ? BoundaryTangent::Central : BoundaryTangent::Outgoing;
  }
  if (a.has("--boundary-edges")) {
    const std::string e = a.get("--boundary-edges");
    double weight = 0;
    if (e.rfind("weighted:", 0) == 0 && parseNumber(e.substr(9), weight) && weight > 0) {
      options.exactBoundaryEdges = true;
      options.boundaryEdgeWeight = weight;
    } else if (e == "exact" || e == "soft") {
      options.exactBoundaryEdges = e == "exact";
    } else {
      return "--boundary-edges is exact, soft or weighted:K (K > 0)";
    }
  }
  return "";
}

Status loadBoundaryTangents(const Args& a, const TriMesh& mesh, SpinSolver& solver, SpinOptions& options) {
  if (options.boundary != BoundaryCondition::Given) return Status::success();
  const std::string b = a.get("--boundary");
  const Eigen::MatrixX3d T = solver.boundaryTangents(options.boundaryTangent);
  if (b == "flatten") { // Figure 17: the tangents projected onto each loop's best-fit plane
    options.targetTangents = flattenedTangents(mesh, T);
    return Status::success();
  }
  if (b.rfind("mesh:", 0) == 0) { // Sec. 7.4: the tangents of another shape of the same mesh
    const std::string path = b.substr(5);
    ObjModel other;
    Status s = readMesh(path, other);
    if (!s.ok()) return s;
    if (other.positions.size() != static_cast<std::size_t>(mesh.objToVertex.size()))
      return Status::invalid(path + " has " + std::to_string(other.positions.size()) + " vertices, the mesh " +
                             std::to_string(mesh.objToVertex.size()) +
                             ": --boundary mesh: needs another shape of the same mesh");
    Eigen::MatrixX3d X(mesh.nVertices(), 3);
    for (int v = 0; v < mesh.nVertices(); ++v) X.row(v) = other.positions[mesh.vertexToObj[v]].transpose();
    options.targetTangents = tangentsOf(mesh, X, options.boundaryTangent == BoundaryTangent::Central);
    for (const Eigen::Vector3d& t : options.targetTangents)
      if (!t.allFinite()) return Status::invalid(path + ": two boundary vertices coincide: no tangent there");
    return Status::success();
  }
  return readTangentFile(b.substr(5), mesh, T, options.targetTangents);
}

Status loadInput(const std::string& input, Loaded& l, const RepairOptions* repair) {
  double t0 = now();
  Status s = readMesh(input, l.model);
  l.tRead = now() - t0;
  if (!s.ok()) return s;
  printWarnings(l.model);
  t0 = now();
  if (repair) {
    ObjModel fixed;
    s = repairModel(l.model, *repair, fixed, l.repair);
    if (!s.ok()) return s;
    l.model = std::move(fixed);
    l.repaired = true;
    for (const std::string& line : l.repair.lines()) std::cerr << "spinpaint-cli: repair: " << line << "\n";
  }
  // Several parts are solved part by part; what blocks the solve is named, every kind of it.
  s = buildTriMeshReporting(l.model, *l.mesh);
  l.tBuild = now() - t0;
  if (s.ok() && !l.mesh->problems.empty()) {
    const MeshReport& r = l.mesh->problems;
    return Status::invalid(input + ": " + r.problems.front().examples.front().text + " (in all: " + r.summary() +
                           "; --repair or spinpaint-cli repair fixes these)");
  }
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

std::vector<Eigen::Vector3d> positionsInFileOrder(const ObjModel& model, const TriMesh& mesh,
                                                  const Eigen::MatrixX3d& positions) {
  std::vector<Eigen::Vector3d> out = model.positions;
  for (int v = 0; v < mesh.nVertices(); ++v) out[mesh.vertexToObj[v]] = positions.row(v).transpose();
  return out;
}

} // namespace spin::cli

namespace spin::cli {

const std::set<std::string> kRepairValueOptions = {"--weld-tolerance", "--min-part-faces", "--area-threshold"};
const std::set<std::string> kRepairFlags = {"--weld", "--largest-part"};

std::string parseRepairOptions(const Args& a, RepairOptions& o) {
  o.weld = a.flags.count("--weld") > 0;
  o.keepLargestPart = a.flags.count("--largest-part") > 0;
  double x = 0;
  if (a.has("--weld-tolerance")) {
    if (!parseNumber(a.get("--weld-tolerance"), x) || x <= 0 || x >= 1)
      return "--weld-tolerance is a fraction of the bounding box's diagonal in (0, 1)";
    o.weldTolerance = x;
    o.weld = true;
  }
  if (a.has("--min-part-faces")) {
    if (!parseNumber(a.get("--min-part-faces"), x) || x < 0 || x > 1e9 || x != static_cast<int>(x))
      return "--min-part-faces is a whole number of triangles";
    o.minPartFaces = static_cast<int>(x);
  }
  if (a.has("--area-threshold")) {
    if (!parseNumber(a.get("--area-threshold"), x) || x < 0 || x >= 1)
      return "--area-threshold is a fraction of the mean triangle area in [0, 1)";
    o.areaThreshold = x;
  }
  return "";
}

json problemsJson(const MeshReport& report) {
  json list = json::array();
  for (const MeshProblem& p : report.problems) {
    json examples = json::array();
    for (const ProblemExample& e : p.examples)
      examples.push_back({{"text", e.text}, {"line", e.line}, {"vertices", e.objVertices}});
    list.push_back(
        {{"kind", problemKey(p.kind)}, {"title", problemTitle(p.kind)}, {"count", p.count}, {"examples", examples}});
  }
  return list;
}

json repairJson(const RepairReport& r) {
  return {{"welded_vertices", r.weldedVertices},
          {"dropped_repeated_vertex_faces", r.droppedRepeatedFaces},
          {"split_self_touching_faces", r.splitRepeatedFaces},
          {"dropped_zero_area_triangles", r.droppedZeroAreaTriangles},
          {"dropped_non_manifold_edge_faces", r.droppedNonManifoldFaces},
          {"flipped_faces", r.flippedFaces},
          {"non_orientable_parts", r.nonOrientableParts},
          {"dropped_non_orientable_faces", r.droppedNonOrientableFaces},
          {"split_vertices", r.splitVertices},
          {"dropped_parts", r.droppedParts},
          {"dropped_part_faces", r.droppedPartFaces},
          {"parts_before", r.partsBefore},
          {"parts_after", r.partsAfter},
          {"faces_before", r.facesBefore},
          {"faces_after", r.facesAfter},
          {"steps", r.lines()}};
}

} // namespace spin::cli

namespace spin::cli {

std::string overwritesInput(const Args& a, const std::string& output, const std::vector<std::string>& inputs) {
  if (a.flags.count("--overwrite-input")) return "";
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path out = fs::weakly_canonical(output, ec);
  for (const std::string& in : inputs) {
    if (in.empty() || output.empty()) continue;
    std::error_code e1, e2;
    const bool same = fs::exists(output, e1) ? fs::equivalent(output, in, e2) : fs::weakly_canonical(in, e2) == out;
    if (same && !e2)
      return "the output " + output + " is the input " + in + ": writing it would replace the input (give another " +
             (a.accepted.count("--overwrite-input") ? "-o, or --overwrite-input)" : "output)");
  }
  return "";
}

std::string overwritesInputNumbered(const Args& a, const std::string& prefix, int first, int last,
                                    const std::vector<std::string>& inputs) {
  namespace fs = std::filesystem;
  for (const std::string& in : inputs) {
    // Only an input named like an output (NAME_NNN.obj) can be one: its number, then the output of that number.
    const std::string name = fs::path(in).filename().string();
    const std::size_t underscore = name.rfind('_');
    if (underscore == std::string::npos || name.size() < underscore + 5 || name.compare(name.size() - 4, 4, ".obj"))
      continue;
    const std::string digits = name.substr(underscore + 1, name.size() - 4 - underscore - 1);
    if (digits.empty() || digits.size() > 9 || digits.find_first_not_of("0123456789") != std::string::npos) continue;
    const int k = std::stoi(digits);
    char suffix[32];
    std::snprintf(suffix, sizeof suffix, "_%03d.obj", k);
    if (k < first || k > last || name.compare(underscore, std::string::npos, suffix) != 0) continue;
    if (std::string same = overwritesInput(a, prefix + suffix, {in}); !same.empty()) return same;
  }
  return "";
}

std::vector<std::string> solveInputs(const Args& a) {
  std::vector<std::string> files = {a.get("--rho-file"), a.get("--rho-image")};
  const std::string b = a.get("--boundary");
  for (const char* kind : {"file:", "mesh:"})
    if (b.rfind(kind, 0) == 0) files.push_back(b.substr(5));
  return files;
}

int refuseOverwrite(const std::string& message) {
  return fail(kExitUsage, message);
}

} // namespace spin::cli
