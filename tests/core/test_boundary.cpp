// Boundary conditions (Sec. 4.3, 5.7) and boundary prescription (Sec. 7.4).

#include "spin/mesh/geometry.h"
#include "spin/mesh/primitives.h"
#include "spin/solver/spin_solver.h"
#include "test_util.h"

namespace spin {
namespace {

std::shared_ptr<TriMesh> capMesh() {
  return test::capMesh(24, 0.2);
}

Eigen::VectorXd capBump(const TriMesh& m, double amplitude) {
  Eigen::VectorXd rho(m.nFaces());
  for (int f = 0; f < m.nFaces(); ++f) {
    const Eigen::Vector3d c = ((m.V.row(m.F(f, 0)) + m.V.row(m.F(f, 1)) + m.V.row(m.F(f, 2))) / 3.0).transpose();
    rho[f] = amplitude * std::exp(-(c - Eigen::Vector3d(0.3, 0, 0.95)).squaredNorm() / 0.05);
  }
  return rho;
}

// The largest angle (degrees) between a new boundary edge and the prescribed tangent at its start.
double worstBoundaryAngle(const TriMesh& m, const Eigen::MatrixX3d& positions, const Eigen::MatrixX3d& target) {
  double worst = 0;
  for (const auto& loop : m.boundaryLoops)
    for (size_t i = 0; i < loop.size(); ++i) {
      const int a = loop[i], b = loop[(i + 1) % loop.size()];
      const Eigen::Vector3d e = (positions.row(b) - positions.row(a)).transpose().normalized();
      worst = std::max(worst, std::acos(std::min(1.0, e.dot(target.row(a).transpose().normalized()))) * 180 / M_PI);
    }
  return worst;
}

TEST(Boundary, KeptTangentsAndZeroRhoGiveBackTheInput) {
  auto cap = capMesh();
  SpinSolver solver(cap);
  SpinOptions o;
  o.boundary = BoundaryCondition::Keep;
  const SpinResult r = solver.solve(Eigen::VectorXd::Zero(cap->nFaces()), o);
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  EXPECT_LT((r.positions - cap->V).rowwise().norm().maxCoeff(), 1e-8);
}

// With the free boundary a bump on the cap is far from conformal and turns the boundary wildly (the smallest
// eigenvalue is not isolated); kept tangents make it conformal and the boundary follows its old directions.
TEST(Boundary, KeptTangentsMakeABumpOnACapConformal) {
  auto cap = capMesh();
  SpinSolver solver(cap);
  const Eigen::VectorXd rho = capBump(*cap, 5.0);
  SpinOptions free, keep, soft;
  free.placement = keep.placement = soft.placement = Placement::Unit; // no rotation: angles are comparable
  keep.boundary = soft.boundary = BoundaryCondition::Keep;
  keep.boundaryTangent = soft.boundaryTangent = BoundaryTangent::Outgoing; // the paper's tangent (Sec. 7.4)
  keep.exactBoundaryEdges = true;
  soft.exactBoundaryEdges = false;
  const SpinResult rf = solver.solve(rho, free), rk = solver.solve(rho, keep), rs = solver.solve(rho, soft);
  ASSERT_TRUE(rf.status.ok() && rk.status.ok() && rs.status.ok()) << rk.status.message;
  const Eigen::MatrixX3d T = solver.boundaryTangents();
  const double angleFree = worstBoundaryAngle(*cap, rf.positions, T),
               angleKeep = worstBoundaryAngle(*cap, rk.positions, T),
               angleSoft = worstBoundaryAngle(*cap, rs.positions, T);
  std::printf("  free: Q_mean %.4f, worst boundary angle %.2f deg; keep: Q_mean %.4f, %.5f deg; soft edges: Q_mean "
              "%.4f, %.2f deg\n",
              rf.qMean, angleFree, rk.qMean, angleKeep, rs.qMean, angleSoft);
  EXPECT_TRUE(rk.converged);
  // Every boundary edge parallel to its prescribed tangent (the constrained reconstruction), and far more
  // conformal than the free boundary.
  EXPECT_LT(angleKeep, 0.01);
  EXPECT_LT(rk.qMean, 1.06);
  EXPECT_LT(rk.qMean - 1.0, 0.6 * (rf.qMean - 1.0));
  EXPECT_LT(rk.poissonResidual, 1e-9); // of the constrained (KKT) system
  // Soft edges (the plain Poisson solve): more conformal still, the edges within a few degrees (Eq. 8 mixes the
  // two ends of an edge, whose lambdas are prescribed at the vertices).
  EXPECT_LT(rs.qMean, 1.04);
  EXPECT_LT(rs.qMean - 1.0, 0.5 * (rf.qMean - 1.0));
  EXPECT_LT(angleSoft, 10.0);
  EXPECT_LT(angleSoft, 0.2 * angleFree);
}

// A live preview under a boundary condition is the constrained surface, not the free boundary's (a preview that
// stepped with the free problem's factor and reconstruction would show that surface, and so would the editor's
// drag).
// While rho stays (a drag of the targets) the preview's solves are exact for the new targets (the boundary's
// Schur complement): 2 steps land within 1e-5 of the converged surface. After a change of rho (painting) they
// are preconditioned by the last factor: closer with every step, and the boundary edges meet their targets.
TEST(Boundary, APreviewUnderABoundaryConditionIsTheConstrainedSurface) {
  auto cap = capMesh();
  SpinSolver solver(cap);
  SpinOptions free, keep;
  free.placement = keep.placement = Placement::Unit;
  keep.boundary = BoundaryCondition::Keep;
  keep.boundaryTangent = BoundaryTangent::Outgoing;
  keep.exactBoundaryEdges = true;
  const Eigen::VectorXd first = capBump(*cap, 3.0), second = capBump(*cap, 5.0);
  const double radius = cap->V.rowwise().norm().maxCoeff();
  ASSERT_TRUE(solver.solve(first, free).status.ok()); // a free factor and lambda: what a preview would reuse
  const SpinResult freePreview = solver.preview(second, free);
  const SpinResult converged = SpinSolver(cap).solve(second, keep);
  ASSERT_TRUE(converged.status.ok());
  // A change of rho: each preview step brings the surface closer.
  double last = HUGE_VAL;
  for (int steps : {1, 2, 4, 8}) {
    ASSERT_TRUE(solver.solve(first, keep).status.ok());
    SpinOptions o = keep;
    o.previewIterations = steps;
    const SpinResult preview = solver.preview(second, o);
    ASSERT_TRUE(preview.status.ok()) << preview.status.message;
    EXPECT_TRUE(preview.preview);
    const double error = (preview.positions - converged.positions).rowwise().norm().maxCoeff() / radius;
    std::printf("  preview after a change of rho, %d steps: %.2e of the radius from the converged surface\n", steps,
                error);
    EXPECT_LT(error, 0.6 * last);
    last = error;
    EXPECT_LT(worstBoundaryAngle(*cap, preview.positions, solver.boundaryTangents()), 0.01);
    EXPECT_GT((preview.positions - freePreview.positions).rowwise().norm().maxCoeff(), 1e-2 * radius);
  }
  EXPECT_LT(last, 1e-3);
  // A change of the targets at the same rho (a drag): exact solves, 2 steps.
  const Eigen::MatrixX3d T = solver.boundaryTangents(BoundaryTangent::Outgoing);
  const Eigen::MatrixX3d N = vertexNormals(cap->V, cap->F);
  ASSERT_TRUE(solver.solve(second, keep).status.ok());
  SpinOptions turned = keep;
  turned.boundary = BoundaryCondition::Given;
  turned.targetTangents.assign(cap->nVertices(), Eigen::Vector3d::Zero());
  for (int v = 0; v < cap->nVertices(); ++v)
    if (cap->isBoundaryVertex[v]) {
      const double a = 10 * M_PI / 180 * std::sin(3 * std::atan2(cap->V(v, 1), cap->V(v, 0)));
      const Eigen::Vector3d t = T.row(v).transpose(), n = N.row(v).transpose().normalized();
      turned.targetTangents[v] = std::cos(a) * t + std::sin(a) * n.cross(t);
    }
  const SpinResult dragged = solver.preview(second, turned);
  ASSERT_TRUE(dragged.status.ok()) << dragged.status.message;
  const SpinResult target = SpinSolver(cap).solve(second, turned);
  ASSERT_TRUE(target.status.ok());
  const double dragError = (dragged.positions - target.positions).rowwise().norm().maxCoeff() / radius;
  std::printf("  preview of new targets at the same rho: %.2e of the radius\n", dragError);
  EXPECT_LT(dragError, 1e-5);
  EXPECT_GT((target.positions - converged.positions).rowwise().norm().maxCoeff(), 1e-2 * radius); // it moved
  // A converged solve after the preview is the fresh solver's surface (the kept analyses fit every matrix).
  const SpinResult again = solver.solve(second, turned);
  ASSERT_TRUE(again.status.ok());
  EXPECT_LT((again.positions - target.positions).rowwise().norm().maxCoeff(), 1e-6 * radius);
}

// The two routes of a boundary solve, the boundary's Schur complement (the default) and a factor of the reduced
// matrix (beyond 1200 boundary vertices), give the same surface, and the same previews after a drag.
TEST(Boundary, TheSchurRouteAndTheReducedFactorAgree) {
  auto cap = capMesh();
  SpinSolver schur(cap), reduced(cap);
  reduced.setBoundarySchurLimit(0);
  SpinOptions o;
  o.boundary = BoundaryCondition::Rotate;
  const Eigen::VectorXd rho = capBump(*cap, 4.0);
  const double radius = cap->V.rowwise().norm().maxCoeff();
  for (double degrees : {0.0, 6.0, 12.0}) {
    o.rotateDegrees = degrees;
    const SpinResult a = degrees == 0 ? schur.solve(rho, o) : schur.preview(rho, o);
    const SpinResult b = degrees == 0 ? reduced.solve(rho, o) : reduced.preview(rho, o);
    ASSERT_TRUE(a.status.ok() && b.status.ok()) << a.status.message << b.status.message;
    const SpinResult c = SpinSolver(cap).solve(rho, o);
    ASSERT_TRUE(c.status.ok());
    EXPECT_LT((a.positions - c.positions).rowwise().norm().maxCoeff(), 1e-5 * radius) << degrees;
    // The reduced factor's preview is preconditioned by the factor of the old targets: near, not exact.
    const double tolerance = degrees == 0 ? 1e-6 : 5e-2;
    EXPECT_LT((b.positions - c.positions).rowwise().norm().maxCoeff(), tolerance * radius) << degrees;
  }
  o.rotateDegrees = 12;
  const SpinResult a = schur.solve(rho, o), b = reduced.solve(rho, o);
  ASSERT_TRUE(a.status.ok() && b.status.ok());
  EXPECT_LT((a.positions - b.positions).rowwise().norm().maxCoeff(), 1e-6 * radius);
  EXPECT_NEAR(a.qMean, b.qMean, 1e-8);
}

// Figure 16, bottom: a flat square with new boundary tangents (tilted out of the plane by 25 sin 2phi degrees)
// and rho = 0 becomes a saddle, conformally.
TEST(Boundary, GivenTangentsLiftAFlatSquareIntoASaddle) {
  auto disk = test::diskMesh(30);
  SpinSolver solver(disk);
  const Eigen::MatrixX3d T = solver.boundaryTangents();
  SpinOptions o;
  o.boundary = BoundaryCondition::Given;
  o.boundaryTangent = BoundaryTangent::Outgoing;
  o.exactBoundaryEdges = true;
  o.targetTangents.assign(disk->nVertices(), Eigen::Vector3d::Zero());
  for (int v = 0; v < disk->nVertices(); ++v)
    if (disk->isBoundaryVertex[v]) {
      const double phi = std::atan2(disk->V(v, 1) - 0.5, disk->V(v, 0) - 0.5);
      const double tilt = 25 * M_PI / 180 * std::sin(2 * phi);
      o.targetTangents[v] = std::cos(tilt) * T.row(v).transpose() + std::sin(tilt) * Eigen::Vector3d::UnitZ();
    }
  const SpinResult r = solver.solve(Eigen::VectorXd::Zero(disk->nFaces()), o);
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  const double height = r.positions.col(2).maxCoeff() - r.positions.col(2).minCoeff();
  std::printf("  saddle: height %.3f, Q_mean %.4f, Q_max %.4f\n", height, r.qMean, r.qMax);
  EXPECT_GT(height, 0.1);
  EXPECT_LT(r.qMean, 1.054); // the paper's figure: 1.054
  Eigen::MatrixX3d target(disk->nVertices(), 3);
  for (int v = 0; v < disk->nVertices(); ++v) target.row(v) = o.targetTangents[v].transpose();
  const double angle = worstBoundaryAngle(*disk, r.positions, target);
  std::printf("  saddle: worst boundary edge %.2e deg from its tangent\n", angle);
  EXPECT_LT(angle, 0.01); // in the output frame too: the placement does not rotate under a boundary condition
  // Reversed tangents (T~ = -T, where the rotation axis is not defined by T x T~) on the flat square: the square
  // turned by 180 degrees in its plane, still flat and conformal.
  SpinOptions reversed;
  reversed.boundary = BoundaryCondition::Given;
  reversed.boundaryTangent = BoundaryTangent::Outgoing;
  reversed.exactBoundaryEdges = true;
  reversed.targetTangents.assign(disk->nVertices(), Eigen::Vector3d::Zero());
  for (int v = 0; v < disk->nVertices(); ++v) reversed.targetTangents[v] = -T.row(v).transpose();
  const SpinResult flipped = solver.solve(Eigen::VectorXd::Zero(disk->nFaces()), reversed);
  ASSERT_TRUE(flipped.status.ok()) << flipped.status.message;
  EXPECT_LT(flipped.qMean - 1.0, 1e-6);
  EXPECT_LT(flipped.positions.col(2).cwiseAbs().maxCoeff(), 1e-6);
  // Bad tangents get a clear error.
  o.targetTangents[disk->boundaryLoops[0][0]] = Eigen::Vector3d::Zero();
  EXPECT_EQ(solver.solve(Eigen::VectorXd::Zero(disk->nFaces()), o).status.code, StatusCode::InvalidInput);
  o.targetTangents.resize(3);
  EXPECT_EQ(solver.solve(Eigen::VectorXd::Zero(disk->nFaces()), o).status.code, StatusCode::InvalidInput);
}

} // namespace
} // namespace spin

namespace spin {
namespace {
// Figure 7: rho = 0 and a new boundary shape — the rim's tangents turned about the normal by 20 sin(3 phi)
// degrees, a wavy rim (a uniform turn would make the rim climb and never close) — and the surface follows
// conformally.
TEST(Boundary, ANewBoundaryShapeKeepsTheSurfaceConformal) {
  auto cap = capMesh();
  SpinSolver solver(cap);
  const Eigen::MatrixX3d T = solver.boundaryTangents();
  const Eigen::MatrixX3d N = vertexNormals(cap->V, cap->F);
  SpinOptions o;
  o.boundary = BoundaryCondition::Given;
  o.boundaryTangent = BoundaryTangent::Outgoing;
  o.exactBoundaryEdges = true;
  o.targetTangents.assign(cap->nVertices(), Eigen::Vector3d::Zero());
  for (int v = 0; v < cap->nVertices(); ++v) {
    if (!cap->isBoundaryVertex[v]) continue;
    const double a = 20 * M_PI / 180 * std::sin(3 * std::atan2(cap->V(v, 1), cap->V(v, 0)));
    const Eigen::Vector3d t = T.row(v).transpose(), n = N.row(v).transpose();
    o.targetTangents[v] = std::cos(a) * t + std::sin(a) * n.cross(t);
  }
  const SpinResult r = solver.solve(Eigen::VectorXd::Zero(cap->nFaces()), o);
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  std::printf("  rotated rim: Q_mean %.4f, Q_max %.4f, moved %.3f\n", r.qMean, r.qMax,
              similarityAlignedError(r.positions, cap->V));
  EXPECT_LE(r.qMean, 1.05);
  EXPECT_GT(similarityAlignedError(r.positions, cap->V), 0.02); // the shape did change
  Eigen::MatrixX3d target(cap->nVertices(), 3);
  for (int v = 0; v < cap->nVertices(); ++v) target.row(v) = o.targetTangents[v].transpose();
  EXPECT_LT(worstBoundaryAngle(*cap, r.positions, target), 0.01);
}
} // namespace
} // namespace spin

namespace spin {
namespace {

/// The largest angle (degrees) between the new boundary's tangents, as `kind` defines them, and their targets.
double worstTangentAngle(const TriMesh& m, const Eigen::MatrixX3d& positions, const Eigen::MatrixX3d& target,
                         BoundaryTangent kind) {
  double worst = 0;
  for (const auto& loop : m.boundaryLoops)
    for (size_t i = 0; i < loop.size(); ++i) {
      const int v = loop[i], next = loop[(i + 1) % loop.size()], before = loop[(i + loop.size() - 1) % loop.size()];
      const int from = kind == BoundaryTangent::Central ? before : v;
      const Eigen::Vector3d e = (positions.row(next) - positions.row(from)).transpose().normalized();
      worst = std::max(worst, std::acos(std::min(1.0, e.dot(target.row(v).transpose().normalized()))) * 180 / M_PI);
    }
  return worst;
}

/// The largest angle (degrees) between the new boundary edges and their targets (boundaryEdgeTarget).
double worstEdgeAngle(const TriMesh& m, const Eigen::MatrixX3d& positions, const Eigen::MatrixX3d& T,
                      const Eigen::MatrixX3d& target, BoundaryTangent kind) {
  double worst = 0;
  for (const auto& loop : m.boundaryLoops)
    for (size_t i = 0; i < loop.size(); ++i) {
      const int a = loop[i], b = loop[(i + 1) % loop.size()];
      const Eigen::Vector3d want =
          boundaryEdgeTarget((m.V.row(b) - m.V.row(a)).transpose(), T.row(a).transpose(), target.row(a).transpose(),
                             T.row(b).transpose(), target.row(b).transpose(), kind);
      const Eigen::Vector3d e = (positions.row(b) - positions.row(a)).transpose();
      worst = std::max(worst, std::atan2(e.cross(want).norm(), e.dot(want)) * 180 / M_PI);
    }
  return worst;
}

// The central tangent (the chord from the previous to the next boundary vertex) is more conformal than the
// outgoing edge: with kept tangents and the bump, soft edges, Q_mean 1.0171 against 1.0267 (measured); and with
// exact edges (each boundary edge along its old direction turned by its ends' mean turn) the new edges meet their
// targets, Q_mean 1.0191.
TEST(Boundary, CentralTangentsAreMoreConformalThanOutgoingEdges) {
  auto cap = capMesh();
  SpinSolver solver(cap);
  const Eigen::VectorXd rho = capBump(*cap, 5.0);
  SpinOptions central, outgoing, exact;
  central.placement = outgoing.placement = exact.placement = Placement::Unit;
  central.boundary = outgoing.boundary = exact.boundary = BoundaryCondition::Keep;
  outgoing.boundaryTangent = BoundaryTangent::Outgoing;
  exact.exactBoundaryEdges = true; // central, the default tangent
  const SpinResult rc = solver.solve(rho, central), ro = solver.solve(rho, outgoing), re = solver.solve(rho, exact);
  ASSERT_TRUE(rc.status.ok() && ro.status.ok() && re.status.ok());
  std::printf("  kept tangents, soft: central Q_mean %.4f, outgoing %.4f; exact central %.4f (Q_max %.3f)\n", rc.qMean,
              ro.qMean, re.qMean, re.qMax);
  EXPECT_LT(rc.qMean - 1.0, 0.8 * (ro.qMean - 1.0));
  EXPECT_LT(re.qMean, ro.qMean);
  const Eigen::MatrixX3d T = solver.boundaryTangents(BoundaryTangent::Central);
  EXPECT_LT(worstEdgeAngle(*cap, re.positions, T, T, BoundaryTangent::Central), 0.01);
  // Kept tangents' edge targets are the old edges themselves.
  EXPECT_LT(worstEdgeAngle(*cap, cap->V, T, T, BoundaryTangent::Central), 1e-9);
  EXPECT_TRUE(std::isinf(re.boundaryEdgeWeight)); // exactly, no compromise needed
  EXPECT_LT(worstTangentAngle(*cap, rc.positions, T, BoundaryTangent::Central), 10.0);
}

// No degenerate triangle with a boundary condition: every tangent turned by up to 45 degrees (targets a curved
// rim cannot close; the exact constraints once folded edges there, Q_max 116 on a coarse cap at 20 degrees), on
// the cap and on a flat square (where a turn is a rigid rotation), in every mode.
TEST(Boundary, NoDegenerateTriangleForTurnsUpTo45Degrees) {
  for (auto mesh : {capMesh(), test::diskMesh(24)}) {
    SpinSolver solver(mesh);
    for (double degrees : {10.0, 20.0, 30.0, 45.0})
      for (int mode = 0; mode < 3; ++mode) {
        SpinOptions o;
        o.boundary = BoundaryCondition::Rotate;
        o.rotateDegrees = degrees;
        o.exactBoundaryEdges = mode > 0;
        if (mode == 2) o.boundaryTangent = BoundaryTangent::Outgoing;
        const SpinResult r = solver.solve(Eigen::VectorXd::Zero(mesh->nFaces()), o);
        ASSERT_TRUE(r.status.ok()) << r.status.message;
        EXPECT_LT(r.qMax, 5.0) << degrees << " degrees, mode " << mode
                               << (mesh->nVertices() < 700 ? " square" : " cap");
      }
  }
}

} // namespace
} // namespace spin
