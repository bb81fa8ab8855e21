// spinpaint-cli validate, the boundary figures (Sec. 7.3, 7.4): Figure 7 (a new boundary shape at rho = 0),
// Figure 16 bottom (a flat square lifted to a saddle by tilted tangents), Figure 15 (a flat shape lifted to a
// target's curvature and boundary) and Figure 17 (Willmore flow with a planar boundary: a conformal flattening).
// Each writes its input mesh, its targets (tangent file, rho, target mesh), its result, a row of
// figures_boundary.csv, and an editor script that does the same in the editor and checks the same numbers.

#include "cli.h"

#include "spin/base/atomic_write.h"
#include "spin/io/rho_source.h"
#include "spin/io/tangent_file.h"
#include "spin/mesh/geometry.h"
#include "spin/mesh/primitives.h"
#include "spin/solver/boundary_edit.h"
#include "spin/solver/projection.h"
#include "spin/solver/willmore.h"

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>

namespace spin::cli {

namespace {

// The faces of the icosahedral unit sphere (edges split in n) whose centroid passes `keep`, with only the
// vertices they use.
std::shared_ptr<TriMesh> sphereCut(int n, const std::function<bool(const Eigen::Vector3d&)>& keep, ObjModel& model) {
  Eigen::MatrixX3d V;
  Eigen::MatrixX3i F;
  icosahedralSphere(n, V, F);
  std::vector<int> index(V.rows(), -1);
  std::vector<Eigen::Vector3d> used;
  std::vector<Eigen::Vector3i> faces;
  for (int f = 0; f < F.rows(); ++f) {
    if (!keep(((V.row(F(f, 0)) + V.row(F(f, 1)) + V.row(F(f, 2))) / 3.0).transpose())) continue;
    Eigen::Vector3i face;
    for (int k = 0; k < 3; ++k) {
      int& i = index[F(f, k)];
      if (i < 0) i = static_cast<int>(used.size()), used.push_back(V.row(F(f, k)).transpose());
      face[k] = i;
    }
    faces.push_back(face);
  }
  Eigen::MatrixX3d Vc(static_cast<Eigen::Index>(used.size()), 3);
  Eigen::MatrixX3i Fc(static_cast<Eigen::Index>(faces.size()), 3);
  for (std::size_t i = 0; i < used.size(); ++i) Vc.row(static_cast<Eigen::Index>(i)) = used[i].transpose();
  for (std::size_t i = 0; i < faces.size(); ++i) Fc.row(static_cast<Eigen::Index>(i)) = faces[i].transpose();
  model = modelFromArrays(Vc, Fc);
  auto mesh = std::make_shared<TriMesh>();
  if (!buildTriMesh(model, *mesh).ok()) return nullptr;
  return mesh;
}

// The square [0,1]^2 in z = 0 (squareGrid: n x n quads split alternately).
std::shared_ptr<TriMesh> square(int n, ObjModel& model) {
  Eigen::MatrixX3d V;
  Eigen::MatrixX3i F;
  squareGrid(n, V, F);
  model = modelFromArrays(V, F);
  auto mesh = std::make_shared<TriMesh>();
  if (!buildTriMesh(model, *mesh).ok()) return nullptr;
  return mesh;
}

// The largest angle (degrees) between the new boundary edges and their targets.
double worstEdgeAngle(const TriMesh& m, const Eigen::MatrixX3d& X, const Eigen::MatrixX3d& T,
                      const std::vector<Eigen::Vector3d>& target, BoundaryTangent kind) {
  double worst = 0;
  for (const std::vector<int>& loop : m.boundaryLoops)
    for (std::size_t i = 0; i < loop.size(); ++i) {
      const int a = loop[i], b = loop[(i + 1) % loop.size()];
      const Eigen::Vector3d want = boundaryEdgeTarget((m.V.row(b) - m.V.row(a)).transpose(), T.row(a).transpose(),
                                                      target[a], T.row(b).transpose(), target[b], kind);
      const Eigen::Vector3d e = (X.row(b) - X.row(a)).transpose();
      worst = std::max(worst, std::atan2(e.cross(want).norm(), e.dot(want)) * 180 / M_PI);
    }
  return worst;
}

// The largest distance of a surface from its best-fit plane, over its radius.
double flatness(const Eigen::MatrixX3d& X) {
  const Eigen::RowVector3d c = X.colwise().mean();
  const Eigen::MatrixX3d Y = X.rowwise() - c;
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(Y, Eigen::ComputeThinV);
  const Eigen::Vector3d normal = svd.matrixV().col(2);
  return (Y * normal).cwiseAbs().maxCoeff() / Y.rowwise().norm().maxCoeff();
}

std::string number(const char* fmt, double x) {
  char s[64];
  std::snprintf(s, sizeof s, fmt, x);
  return s;
}

// `expect Q_mean` lines of an editor script: the value the CLI measured, to 1e-4.
std::string expectAround(const char* quantity, double value, double tolerance = 1e-4) {
  return std::string("expect ") + quantity + " > " + number("%.6f", value - tolerance) + "\nexpect " + quantity +
         " < " + number("%.6f", value + tolerance) + "\n";
}

struct Writer {
  const std::string& dir;
  Status status;
  void obj(const std::string& name, const ObjModel& model, const TriMesh& mesh, const Eigen::MatrixX3d& X) {
    if (!status.ok()) return;
    std::vector<Eigen::Vector3d> p = model.positions;
    for (int v = 0; v < mesh.nVertices(); ++v) p[mesh.vertexToObj[v]] = X.row(v).transpose();
    status = writeObj(dir + "/" + name, model, p);
  }
  void text(const std::string& name, const std::string& body) {
    if (status.ok()) status = writeTextAtomically(dir + "/" + name, body);
  }
  void tangents(const std::string& name, const TriMesh& mesh, const std::vector<Eigen::Vector3d>& t) {
    if (status.ok()) status = writeTangentFile(dir + "/" + name, mesh, t);
  }
  void rho(const std::string& name, const Eigen::VectorXd& r) {
    if (status.ok()) status = writeRhoFile(dir + "/" + name, r);
  }
};

} // namespace

Status validateBoundaryFigures(const std::string& dir, json& out, std::string& summary) {
  Writer w{dir, Status::success()};
  std::string csv = "figure,case,faces,boundary_edges,q_mean,q_max,worst_edge_degrees,paper_q_mean,measure,value\n";
  const auto row = [&](const char* figure, const std::string& what, int faces, const char* edges, const SpinResult& r,
                       double angle, const char* paper, const char* measure, double value) {
    csv += std::string(figure) + "," + what + "," + std::to_string(faces) + "," + edges + "," +
           number("%.6f", r.qMean) + "," + number("%.6f", r.qMax) + "," + number("%.4g", angle) + "," + paper + "," +
           measure + "," + number("%.6g", value) + "\n";
  };
  json figures = json::object();

  // Figure 7: rho = 0 and the rim's tangents turned about the normal by 20 sin(3 phi) degrees: a wavy rim.
  {
    ObjModel model;
    auto cap = sphereCut(
        24, [](const Eigen::Vector3d& c) { return c.z() > 0.2; }, model);
    if (!cap) return Status::fail(StatusCode::InternalError, "the Figure 7 cap");
    SpinSolver solver(cap);
    SpinOptions o;
    o.boundary = BoundaryCondition::Given;
    const Eigen::MatrixX3d T = solver.boundaryTangents(o.boundaryTangent), N = vertexNormals(cap->V, cap->F);
    Eigen::VectorXd twist = Eigen::VectorXd::Zero(cap->nVertices()), tilt = twist;
    for (int v = 0; v < cap->nVertices(); ++v)
      if (cap->isBoundaryVertex[v]) twist[v] = 20 * std::sin(3 * std::atan2(cap->V(v, 1), cap->V(v, 0)));
    o.targetTangents = turnedTangents(*cap, T, N, twist, tilt);
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(cap->nFaces());
    const SpinResult soft = solver.solve(zero, o);
    SpinOptions exact = o;
    exact.exactBoundaryEdges = true;
    const SpinResult ex = solver.solve(zero, exact);
    if (!soft.status.ok() || !ex.status.ok()) return soft.status.ok() ? ex.status : soft.status;
    const double aSoft = worstEdgeAngle(*cap, soft.positions, T, o.targetTangents, o.boundaryTangent);
    const double aExact = worstEdgeAngle(*cap, ex.positions, T, o.targetTangents, o.boundaryTangent);
    const double moved = (soft.positions - cap->V).rowwise().norm().maxCoeff();
    row("7", "cap rim turned 20 sin 3phi rho 0", cap->nFaces(), "soft", soft, aSoft, "1.016", "moved", moved);
    row("7", "cap rim turned 20 sin 3phi rho 0", cap->nFaces(), "exact", ex, aExact, "1.016", "moved",
        (ex.positions - cap->V).rowwise().norm().maxCoeff());
    w.obj("figure7_input.obj", model, *cap, cap->V);
    w.tangents("figure7_tangents.txt", *cap, o.targetTangents);
    w.obj("figure7.obj", model, *cap, soft.positions);
    w.text("figure7.txt", "# Figure 7 in the editor: a new boundary shape at rho = 0 (spinpaint-cli validate)\n"
                          "open figure7_input.obj\nboundary file figure7_tangents.txt\nsolve\nwait\n" +
                              expectAround("qmean", soft.qMean) + expectAround("boundary-edge-angle-max", aSoft, 0.05) +
                              "boundary edges exact\nsolve\nwait\n" + expectAround("qmean", ex.qMean) +
                              "expect boundary-edge-angle-max < 0.01\nscreenshot figure7.png\n");
    figures["figure7"] = {{"q_mean", soft.qMean},
                          {"q_max", soft.qMax},
                          {"q_mean_exact", ex.qMean},
                          {"worst_edge_degrees", aSoft},
                          {"paper_q_mean", 1.016}};
    summary += "Figure 7 Q_mean " + number("%.4f", soft.qMean) + " (paper 1.016)";
  }

  // Figure 16 bottom: a flat square, its boundary tangents tilted out of the plane by 25 sin(2 phi) degrees,
  // rho = 0: a saddle (a minimal surface without an iterative flow).
  {
    ObjModel model;
    auto sq = square(30, model);
    if (!sq) return Status::fail(StatusCode::InternalError, "the Figure 16 square");
    SpinSolver solver(sq);
    SpinOptions o;
    o.boundary = BoundaryCondition::Given;
    const Eigen::MatrixX3d T = solver.boundaryTangents(o.boundaryTangent);
    o.targetTangents.assign(sq->nVertices(), Eigen::Vector3d::Zero());
    for (int v = 0; v < sq->nVertices(); ++v)
      if (sq->isBoundaryVertex[v]) {
        const double phi = std::atan2(sq->V(v, 1) - 0.5, sq->V(v, 0) - 0.5), t = 25 * M_PI / 180 * std::sin(2 * phi);
        o.targetTangents[v] = std::cos(t) * T.row(v).transpose() + std::sin(t) * Eigen::Vector3d::UnitZ();
      }
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(sq->nFaces());
    const SpinResult r = solver.solve(zero, o);
    if (!r.status.ok()) return r.status;
    const double angle = worstEdgeAngle(*sq, r.positions, T, o.targetTangents, o.boundaryTangent);
    const double height = r.positions.col(2).maxCoeff() - r.positions.col(2).minCoeff();
    row("16 bottom", "square tilted 25 sin 2phi rho 0", sq->nFaces(), "soft", r, angle, "1.054", "height", height);
    w.obj("figure16_input.obj", model, *sq, sq->V);
    w.tangents("figure16_tangents.txt", *sq, o.targetTangents);
    w.obj("figure16.obj", model, *sq, r.positions);
    w.text("figure16.txt",
           "# Figure 16 bottom in the editor: a flat square lifted to a saddle (spinpaint-cli validate)\n"
           "open figure16_input.obj\nboundary file figure16_tangents.txt\nsolve\nwait\n" +
               expectAround("qmean", r.qMean) + "screenshot figure16.png\n");
    figures["figure16"] = {{"q_mean", r.qMean},
                           {"q_max", r.qMax},
                           {"height", height},
                           {"worst_edge_degrees", angle},
                           {"paper_q_mean", 1.054}};
    summary += ", Figure 16 " + number("%.4f", r.qMean) + " (1.054)";
  }

  // Figure 15: curvature and boundary together. A flat square and a target that lifts it (a bump) and
  // stretches it (not conformal); rho fitted to the target (Sec. 7.2) and T~ the target's boundary tangents
  // (Sec. 7.4): the closest conformal shape.
  {
    ObjModel model;
    auto sq = square(30, model);
    if (!sq) return Status::fail(StatusCode::InternalError, "the Figure 15 square");
    Eigen::MatrixX3d target = sq->V;
    for (int v = 0; v < sq->nVertices(); ++v) {
      const double x = sq->V(v, 0) - 0.5, y = sq->V(v, 1) - 0.5;
      target.row(v) << 1.25 * x, y, 0.35 * std::exp(-(x * x + y * y) / 0.06);
    }
    Eigen::MatrixX4d mu;
    Eigen::VectorXd rho;
    Status s = fitSimilarities(*sq, target, mu, rho);
    if (!s.ok()) return s;
    SpinSolver solver(sq);
    SpinOptions o;
    o.boundary = BoundaryCondition::Given;
    const Eigen::MatrixX3d T = solver.boundaryTangents(o.boundaryTangent);
    o.targetTangents = tangentsOf(*sq, target, o.boundaryTangent == BoundaryTangent::Central);
    const SpinResult r = solver.solve(rho, o);
    if (!r.status.ok()) return r.status;
    const double angle = worstEdgeAngle(*sq, r.positions, T, o.targetTangents, o.boundaryTangent);
    const double targetQ = quasiConformalStats(quasiConformalError(sq->V, target, sq->F), faceAreas(sq->V, sq->F)).mean;
    const double distance = relativeDistance(placeOnto(*sq, r.positions, target), target);
    row("15", "square lifted to a stretched bump", sq->nFaces(), "soft", r, angle, "1.011", "distance_to_target",
        distance);
    w.obj("figure15_input.obj", model, *sq, sq->V);
    w.obj("figure15_target.obj", model, *sq, target);
    w.rho("figure15_rho.txt", rho);
    w.obj("figure15.obj", model, *sq, r.positions);
    w.text("figure15.txt", "# Figure 15 in the editor: curvature and boundary from a target (spinpaint-cli validate)\n"
                           "open figure15_input.obj\nimport-rho figure15_rho.txt\n"
                           "boundary target-mesh figure15_target.obj\nsolve\nwait\n" +
                               expectAround("qmean", r.qMean) + "screenshot figure15.png\n");
    figures["figure15"] = {{"q_mean", r.qMean},           {"q_max", r.qMax},
                           {"target_q_mean", targetQ},    {"distance", distance},
                           {"worst_edge_degrees", angle}, {"paper_q_mean", 1.011}};
    summary += ", Figure 15 " + number("%.4f", r.qMean) + " (1.011; the target's own " + number("%.3f", targetQ) + ")";
  }

  // Figure 17: the conformal Willmore flow rho(t) = -t H with the boundary's tangents flattened onto the loop's
  // best-fit plane: the surface flattens, at t = 1 a conformal map onto the plane. A cap of the sphere cut by a
  // saddle (its rim goes up and down).
  {
    ObjModel model;
    auto cap = sphereCut(
        24, [](const Eigen::Vector3d& c) { return c.z() > 0.35 + 0.3 * (c.x() * c.x() - c.y() * c.y()); }, model);
    if (!cap || cap->nBoundaryLoops() != 1) return Status::fail(StatusCode::InternalError, "the Figure 17 cap");
    SpinSolver solver(cap);
    SpinOptions o;
    o.boundary = BoundaryCondition::Given;
    const Eigen::MatrixX3d T = solver.boundaryTangents(o.boundaryTangent);
    o.targetTangents = flattenedTangents(*cap, T);
    const Eigen::VectorXd H = meanCurvaturePerFace(*cap, cap->V);
    // The rim is cut along mesh edges (a staircase), its tangents turn by up to 47 degrees onto the plane: the
    // soft reconstruction leaves edges far from them (the table), the exact one meets them and flattens.
    std::string flow = "edges,t,willmore,flatness,q_mean,q_max,worst_edge_degrees\n";
    const double W0 = willmoreEnergy(*cap, cap->V), flat0 = flatness(cap->V);
    flow += "none,0," + number("%.6g", W0) + "," + number("%.6g", flat0) + ",1,1,0\n";
    SpinResult last, soft;
    double flat = 0, W = 0, angle = 0, softFlat = 0, softW = 0, softAngle = 0;
    for (const bool exact : {false, true}) {
      o.exactBoundaryEdges = exact;
      for (int k = 1; k <= 4; ++k) {
        last = solver.solve(-(0.25 * k) * H, o);
        if (!last.status.ok()) return last.status;
        flat = flatness(last.positions), W = willmoreEnergy(*cap, last.positions);
        angle = worstEdgeAngle(*cap, last.positions, T, o.targetTangents, o.boundaryTangent);
        flow += std::string(exact ? "exact," : "soft,") + number("%.2f", 0.25 * k) + "," + number("%.6g", W) + "," +
                number("%.6g", flat) + "," + number("%.6f", last.qMean) + "," + number("%.6f", last.qMax) + "," +
                number("%.4g", angle) + "\n";
        if (exact) w.obj("figure17_t" + std::to_string(25 * k) + ".obj", model, *cap, last.positions);
      }
      row("17", "saddle-cut cap flowed to t = 1 flattened boundary", cap->nFaces(), exact ? "exact" : "soft", last,
          angle, "", "flatness", flat);
      if (!exact) soft = last, softFlat = flat, softW = W, softAngle = angle;
    }
    w.text("figure17_flow.csv", flow);
    w.obj("figure17_input.obj", model, *cap, cap->V);
    w.text("figure17.txt", "# Figure 17 in the editor: Willmore flow with a planar boundary (spinpaint-cli validate)\n"
                           "open figure17_input.obj\nboundary flatten\nflow 4 0.25\nwait\n" +
                               expectAround("qmean", soft.qMean) + "expect willmore < " +
                               number("%.6g", softW * 1.01 + 1e-6) + "\nscreenshot figure17.png\n");
    figures["figure17"] = {{"q_mean", soft.qMean},
                           {"q_max", soft.qMax},
                           {"flatness", softFlat},
                           {"flatness_before", flat0},
                           {"willmore", softW},
                           {"willmore_before", W0},
                           {"worst_edge_degrees", softAngle},
                           {"exact", {{"q_mean", last.qMean}, {"flatness", flat}, {"willmore", W}}}};
    summary += ", Figure 17 flatness " + number("%.2g", flat0) + " -> " + number("%.2g", softFlat);
  }
  w.text("figures_boundary.csv", csv);
  if (!w.status.ok()) return w.status;
  out["boundary_figures"] = figures;
  out["figures_boundary"] = dir + "/figures_boundary.csv";
  return Status::success();
}

} // namespace spin::cli
