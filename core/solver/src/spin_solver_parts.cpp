// A mesh of several connected parts: one SpinSolver per part (each its own eigenproblem, factor and
// placement), results assembled in the whole mesh's numbering. Parts below kMinPartFaces triangles are rigid.

#include "spin/mesh/geometry.h"
#include "spin/solver/spin_solver.h"

#include "spin_solver_internals.h"

#include <algorithm>
#include <cstdio>
#include <string>

namespace spin {

std::string freeBoundaryNote(const TriMesh& mesh, const SpinOptions& options) {
  if (mesh.closed() || options.boundary != BoundaryCondition::Free) return "";
  const int loops = mesh.nBoundaryLoops();
  return "the mesh has " + std::to_string(loops) + (loops == 1 ? " boundary loop" : " boundary loops") +
         "; with the free (natural) boundary the smallest eigenvalue is not isolated, so the result may not be "
         "conformal near the boundary";
}

std::string qualityWarning(const SpinResult& r, const TriMesh& m) {
  if (!(r.qMax >= kPoorQuality) || r.qcPerFace.size() != m.nFaces()) return "";
  std::vector<int> poor;
  for (int f = 0; f < m.nFaces(); ++f)
    if (!(r.qcPerFace[f] < kPoorQuality)) poor.push_back(f);
  if (poor.empty()) return "";
  // The part with the most poor faces, and its worst faces first.
  int part = -1;
  if (m.nComponents > 1 && static_cast<int>(m.faceComponent.size()) == m.nFaces()) {
    std::vector<int> count(m.nComponents, 0);
    for (int f : poor) ++count[m.faceComponent[f]];
    part = static_cast<int>(std::max_element(count.begin(), count.end()) - count.begin());
  }
  std::vector<int> shown;
  for (int f : poor)
    if (part < 0 || m.faceComponent[f] == part) shown.push_back(f);
  std::sort(shown.begin(), shown.end(), [&](int a, int b) { return r.qcPerFace[a] > r.qcPerFace[b]; });
  char head[160];
  std::snprintf(head, sizeof head, "Q_max %.4g: %zu face%s ha%s Q above %g", r.qMax, poor.size(),
                poor.size() == 1 ? "" : "s", poor.size() == 1 ? "s" : "ve", kPoorQuality);
  std::string text = head;
  if (part >= 0) text += ", most in part " + std::to_string(part + 1) + " of " + std::to_string(m.nComponents);
  text += " (face";
  text += shown.size() == 1 ? " " : "s ";
  for (std::size_t i = 0; i < shown.size() && i < 5; ++i) text += (i ? ", " : "") + std::to_string(shown[i] + 1);
  if (shown.size() > 5) text += ", ...";
  return text + "): the result is not conformal there";
}

void SpinSolver::setUpParts(const CancelToken& cancel, const std::shared_ptr<const OrderingCache>& orderings) {
  const TriMesh& m = *d_->mesh;
  parts_ = std::make_unique<Parts>();
  Stopwatch sw;
  std::vector<std::vector<int>> faces(m.nComponents);
  for (int f = 0; f < m.nFaces(); ++f) faces[m.faceComponent[f]].push_back(f);
  std::vector<int> local(m.nVertices(), -1);
  const Eigen::VectorXd area = faceAreas(m.V, m.F);
  for (int k = 0; k < m.nComponents; ++k) {
    Parts::Part part;
    part.faces = faces[k];
    for (int f : part.faces) part.area += area[f];
    for (int f : part.faces)
      for (int j = 0; j < 3; ++j)
        if (local[m.F(f, j)] < 0)
          local[m.F(f, j)] = static_cast<int>(part.vertices.size()), part.vertices.push_back(m.F(f, j));
    Eigen::MatrixX3d V(part.vertices.size(), 3);
    Eigen::MatrixX3i F(part.faces.size(), 3);
    for (size_t i = 0; i < part.vertices.size(); ++i) V.row(i) = m.V.row(part.vertices[i]);
    for (size_t i = 0; i < part.faces.size(); ++i)
      for (int j = 0; j < 3; ++j) F(i, j) = local[m.F(part.faces[i], j)];
    for (int v : part.vertices) local[v] = -1;
    if (static_cast<int>(part.faces.size()) >= kMinPartFaces) {
      part.mesh = std::make_shared<TriMesh>();
      const Status s = buildTriMesh(V, F, *part.mesh);
      if (!s.ok()) {
        d_->setup = Status::invalid("part " + std::to_string(k + 1) + " of " + std::to_string(m.nComponents) + ": " +
                                    s.message);
        return;
      }
      if (cancel.cancelled()) {
        d_->setup = Status::cancelled("the set-up was cancelled");
        return;
      }
      part.solver = std::make_unique<SpinSolver>(part.mesh, cancel, orderings);
      if (!part.solver->setupStatus().ok()) {
        d_->setup = Status::fail(part.solver->setupStatus().code,
                                 "part " + std::to_string(k + 1) + ": " + part.solver->setupStatus().message);
        return;
      }
      const SetupTimes& t = part.solver->setupTimes();
      d_->setupTimes.pattern += t.pattern, d_->setupTimes.ordering += t.ordering, d_->setupTimes.analysis += t.analysis,
          d_->setupTimes.laplacian += t.laplacian, d_->setupTimes.cachedOrderings += t.cachedOrderings;
    }
    parts_->parts.push_back(std::move(part));
  }
  (void)sw;
}

namespace {

// The whole mesh's result from the parts' (positions, lambda and quality scattered; statistics combined).
struct Assembly {
  SpinResult result;
  double areaSum = 0, qSum = 0;
  explicit Assembly(const TriMesh& m) {
    result.positions = m.V;
    result.lambda = Eigen::MatrixX4d::Zero(m.nVertices(), 4);
    result.lambda.col(0).setOnes(); // rigid parts: lambda = 1
    result.qcPerFace = Eigen::VectorXd::Ones(m.nFaces());
    result.converged = true;
    result.qMax = 1;
  }
  void add(const std::vector<int>& vertices, const std::vector<int>& faces, double area, const SpinResult* r) {
    PartStats p;
    p.faces = static_cast<int>(faces.size());
    p.rigid = r == nullptr;
    if (r) {
      for (size_t i = 0; i < vertices.size(); ++i) {
        result.positions.row(vertices[i]) = r->positions.row(i);
        result.lambda.row(vertices[i]) = r->lambda.row(i);
      }
      for (size_t i = 0; i < faces.size() && r->qcPerFace.size(); ++i) result.qcPerFace[faces[i]] = r->qcPerFace[i];
      p.qMean = r->qMean, p.qMax = r->qMax, p.eigenvalue = r->eigenvalue, p.eigenResidual = r->eigenResidual;
      p.converged = r->converged, p.iterations = r->iterations;
      const bool first =
          std::none_of(result.parts.begin(), result.parts.end(), [](const PartStats& s) { return !s.rigid; });
      if (first) result.eigenvalue = r->eigenvalue, result.residualFloor = r->residualFloor, result.shift = r->shift;
      result.eigenResidual = std::max(result.eigenResidual, r->eigenResidual);
      result.poissonResidual = std::max(result.poissonResidual, r->poissonResidual);
      result.integrabilityResidual = std::max(result.integrabilityResidual, r->integrabilityResidual);
      result.iterations += r->iterations;
      result.converged = result.converged && r->converged;
      result.boundaryEdgeWeight = std::max(result.boundaryEdgeWeight, r->boundaryEdgeWeight);
      result.preview = result.preview || r->preview;
      const UpdateTimes& t = r->times;
      result.times.assembly += t.assembly, result.times.factorization += t.factorization;
      result.times.iterations += t.iterations, result.times.poisson += t.poisson, result.times.quality += t.quality;
      result.qMax = std::max(result.qMax, r->qMax);
    }
    qSum += p.qMean * area;
    areaSum += area;
    result.parts.push_back(p);
  }
  SpinResult finish(const SpinOptions& options) {
    result.qMean = areaSum > 0 ? qSum / areaSum : 1;
    if (options.placement == Placement::Unit) { // the assembled model, as Unit places one surface
      const Eigen::RowVector3d c = result.positions.colwise().mean();
      result.positions.rowwise() -= c;
      result.positions /= result.positions.rowwise().norm().maxCoeff();
    }
    return std::move(result);
  }
};

std::string partPrefix(size_t k, size_t n) {
  return "part " + std::to_string(k + 1) + " of " + std::to_string(n) + ": ";
}

// The per-part loop of solveParts and reconstructParts: `each(part, partOptions)` gives a part's result (the
// options placed in the part's own frame, for `each` to fill per part); a part of too few faces stays as it is.
// A part that did not converge is said (its number first) and the others go on; another failure ends the loop,
// named by its part, a cancellation as it is.
template <class PartList, class Each>
SpinResult acrossParts(const TriMesh& m, PartList& parts, const SpinOptions& options, Each&& each) {
  SpinOptions partOptions = options;
  if (partOptions.placement == Placement::Unit) partOptions.placement = Placement::Original;
  Assembly all(m);
  Status worst = Status::success();
  const size_t n = parts.size();
  for (size_t k = 0; k < n; ++k) {
    auto& part = parts[k];
    if (!part.solver) {
      all.add(part.vertices, part.faces, part.area, nullptr);
      continue;
    }
    const SpinResult res = each(part, partOptions);
    if (res.status.code == StatusCode::NotConverged) {
      worst = Status::fail(res.status.code, partPrefix(k, n) + res.status.message);
    } else if (!res.status.ok()) {
      SpinResult out;
      out.status = res.status.code == StatusCode::Cancelled
                       ? res.status
                       : Status::fail(res.status.code, partPrefix(k, n) + res.status.message);
      return out;
    }
    all.add(part.vertices, part.faces, part.area, &res);
  }
  SpinResult out = all.finish(options);
  out.status = worst;
  return out;
}

} // namespace

SpinResult SpinSolver::solveParts(const Eigen::VectorXd& rho, const SpinOptions& options, const CancelToken& cancel,
                                  PartCall call) {
  const TriMesh& m = *d_->mesh;
  SpinResult failed;
  if (!d_->setup.ok()) return failed.status = d_->setup, failed;
  if (rho.size() != m.nFaces())
    return failed.status = Status::invalid("rho has " + std::to_string(rho.size()) + " values but the mesh has " +
                                           std::to_string(m.nFaces()) + " faces"),
           failed;
  const bool given = options.boundary == BoundaryCondition::Given;
  if (given && options.targetTangents.size() != static_cast<size_t>(m.nVertices()))
    return failed.status = Status::invalid("the target tangents need one entry per vertex"), failed;
  return acrossParts(m, parts_->parts, options, [&](auto& part, SpinOptions& partOptions) {
    Eigen::VectorXd r(part.faces.size());
    for (size_t i = 0; i < part.faces.size(); ++i) r[i] = rho[part.faces[i]];
    if (given) {
      partOptions.targetTangents.resize(part.vertices.size());
      for (size_t i = 0; i < part.vertices.size(); ++i)
        partOptions.targetTangents[i] = options.targetTangents[part.vertices[i]];
    }
    // A closed part ignores a boundary condition, an open one follows it.
    return call == PartCall::Preview ? part.solver->preview(r, partOptions, cancel)
                                     : part.solver->solve(r, partOptions, cancel);
  });
}

SpinResult SpinSolver::reconstructParts(const Eigen::MatrixX4d& lambda, const SpinOptions& options) {
  const TriMesh& m = *d_->mesh;
  SpinResult failed;
  if (!d_->setup.ok()) return failed.status = d_->setup, failed;
  if (lambda.rows() != m.nVertices() || !lambda.allFinite())
    return failed.status = Status::invalid("lambda needs one finite quaternion per vertex"), failed;
  return acrossParts(m, parts_->parts, options, [&](auto& part, SpinOptions& partOptions) {
    Eigen::MatrixX4d l(part.vertices.size(), 4);
    for (size_t i = 0; i < part.vertices.size(); ++i) l.row(i) = lambda.row(part.vertices[i]);
    return part.solver->reconstruct(l, partOptions);
  });
}

} // namespace spin
