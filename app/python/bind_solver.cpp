// The spin transformation from Python: the Solver (the set-up once, then solves that reuse it, as the editor's),
// the one-shot apply and the Willmore flow. The options and their checks mirror spinpaint-cli apply's
// (app/cli/cli.cpp, parseSolveOptions and loadBoundaryTangents), so the same input gives the CLI's numbers.

#include "common.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <optional>
#include <system_error>

namespace spin::python {

namespace {

double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

bool parseNumber(const std::string& s, double& out) {
  char* end = nullptr;
  out = std::strtod(s.c_str(), &end);
  return !s.empty() && end && *end == '\0' && std::isfinite(out);
}

// What a solve is asked for: the core's options, and where the boundary's targets come from.
struct Request {
  SpinOptions options;
  enum class Targets { None, Flatten, File, Mesh, Array } targets = Targets::None;
  std::string path;      // file: and mesh:
  Eigen::MatrixXd array; // (k, 3) target tangents per boundary vertex, in boundary_vertices' order
};

Request parseRequest(const std::string& variant, const py::object& boundary, const std::string& boundaryEdges,
                     const std::string& boundaryTangent, double tolerance, int maxIterations, const std::string& place,
                     bool warmStart) {
  Request r;
  SpinOptions& o = r.options;
  if (!parseVariant(variant, o.variant)) throw py::value_error(unknownVariantMessage(variant));
  if (!parsePlacement(place, o.placement)) throw py::value_error("unknown place '" + place + "' (original, unit)");
  if (!(tolerance > 0) || !std::isfinite(tolerance))
    throw py::value_error("tolerance must be a positive number, not " + std::to_string(tolerance));
  o.tolerance = tolerance;
  if (maxIterations < 1 || maxIterations >= (1 << 30))
    throw py::value_error("max_iterations must be a positive integer, not " + std::to_string(maxIterations));
  o.maxIterations = maxIterations;
  o.warmStart = warmStart;
  if (boundary.is_none() || py::isinstance<py::str>(boundary)) {
    const std::string b = boundary.is_none() ? "free" : boundary.cast<std::string>();
    if (b == "free") {
      o.boundary = BoundaryCondition::Free;
    } else if (b == "keep") {
      o.boundary = BoundaryCondition::Keep;
    } else if (b.rfind("rotate:", 0) == 0 && parseNumber(b.substr(7), o.rotateDegrees)) {
      o.boundary = BoundaryCondition::Rotate;
    } else if (b == "flatten") {
      o.boundary = BoundaryCondition::Given;
      r.targets = Request::Targets::Flatten;
    } else if ((b.rfind("file:", 0) == 0 || b.rfind("mesh:", 0) == 0) && b.size() > 5) {
      o.boundary = BoundaryCondition::Given;
      r.targets = b[0] == 'f' ? Request::Targets::File : Request::Targets::Mesh;
      r.path = b.substr(5);
    } else {
      throw py::value_error("boundary is 'free', 'keep', 'rotate:DEGREES', 'flatten', 'file:PATH', 'mesh:PATH' or a "
                            "(k, 3) array of target tangents per boundary vertex, not '" +
                            b + "'");
    }
  } else {
    o.boundary = BoundaryCondition::Given;
    r.targets = Request::Targets::Array;
    r.array = realMatrixArg(boundary, "boundary", -1, 3);
  }
  if (boundaryTangent != "outgoing" && boundaryTangent != "central")
    throw py::value_error("boundary_tangent is 'outgoing' or 'central', not '" + boundaryTangent + "'");
  o.boundaryTangent = boundaryTangent == "central" ? BoundaryTangent::Central : BoundaryTangent::Outgoing;
  double weight = 0;
  if (boundaryEdges.rfind("weighted:", 0) == 0 && parseNumber(boundaryEdges.substr(9), weight) && weight > 0) {
    o.exactBoundaryEdges = true;
    o.boundaryEdgeWeight = weight;
  } else if (boundaryEdges == "exact" || boundaryEdges == "soft") {
    o.exactBoundaryEdges = boundaryEdges == "exact";
  } else {
    throw py::value_error("boundary_edges is 'soft', 'exact' or 'weighted:K' (K > 0), not '" + boundaryEdges + "'");
  }
  return r;
}

// The boundary's vertices in loop order (the rows of a target array), TriMesh numbering.
std::vector<int> boundaryOrder(const TriMesh& mesh) {
  std::vector<int> order;
  for (const std::vector<int>& loop : mesh.boundaryLoops) order.insert(order.end(), loop.begin(), loop.end());
  return order;
}

// A target array's shape: one row per boundary vertex.
void checkTargetRows(const Request& r, const TriMesh& mesh) {
  if (r.targets != Request::Targets::Array) return;
  const std::size_t k = boundaryOrder(mesh).size();
  if (r.array.rows() != static_cast<Eigen::Index>(k))
    throw py::value_error("boundary must have one target tangent per boundary vertex, shape (" + std::to_string(k) +
                          ", 3) in the order of Solver.boundary_vertices, not (" + std::to_string(r.array.rows()) +
                          ", 3)");
}

// The targets of a Given boundary into request.options.targetTangents (loadBoundaryTangents of the CLI, and the
// array form).
void makeTargets(Request& r, const TriMesh& mesh, SpinSolver& solver) {
  SpinOptions& o = r.options;
  if (o.boundary != BoundaryCondition::Given) return;
  const Eigen::MatrixX3d T = solver.boundaryTangents(o.boundaryTangent);
  Status s;
  switch (r.targets) {
  case Request::Targets::Flatten:
    o.targetTangents = flattenedTangents(mesh, T);
    return;
  case Request::Targets::File:
    s = readTangentFile(r.path, mesh, T, o.targetTangents);
    if (!s.ok()) raiseStatus(s);
    return;
  case Request::Targets::Mesh: {
    ObjModel other;
    s = readMesh(r.path, other);
    if (!s.ok()) raiseStatus(s);
    if (other.positions.size() != mesh.objToVertex.size())
      raiseStatus(Status::invalid(r.path + " has " + std::to_string(other.positions.size()) + " vertices, the mesh " +
                                  std::to_string(mesh.objToVertex.size()) +
                                  ": boundary='mesh:PATH' needs another shape of the same mesh"));
    Eigen::MatrixX3d X(mesh.nVertices(), 3);
    for (int v = 0; v < mesh.nVertices(); ++v) X.row(v) = other.positions[mesh.vertexToObj[v]].transpose();
    o.targetTangents = tangentsOf(mesh, X, o.boundaryTangent == BoundaryTangent::Central);
    for (const Eigen::Vector3d& t : o.targetTangents)
      if (!t.allFinite()) raiseStatus(Status::invalid(r.path + ": two boundary vertices coincide: no tangent there"));
    return;
  }
  case Request::Targets::Array: {
    const std::vector<int> order = boundaryOrder(mesh);
    checkTargetRows(r, mesh);
    o.targetTangents.resize(mesh.nVertices());
    for (int v = 0; v < mesh.nVertices(); ++v) o.targetTangents[v] = T.row(v).transpose();
    for (size_t i = 0; i < order.size(); ++i) {
      const Eigen::Vector3d t = r.array.row(i).transpose();
      if (!(t.stableNorm() > 0))
        throw py::value_error("boundary[" + std::to_string(i) + "] (vertex " +
                              std::to_string(mesh.vertexToObj[order[i]]) + ") is zero: no direction");
      o.targetTangents[order[i]] = t.stableNormalized(); // as readTangentFile
    }
    return;
  }
  case Request::Targets::None:
    return;
  }
}

py::dict updateSeconds(const UpdateTimes& t) {
  py::dict d;
  d["total"] = t.total();
  d["assembly"] = t.assembly;
  d["factorization"] = t.factorization;
  d["iterations"] = t.iterations;
  d["poisson"] = t.poisson;
  d["quality"] = t.quality;
  return d;
}

py::dict setupSeconds(const SetupTimes& t) {
  py::dict d;
  d["total"] = t.total();
  d["pattern"] = t.pattern;
  d["ordering"] = t.ordering;
  d["ordering_cached"] = t.cachedOrderings > 0;
  d["analysis"] = t.analysis;
  d["laplacian"] = t.laplacian;
  return d;
}

// A Result's fields (spinpaint/solver.py), positions at the rows of V.
py::dict resultDict(const SpinResult& r, const TriMesh& mesh, const Eigen::MatrixX3d& V, bool identity,
                    const std::vector<std::string>& warnings, double seconds) {
  py::dict d;
  d["V"] = toArray(toInputRows(mesh, V, r.positions));
  Eigen::RowVectorXd one(4);
  one << 1, 0, 0, 0;
  d["lam"] = r.lambda.rows() == mesh.nVertices() ? py::object(toArray(fieldToInputRows(mesh, V.rows(), r.lambda, one)))
                                                 : py::object(py::none());
  d["eigenvalue"] = r.eigenvalue;
  d["residual"] = r.eigenResidual;
  d["residual_floor"] = r.residualFloor;
  d["iterations"] = r.iterations;
  d["converged"] = r.converged;
  d["shift"] = r.shift;
  d["poisson_residual"] = r.poissonResidual;
  d["integrability_residual"] = r.integrabilityResidual;
  d["q_mean"] = r.qMean;
  d["q_max"] = r.qMax;
  d["q"] = r.qcPerFace.size() == mesh.nFaces() ? toVector(r.qcPerFace) : toVector(Eigen::VectorXd::Ones(mesh.nFaces()));
  d["boundary_edge_weight"] =
      std::isinf(r.boundaryEdgeWeight) ? py::object(py::none()) : py::object(py::float_(r.boundaryEdgeWeight));
  py::list parts;
  for (const PartStats& p : r.parts) {
    py::dict pd;
    pd["faces"] = p.faces;
    pd["rigid"] = p.rigid;
    pd["q_mean"] = p.qMean;
    pd["q_max"] = p.qMax;
    pd["eigenvalue"] = p.eigenvalue;
    pd["converged"] = p.converged;
    parts.append(pd);
  }
  d["parts"] = parts;
  d["identity"] = identity;
  d["warnings"] = warnings;
  py::dict s;
  s["update"] = updateSeconds(r.times);
  s["total"] = seconds;
  d["seconds"] = s;
  return d;
}

// One solve of `solver` (null for the identity, which needs none), as spinpaint-cli apply does it after its set-up.
py::dict solveOnce(SpinSolver* solver, const TriMesh& mesh, const Eigen::MatrixX3d& V, const Eigen::VectorXd& rho,
                   Request& request) {
  const double t0 = now();
  checkTargetRows(request, mesh);
  std::vector<std::string> warnings;
  if (std::string note = freeBoundaryNote(mesh, request.options); !note.empty())
    warnings.push_back(note + ": try boundary='keep' (docs/method.md, \"Boundary conditions\")");
  SpinResult r;
  const bool identity = isIdentityRequest(mesh, rho, request.options);
  if (identity) {
    r = identityResult(mesh, request.options, rho[0]);
  } else {
    makeTargets(request, mesh, *solver);
    runInterruptible([&](const CancelToken& cancel) { r = solver->solve(rho, request.options, cancel); });
  }
  if (!r.status.ok()) raiseStatus(r.status, "solve failed: ");
  const SpinOptions& o = request.options;
  if (o.exactBoundaryEdges && r.boundaryEdgeWeight > 0 && r.boundaryEdgeWeight < o.boundaryEdgeWeight) {
    char weight[32];
    std::snprintf(weight, sizeof weight, "%g", r.boundaryEdgeWeight); // as the CLI's stream prints it
    warnings.push_back("the boundary's targets cannot all be met without folding the rim (no closed boundary has "
                       "these tangents): a compromise of weight " +
                       std::string(weight) + " was used");
  }
  if (std::string quality = qualityWarning(r, mesh); !quality.empty()) warnings.push_back(quality);
  return resultDict(r, mesh, V, identity, warnings, now() - t0);
}

std::shared_ptr<const OrderingCache> orderingCache(const py::object& arg, std::vector<std::string>& warnings) {
  if (arg.is_none()) return nullptr;
  std::string folder = py::str(arg);
  if (folder == "default") {
    folder = OrderingCache::defaultFolder();
    if (folder.empty()) throw py::value_error("ordering_cache='default' needs $XDG_CACHE_HOME or $HOME");
  }
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);
  if (ec)
    warnings.push_back("ordering_cache " + folder + ": " + ec.message() + "; the ordering is computed and not kept");
  return std::make_shared<const OrderingCache>(folder);
}

// A SpinSolver set up on the calling thread's behalf, interruptibly; raises on a failed set-up.
std::unique_ptr<SpinSolver> setUp(const std::shared_ptr<TriMesh>& mesh,
                                  const std::shared_ptr<const OrderingCache>& orderings) {
  std::unique_ptr<SpinSolver> solver;
  runInterruptible([&](const CancelToken& cancel) { solver = std::make_unique<SpinSolver>(mesh, cancel, orderings); });
  if (!solver->setupStatus().ok()) raiseStatus(solver->setupStatus());
  return solver;
}

class Solver {
public:
  Solver(const py::handle& Vobj, const py::handle& Fobj, const py::object& cache) {
    const double t0 = now();
    V_ = positionsArg(Vobj, "V");
    const Eigen::MatrixX3i F = facesArg(Fobj, "F", V_.rows());
    mesh_ = meshFromArrays(V_, F, true);
    solver_ = setUp(mesh_, orderingCache(cache, warnings_));
    wall_ = now() - t0;
  }

  py::dict solve(const py::handle& rhoObj, const std::string& variant, const py::object& boundary,
                 const std::string& boundaryEdges, const std::string& boundaryTangent, double tolerance,
                 int maxIterations, const std::string& place, bool warmStart) {
    std::unique_lock<std::mutex> lock(busy_, std::try_to_lock);
    if (!lock.owns_lock())
      throw std::runtime_error("this Solver is solving in another thread (a Solver serves one thread at a time)");
    Request request =
        parseRequest(variant, boundary, boundaryEdges, boundaryTangent, tolerance, maxIterations, place, warmStart);
    const Eigen::VectorXd rho = valuesArg(rhoObj, "rho", mesh_->nFaces(), "face");
    return solveOnce(solver_.get(), *mesh_, V_, rho, request);
  }

  py::array_t<std::int32_t> boundaryVertices() const {
    std::vector<int> order = boundaryOrder(*mesh_);
    for (int& v : order) v = mesh_->vertexToObj[v];
    return toIntVector(order);
  }

  py::array_t<double> boundaryTangents(const std::string& kind) const {
    if (kind != "outgoing" && kind != "central")
      throw py::value_error("kind is 'outgoing' or 'central', not '" + kind + "'");
    const Eigen::MatrixX3d T =
        solver_->boundaryTangents(kind == "central" ? BoundaryTangent::Central : BoundaryTangent::Outgoing);
    const std::vector<int> order = boundaryOrder(*mesh_);
    Eigen::MatrixXd out(order.size(), 3);
    for (size_t i = 0; i < order.size(); ++i) out.row(i) = T.row(order[i]);
    return toArray(out);
  }

  py::dict setupTimes() const {
    py::dict d = setupSeconds(solver_->setupTimes());
    d["wall"] = wall_;
    return d;
  }
  void resetWarmStart() {
    std::unique_lock<std::mutex> lock(busy_, std::try_to_lock);
    if (!lock.owns_lock()) throw std::runtime_error("this Solver is solving in another thread");
    solver_->resetWarmStart();
  }
  int vertices() const { return static_cast<int>(V_.rows()); }
  int faces() const { return mesh_->nFaces(); }
  py::dict info() const { return py::module_::import("json").attr("loads")(meshSummaryJson(*mesh_)); }
  const std::vector<std::string>& warnings() const { return warnings_; }

private:
  Eigen::MatrixX3d V_;
  std::shared_ptr<TriMesh> mesh_;
  std::unique_ptr<SpinSolver> solver_;
  std::vector<std::string> warnings_;
  double wall_ = 0;
  std::mutex busy_;
};

py::dict apply(const py::handle& Vobj, const py::handle& Fobj, const py::handle& rhoObj, const std::string& variant,
               const py::object& boundary, const std::string& boundaryEdges, const std::string& boundaryTangent,
               double tolerance, int maxIterations, const std::string& place, const py::object& cache) {
  const double t0 = now();
  const Eigen::MatrixX3d V = positionsArg(Vobj, "V");
  const Eigen::MatrixX3i F = facesArg(Fobj, "F", V.rows());
  Request request =
      parseRequest(variant, boundary, boundaryEdges, boundaryTangent, tolerance, maxIterations, place, true);
  const std::shared_ptr<TriMesh> mesh = meshFromArrays(V, F, true);
  const Eigen::VectorXd rho = valuesArg(rhoObj, "rho", mesh->nFaces(), "face");
  checkTargetRows(request, *mesh); // before a set-up that would be thrown away
  std::vector<std::string> cacheWarnings;
  std::unique_ptr<SpinSolver> solver;
  // Nothing to do (rho = 0, or a constant on a closed surface): no set-up, as the CLI.
  if (!isIdentityRequest(*mesh, rho, request.options)) solver = setUp(mesh, orderingCache(cache, cacheWarnings));
  py::dict d = solveOnce(solver.get(), *mesh, V, rho, request);
  py::list warnings = d["warnings"];
  for (const std::string& w : cacheWarnings) warnings.insert(0, w);
  py::dict seconds = d["seconds"];
  seconds["setup"] = setupSeconds(solver ? solver->setupTimes() : SetupTimes{});
  seconds["total"] = now() - t0;
  return d;
}

py::dict flow(const py::handle& Vobj, const py::handle& Fobj, int steps, double dt, const py::object& boundary,
              double tolerance) {
  const double t0 = now();
  if (steps < 1 || steps > 100000) throw py::value_error("steps must be in [1, 100000], not " + std::to_string(steps));
  if (!(dt > 0) || !std::isfinite(dt)) throw py::value_error("dt must be a positive number");
  const Eigen::MatrixX3d V = positionsArg(Vobj, "V");
  const Eigen::MatrixX3i F = facesArg(Fobj, "F", V.rows());
  Request request = parseRequest("standard", boundary, "soft", "central", tolerance, 100, "original", true);
  const std::shared_ptr<TriMesh> mesh = meshFromArrays(V, F, true);
  const std::unique_ptr<SpinSolver> solver = setUp(mesh, nullptr);
  makeTargets(request, *mesh, *solver);
  const Eigen::VectorXd H = meanCurvaturePerFace(*mesh, mesh->V);
  std::vector<SpinResult> results;
  std::vector<double> willmore{willmoreEnergy(*mesh, mesh->V)};
  Status failed;
  int failedStep = 0;
  runInterruptible([&](const CancelToken& cancel) {
    for (int k = 1; k <= steps && !cancel.cancelled(); ++k) {
      SpinResult r = solver->solve(-(k * dt) * H, request.options, cancel); // the disk's closed form, warm-started
      if (!r.status.ok()) {
        failed = r.status, failedStep = k;
        return;
      }
      willmore.push_back(willmoreEnergy(*mesh, r.positions));
      results.push_back(std::move(r));
    }
  });
  if (!failed.ok()) raiseStatus(failed, "step " + std::to_string(failedStep) + ": ");
  py::array_t<double> X({static_cast<py::ssize_t>(steps), static_cast<py::ssize_t>(V.rows()), py::ssize_t(3)});
  auto w = X.mutable_unchecked<3>();
  Eigen::VectorXd t(steps), qMean(steps);
  for (int k = 0; k < steps; ++k) {
    const Eigen::MatrixX3d P = toInputRows(*mesh, V, results[k].positions);
    for (Eigen::Index i = 0; i < P.rows(); ++i)
      for (int j = 0; j < 3; ++j) w(k, i, j) = P(i, j);
    t[k] = (k + 1) * dt;
    qMean[k] = results[k].qMean;
  }
  py::dict d;
  d["V"] = X;
  d["t"] = toVector(t);
  d["willmore"] = toVector(Eigen::Map<const Eigen::VectorXd>(willmore.data(), willmore.size()));
  d["q_mean"] = toVector(qMean);
  d["seconds"] = now() - t0;
  return d;
}

const char* kSolveDoc = "solve(rho, variant, boundary, boundary_edges, boundary_tangent, tolerance, max_iterations, "
                        "place, warm_start) -> dict of a Result's fields (spinpaint.Solver.solve documents them).";

} // namespace

void bindSolver(py::module_& m) {
  py::class_<Solver>(m, "_Solver",
                     "The core's SpinSolver on arrays: the set-up once (ordering, Laplacian, E's pattern and its "
                     "symbolic analysis), then solves. spinpaint.Solver wraps it.")
      .def(py::init<const py::handle&, const py::handle&, const py::object&>(), py::arg("V"), py::arg("F"),
           py::arg("ordering_cache") = py::none(), "_Solver(V, F, ordering_cache=None): the set-up (interruptible).")
      .def("solve", &Solver::solve, py::arg("rho"), py::arg("variant") = "standard", py::arg("boundary") = "free",
           py::arg("boundary_edges") = "soft", py::arg("boundary_tangent") = "central", py::arg("tolerance") = 1e-10,
           py::arg("max_iterations") = 100, py::arg("place") = "original", py::arg("warm_start") = true, kSolveDoc)
      .def_property_readonly("boundary_vertices", &Solver::boundaryVertices,
                             "The boundary's vertices (rows of V), loop after loop in order.")
      .def("boundary_tangents", &Solver::boundaryTangents, py::arg("kind") = "central",
           "boundary_tangents(kind='central') -> (k, 3): the unit tangents T at boundary_vertices.")
      .def_property_readonly("setup_seconds", &Solver::setupTimes, "The set-up's stages in seconds.")
      .def("reset_warm_start", &Solver::resetWarmStart, "The next solve starts from lambda = 1.")
      .def_property_readonly("vertices", &Solver::vertices, "Rows of V.")
      .def_property_readonly("faces", &Solver::faces, "Rows of F.")
      .def_property_readonly("info", &Solver::info, "The CLI's mesh keys.")
      .def_property_readonly("warnings", &Solver::warnings, "What the set-up warned of.");
  m.def("apply", &apply, py::arg("V"), py::arg("F"), py::arg("rho"), py::arg("variant") = "standard",
        py::arg("boundary") = "free", py::arg("boundary_edges") = "soft", py::arg("boundary_tangent") = "central",
        py::arg("tolerance") = 1e-10, py::arg("max_iterations") = 100, py::arg("place") = "original",
        py::arg("ordering_cache") = py::none(),
        "apply(V, F, rho, ...) -> dict: set-up and solve in one, as spinpaint-cli apply (no set-up for the identity).");
  m.def("flow", &flow, py::arg("V"), py::arg("F"), py::arg("steps"), py::arg("dt"), py::arg("boundary") = "free",
        py::arg("tolerance") = 1e-10,
        "flow(V, F, steps, dt, boundary='free', tolerance=1e-10) -> dict: the conformal Willmore flow rho(t) = -t H, "
        "as spinpaint-cli flow (V: (steps, n, 3), t, willmore, q_mean, seconds).");
}

} // namespace spin::python
