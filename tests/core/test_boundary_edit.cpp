// Editing boundary tangents: handles interpolated along the loops, the twist/tilt frames, flattening, tangents of
// a second immersion, and the tangent file round trip.

#include "spin/io/tangent_file.h"
#include "spin/mesh/geometry.h"
#include "spin/solver/boundary_edit.h"
#include "spin/solver/spin_solver.h"
#include "test_util.h"

#include <filesystem>
#include <fstream>

namespace spin {
namespace {

double degreesBetween(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b)) * 180 / M_PI;
}

// The arc length from the loop's first vertex to each of its vertices.
std::vector<double> arcLength(const TriMesh& m, const std::vector<int>& loop) {
  std::vector<double> s(loop.size() + 1, 0.0);
  for (size_t i = 0; i < loop.size(); ++i)
    s[i + 1] = s[i] + (m.V.row(loop[(i + 1) % loop.size()]) - m.V.row(loop[i])).norm();
  return s;
}

TEST(BoundaryEdit, HandlesAreExactAtTheirVerticesAndPeriodicAlongTheLoop) {
  auto cap = test::capMesh();
  const std::vector<int>& loop = cap->boundaryLoops[0];
  const int n = static_cast<int>(loop.size());
  ASSERT_GT(n, 20);
  Eigen::VectorXd twist, tilt;
  // No handle: the tangents are kept (zero turns everywhere).
  interpolateHandles(*cap, {}, twist, tilt);
  EXPECT_EQ(twist.cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(tilt.cwiseAbs().maxCoeff(), 0.0);
  // One handle: the whole loop turns alike.
  interpolateHandles(*cap, {{loop[3], 12.0, -7.0}}, twist, tilt);
  for (int v : loop) {
    EXPECT_DOUBLE_EQ(twist[v], 12.0);
    EXPECT_DOUBLE_EQ(tilt[v], -7.0);
  }
  // Three handles, one near the loop's start and one near its end, so a stretch wraps around the seam.
  const std::vector<BoundaryHandle> handles = {
      {loop[2], 30.0, 0.0}, {loop[n / 2], -10.0, 20.0}, {loop[n - 3], 5.0, -15.0}};
  interpolateHandles(*cap, handles, twist, tilt);
  for (const BoundaryHandle& h : handles) {
    EXPECT_DOUBLE_EQ(twist[h.vertex], h.twistDegrees);
    EXPECT_DOUBLE_EQ(tilt[h.vertex], h.tiltDegrees);
  }
  // Within each stretch the angle stays between its two handles' values (a blend, no overshoot) — including
  // the stretch that wraps from loop[n - 3] over the seam to loop[2].
  auto inStretch = [&](int i, int from, int to) { return from < to ? (i >= from && i <= to) : (i >= from || i <= to); };
  const int at[3] = {2, n / 2, n - 3};
  for (int k = 0; k < 3; ++k) {
    const BoundaryHandle &a = handles[k], &b = handles[(k + 1) % 3];
    for (int i = 0; i < n; ++i)
      if (inStretch(i, at[k], at[(k + 1) % 3])) {
        EXPECT_GE(twist[loop[i]], std::min(a.twistDegrees, b.twistDegrees) - 1e-12) << i;
        EXPECT_LE(twist[loop[i]], std::max(a.twistDegrees, b.twistDegrees) + 1e-12) << i;
        EXPECT_GE(tilt[loop[i]], std::min(a.tiltDegrees, b.tiltDegrees) - 1e-12) << i;
        EXPECT_LE(tilt[loop[i]], std::max(a.tiltDegrees, b.tiltDegrees) + 1e-12) << i;
      }
  }
  // Continuous with a bounded slope everywhere, across the seam too: a cosine ease over a stretch of length L
  // changes by at most (pi / 2) |b - a| / L per unit of arc length.
  const std::vector<double> s = arcLength(*cap, loop);
  const double length = s[n];
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    const double ds = s[i + 1] - s[i];
    double worstSlope = 0;
    for (int k = 0; k < 3; ++k) {
      double span = s[at[(k + 1) % 3]] - s[at[k]];
      if (span <= 0) span += length;
      worstSlope =
          std::max(worstSlope, M_PI / 2 * std::abs(handles[(k + 1) % 3].twistDegrees - handles[k].twistDegrees) / span);
    }
    EXPECT_LE(std::abs(twist[loop[j]] - twist[loop[i]]), worstSlope * ds * 1.0001 + 1e-12) << i;
  }
  // The blend is by arc length: halfway along a stretch (by length) the angle is the handles' mean.
  const int i0 = at[0], i1 = at[1];
  int mid = i0;
  for (int i = i0; i <= i1; ++i)
    if (std::abs(s[i] - 0.5 * (s[i0] + s[i1])) < std::abs(s[mid] - 0.5 * (s[i0] + s[i1]))) mid = i;
  const double stepAtMid = (s[mid + 1] - s[mid]) * M_PI / 2 * 40 / (s[i1] - s[i0]);
  EXPECT_NEAR(twist[loop[mid]], 10.0, stepAtMid);
  // A handle off the boundary is ignored.
  int interior = 0;
  while (cap->isBoundaryVertex[interior]) ++interior;
  interpolateHandles(*cap, {{interior, 50.0, 50.0}}, twist, tilt);
  EXPECT_EQ(twist.cwiseAbs().maxCoeff(), 0.0);
}

TEST(BoundaryEdit, TwistTurnsWithinTheSurfaceAndTiltLeavesIt) {
  auto cap = test::capMesh();
  SpinSolver solver(cap);
  const Eigen::MatrixX3d T = solver.boundaryTangents(BoundaryTangent::Central);
  const Eigen::MatrixX3d N = vertexNormals(cap->V, cap->F);
  const int nV = cap->nVertices();
  for (const auto& [tw, ti] : std::vector<std::pair<double, double>>{{90, 0}, {0, 90}, {30, 0}, {0, -40}, {25, 35}}) {
    const std::vector<Eigen::Vector3d> out =
        turnedTangents(*cap, T, N, Eigen::VectorXd::Constant(nV, tw), Eigen::VectorXd::Constant(nV, ti));
    for (int v : cap->boundaryLoops[0]) {
      const Eigen::Vector3d t = T.row(v).transpose(), n = N.row(v).transpose().normalized();
      const Eigen::Vector3d t0 = (t - t.dot(n) * n).normalized(), b = n.cross(t0);
      const Eigen::Vector3d& o = out[v];
      EXPECT_NEAR(o.norm(), 1.0, 1e-12);
      // In the frame (T, B, N): T~ = cos(tilt) (cos(twist) T + sin(twist) B) + sin(tilt) N.
      const double a = tw * M_PI / 180, c = ti * M_PI / 180;
      const Eigen::Vector3d expected = std::cos(c) * (std::cos(a) * t0 + std::sin(a) * b) + std::sin(c) * n;
      EXPECT_LT(degreesBetween(o, expected), 1.0) << tw << " " << ti; // T is within a few degrees of the tangent plane
      // The twist keeps T's (small) normal component; the tilt then turns towards N in the plane of N and T.
      const double along = t.dot(n);
      EXPECT_NEAR(o.dot(n), along * std::cos(c) + std::sqrt(1 - along * along) * std::sin(c), 1e-9);
    }
  }
  // Zero turns give T back exactly.
  const std::vector<Eigen::Vector3d> same =
      turnedTangents(*cap, T, N, Eigen::VectorXd::Zero(nV), Eigen::VectorXd::Zero(nV));
  for (int v : cap->boundaryLoops[0]) EXPECT_LT((same[v] - T.row(v).transpose()).norm(), 1e-14);
}

TEST(BoundaryEdit, FlattenedTangentsLieInTheLoopsBestFitPlane) {
  auto cap = test::capMesh();
  // A wavy rim: lift the boundary by 0.05 sin(3 phi) so it is no longer planar.
  Eigen::MatrixX3d X = cap->V;
  for (int v : cap->boundaryLoops[0]) X(v, 2) += 0.05 * std::sin(3 * std::atan2(X(v, 1), X(v, 0)));
  const std::vector<Eigen::Vector3d> T = tangentsOf(*cap, X, true);
  Eigen::MatrixX3d Tm(cap->nVertices(), 3);
  for (int v = 0; v < cap->nVertices(); ++v) Tm.row(v) = T[v].transpose();
  TriMesh wavy = *cap;
  wavy.V = X;
  const std::vector<Eigen::Vector3d> flat = flattenedTangents(wavy, Tm);
  // All in one plane: the flattened tangents of the loop have rank 2, and that plane is the rim's mean plane,
  // horizontal up to the sampling of the rim (a few degrees).
  const std::vector<int>& loop = cap->boundaryLoops[0];
  Eigen::MatrixX3d stacked(static_cast<Eigen::Index>(loop.size()), 3);
  for (size_t i = 0; i < loop.size(); ++i) stacked.row(static_cast<Eigen::Index>(i)) = flat[loop[i]].transpose();
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(stacked, Eigen::ComputeThinV);
  EXPECT_LT(svd.singularValues()[2], 1e-9);
  const Eigen::Vector3d normal = svd.matrixV().col(2);
  EXPECT_LT(
      std::min(degreesBetween(normal, Eigen::Vector3d::UnitZ()), degreesBetween(-normal, Eigen::Vector3d::UnitZ())),
      2.0);
  double rise = 0;
  for (int v : loop) {
    // Each is its tangent projected onto the plane, normalised.
    const Eigen::Vector3d projected = (T[v] - T[v].dot(normal) * normal).normalized();
    EXPECT_LT((flat[v] - projected).norm(), 1e-9);
    rise = std::max(rise, std::abs(T[v].z()));
  }
  EXPECT_GT(rise, 0.1); // the wavy rim's tangents did climb
  for (int v = 0; v < cap->nVertices(); ++v)
    if (!cap->isBoundaryVertex[v]) {
      EXPECT_EQ(flat[v].norm(), 0.0);
    }
}

TEST(BoundaryEdit, TangentsOfTheSameImmersionAreTheSolversTangents) {
  auto disk = test::diskMesh(12);
  SpinSolver solver(disk);
  for (const bool central : {true, false}) {
    const Eigen::MatrixX3d T = solver.boundaryTangents(central ? BoundaryTangent::Central : BoundaryTangent::Outgoing);
    const std::vector<Eigen::Vector3d> ours = tangentsOf(*disk, disk->V, central);
    for (int v = 0; v < disk->nVertices(); ++v) EXPECT_LT((ours[v] - T.row(v).transpose()).norm(), 1e-12) << v;
  }
}

TEST(BoundaryEdit, NearestBoundaryVertex) {
  auto disk = test::diskMesh(10);
  const int v = nearestBoundaryVertex(*disk, Eigen::Vector3d(0.52, 0.45, 0.3)); // above the middle: a tie-free
  EXPECT_TRUE(disk->isBoundaryVertex[v]);
  const int corner = nearestBoundaryVertex(*disk, Eigen::Vector3d(1.2, 1.1, 0));
  EXPECT_NEAR(disk->V(corner, 0), 1.0, 1e-12);
  EXPECT_NEAR(disk->V(corner, 1), 1.0, 1e-12);
  auto sphere = test::sphereMesh(3);
  EXPECT_EQ(nearestBoundaryVertex(*sphere, Eigen::Vector3d::Zero()), -1);
}

TEST(BoundaryEdit, TangentFileRoundTrip) {
  auto cap = test::capMesh();
  const Eigen::MatrixX3d X = cap->V * 1.3;
  const std::vector<Eigen::Vector3d> T = tangentsOf(*cap, X.rowwise() + Eigen::RowVector3d(0.1, 0, 0), true);
  Eigen::MatrixX3d N = vertexNormals(cap->V, cap->F);
  Eigen::VectorXd twist, tilt;
  interpolateHandles(*cap, {{cap->boundaryLoops[0][0], 20, 10}, {cap->boundaryLoops[0][30], -20, 0}}, twist, tilt);
  Eigen::MatrixX3d Tm(cap->nVertices(), 3);
  for (int v = 0; v < cap->nVertices(); ++v) Tm.row(v) = T[v].transpose();
  const std::vector<Eigen::Vector3d> target = turnedTangents(*cap, Tm, N, twist, tilt);
  const std::string dir = test::tmpDir("tangent_file");
  const std::string path = dir + "/t.txt";
  ASSERT_TRUE(writeTangentFile(path, *cap, target).ok());
  std::vector<Eigen::Vector3d> back;
  ASSERT_TRUE(readTangentFile(path, *cap, Eigen::MatrixX3d::Zero(cap->nVertices(), 3), back).ok());
  for (int v : cap->boundaryLoops[0]) EXPECT_LT((back[v] - target[v]).norm(), 1e-15);
  // Huge and tiny components (a norm that overflows) still give a unit tangent (found by fuzz_tangent_file).
  const int first = cap->boundaryLoops[0][0];
  std::ofstream(dir + "/huge.txt") << cap->vertexToObj[first] + 1 << " 1e300 -1e-300 0\n";
  ASSERT_TRUE(readTangentFile(dir + "/huge.txt", *cap, Eigen::MatrixX3d::Zero(cap->nVertices(), 3), back).ok());
  EXPECT_LT((back[first] - Eigen::Vector3d::UnitX()).norm(), 1e-15);
  std::filesystem::remove(dir + "/huge.txt");
  // A zero tangent is refused and the file already there is untouched.
  std::vector<Eigen::Vector3d> bad = target;
  bad[cap->boundaryLoops[0][5]] = Eigen::Vector3d::Zero();
  const auto before = std::filesystem::file_size(path);
  const Status s = writeTangentFile(path, *cap, bad);
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message.find("zero"), std::string::npos) << s.message;
  EXPECT_EQ(std::filesystem::file_size(path), before);
  EXPECT_FALSE(writeTangentFile(dir + "/missing/folder/t.txt", *cap, target).ok());
  size_t files = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir)) ++files;
  EXPECT_EQ(files, 1u); // no temporary file left behind
}

// A spec's targets: T without a base or turns (keep), the whole-loop offsets added to the handles' angles, and
// a base turned in its own frame; the spec's equality sees every field.
TEST(BoundaryEdit, ASpecsTargetsTurnItsBase) {
  auto cap = test::capMesh();
  SpinSolver solver(cap);
  const Eigen::MatrixX3d T = solver.boundaryTangents(BoundaryTangent::Central);
  const Eigen::MatrixX3d N = vertexNormals(cap->V, cap->F);
  const std::vector<int>& loop = cap->boundaryLoops[0];
  BoundarySpec spec;
  spec.active = true;
  EXPECT_TRUE(spec.keepsTangents());
  std::vector<Eigen::Vector3d> t = boundaryTargets(*cap, spec, T, N);
  for (int v : loop) EXPECT_LT((t[v] - T.row(v).transpose()).norm(), 1e-14);
  // A handle at 10 degrees plus a twist of all by 5: 15 degrees everywhere (one handle is constant).
  spec.handles = {{loop[4], 10, 0}};
  spec.twistAll = 5;
  EXPECT_FALSE(spec.keepsTangents());
  t = boundaryTargets(*cap, spec, T, N);
  const Eigen::VectorXd fifteen = Eigen::VectorXd::Constant(cap->nVertices(), 15);
  const std::vector<Eigen::Vector3d> expected =
      turnedTangents(*cap, T, N, fifteen, Eigen::VectorXd::Zero(cap->nVertices()));
  for (int v : loop) EXPECT_LT((t[v] - expected[v]).norm(), 1e-12);
  // A base (here the reversed tangents) is what the turns act on.
  auto reversed = std::make_shared<std::vector<Eigen::Vector3d>>(cap->nVertices(), Eigen::Vector3d::Zero());
  for (int v : loop) (*reversed)[v] = -T.row(v).transpose();
  spec.base = reversed;
  spec.handles.clear();
  spec.twistAll = 0;
  spec.tiltAll = 30;
  t = boundaryTargets(*cap, spec, T, N);
  for (int v : loop) {
    EXPECT_NEAR(degreesBetween(t[v], -T.row(v).transpose()), 30.0, 1e-9);
    EXPECT_GT(t[v].dot(N.row(v).normalized()), 0.4); // towards N: sin 30 plus the small normal part of -T
  }
  BoundarySpec other = spec;
  EXPECT_TRUE(other == spec);
  other.handles.push_back({loop[0], 0, 0});
  EXPECT_TRUE(other != spec);
  other = spec;
  other.base.reset();
  EXPECT_TRUE(other != spec);
  other = spec;
  other.active = false;
  EXPECT_TRUE(other != spec);
  EXPECT_FALSE(other.keepsTangents());
}

// A handle's twist drives a real boundary solve: the new boundary edges follow the interpolated targets (exact
// edges) and no rim triangle degenerates.
TEST(BoundaryEdit, AHandleTwistIsSolvedConformally) {
  auto cap = test::capMesh();
  SpinSolver solver(cap);
  const Eigen::MatrixX3d T = solver.boundaryTangents(BoundaryTangent::Central);
  const Eigen::MatrixX3d N = vertexNormals(cap->V, cap->F);
  const std::vector<int>& loop = cap->boundaryLoops[0];
  Eigen::VectorXd twist, tilt;
  interpolateHandles(*cap, {{loop[0], 15, 0}, {loop[loop.size() / 3], -15, 10}, {loop[2 * loop.size() / 3], 0, -10}},
                     twist, tilt);
  SpinOptions o;
  o.boundary = BoundaryCondition::Given;
  o.targetTangents = turnedTangents(*cap, T, N, twist, tilt);
  o.exactBoundaryEdges = true;
  const SpinResult r = solver.solve(Eigen::VectorXd::Zero(cap->nFaces()), o);
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  std::printf("  handles on the cap: Q_mean %.4f Q_max %.3f, edge weight %g\n", r.qMean, r.qMax, r.boundaryEdgeWeight);
  EXPECT_LT(r.qMax, 5.0);
  EXPECT_LT(r.qMean, 1.1);
  // The surface moved: the targets are not the old tangents.
  EXPECT_GT((r.positions - cap->V).rowwise().norm().maxCoeff(), 1e-2);
}

} // namespace
} // namespace spin
