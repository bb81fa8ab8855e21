// Picking and brushing rho: ray casts, falloffs, every brush mode, and regions that follow the surface.

#include "spin/editing/brush.h"
#include "spin/solver/rho_filters.h"
#include "test_util.h"

#include <random>

namespace spin {
namespace {

TEST(Brush, RaycastHitsTheNearestFrontFace) {
  auto sphere = test::sphereMesh(12);
  const Ray down{{0.05, 0.02, 5}, {0, 0, -1}};
  const SurfaceHit h = raycast(sphere->V, sphere->F, down);
  ASSERT_TRUE(h.hit);
  EXPECT_NEAR(h.point.z(), 1.0, 0.01); // the top of the unit sphere, not the bottom
  EXPECT_NEAR(h.t, 4.0, 0.01);
  const Eigen::Vector3d fromBary = h.barycentric[0] * sphere->V.row(sphere->F(h.face, 0)).transpose() +
                                   h.barycentric[1] * sphere->V.row(sphere->F(h.face, 1)).transpose() +
                                   h.barycentric[2] * sphere->V.row(sphere->F(h.face, 2)).transpose();
  EXPECT_LT((fromBary - h.point).norm(), 1e-12);
  // From inside, every face looks away: only with back faces allowed is there a hit.
  const Ray up{{0, 0, 0}, {0, 0, 1}};
  EXPECT_FALSE(raycast(sphere->V, sphere->F, up).hit);
  EXPECT_TRUE(raycast(sphere->V, sphere->F, up, false).hit);
  EXPECT_FALSE(raycast(sphere->V, sphere->F, Ray{{0, 0, 5}, {0, 0, 1}}).hit); // pointing away
}

TEST(Brush, FalloffsAreMonotone) {
  for (Falloff f : {Falloff::Smooth, Falloff::Linear, Falloff::Sharp}) {
    EXPECT_DOUBLE_EQ(falloffWeight(f, 0), 1.0);
    EXPECT_NEAR(falloffWeight(f, 1), 0.0, 1e-15);
    for (double s = 0; s < 1; s += 0.1) EXPECT_GE(falloffWeight(f, s), falloffWeight(f, s + 0.1));
  }
  EXPECT_EQ(falloffWeight(Falloff::Constant, 0.7), 1.0);
}

TEST(Brush, ModesChangeRhoInsideTheRadiusOnly) {
  auto sphere = test::sphereMesh(16);
  BrushPainter painter(*sphere);
  const SurfaceHit h = raycast(sphere->V, sphere->F, Ray{{0, 0, 5}, {0, 0, -1}});
  ASSERT_TRUE(h.hit);
  Brush brush;
  brush.radius = 0.4;
  brush.strength = 1.0;
  Eigen::VectorXd rho = Eigen::VectorXd::Zero(sphere->nFaces());
  const std::vector<int> changed = painter.dab(h, brush, rho);
  ASSERT_GT(changed.size(), 10u);
  for (int f = 0; f < sphere->nFaces(); ++f) {
    const Eigen::Vector3d c =
        ((sphere->V.row(sphere->F(f, 0)) + sphere->V.row(sphere->F(f, 1)) + sphere->V.row(sphere->F(f, 2))) / 3.0)
            .transpose();
    const double d = (c - h.point).norm();
    if (d > brush.radius) {
      EXPECT_EQ(rho[f], 0.0) << f;
    } else if (d < 0.5 * brush.radius) {
      EXPECT_GT(rho[f], 0.4) << f; // the smooth falloff is 0.5 at half the radius
    }
    EXPECT_LE(rho[f], 1.0);
  }
  EXPECT_NEAR(rho[h.face], 1.0, 0.05);
  // Lower undoes Raise exactly.
  Eigen::VectorXd back = rho;
  brush.mode = BrushMode::Lower;
  painter.dab(h, brush, back);
  EXPECT_LT(back.cwiseAbs().maxCoeff(), 1e-15);
  // Set pulls towards the value, erase towards 0, by the weight.
  Eigen::VectorXd set = Eigen::VectorXd::Constant(sphere->nFaces(), 2.0);
  brush.mode = BrushMode::Set;
  brush.value = -1.0;
  painter.dab(h, brush, set);
  EXPECT_NEAR(set[h.face], -1.0, 0.15); // the hit face's centroid is a little off the hit point
  Eigen::VectorXd erased = Eigen::VectorXd::Constant(sphere->nFaces(), 2.0);
  brush.mode = BrushMode::Erase;
  painter.dab(h, brush, erased);
  EXPECT_NEAR(erased[h.face], 0.0, 0.1);
  EXPECT_EQ(erased.maxCoeff(), 2.0); // outside the radius untouched
  // Smooth lowers the spread of a noisy rho in the brushed region.
  Eigen::VectorXd noisy(sphere->nFaces());
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> uniform(0, 1);
  for (int f = 0; f < noisy.size(); ++f) noisy[f] = uniform(rng);
  Eigen::VectorXd smoothed = noisy;
  brush.mode = BrushMode::Smooth;
  const std::vector<int> region = painter.dab(h, brush, smoothed);
  double before = 0, after = 0;
  for (int f : region) {
    for (int g : region) before += (noisy[f] - noisy[g]) * (noisy[f] - noisy[g]);
    for (int g : region) after += (smoothed[f] - smoothed[g]) * (smoothed[f] - smoothed[g]);
  }
  EXPECT_LT(after, 0.7 * before);
}

// A flattened sphere: its top and bottom sheets are 0.02 apart. A dab on the top must not leak to the bottom,
// although the bottom is well within the radius in space.
// Smooth and Sharpen apply the heat low-pass locally: a constant stays constant, nothing outside the brush
// changes, the Dirichlet energy falls (smooth) or rises (sharpen), and deep inside the brush the result is the
// surface-wide low-pass of rho_filters.h for the same time, (radius / 4)^2.
TEST(Brush, SmoothAndSharpenAreTheHeatFiltersUnderTheBrush) {
  const auto mesh = test::sphereMesh(24);
  BrushPainter painter(*mesh);
  Brush brush;
  brush.radius = 0.6;
  brush.strength = 1.0;
  brush.falloff = Falloff::Constant;
  const Eigen::Vector3d centre(0, 0, 1);
  for (BrushMode mode : {BrushMode::Smooth, BrushMode::Sharpen}) {
    brush.mode = mode;
    Eigen::VectorXd constant = Eigen::VectorXd::Constant(mesh->nFaces(), 0.75);
    painter.dabAt(centre, -1, brush, constant);
    EXPECT_LT((constant.array() - 0.75).abs().maxCoeff(), 1e-12) << brushModeName(mode);
  }
  // rho: smooth large-scale variation plus face-scale noise.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> noise(-0.5, 0.5);
  Eigen::VectorXd rho(mesh->nFaces());
  Eigen::MatrixX3d centroid(mesh->nFaces(), 3);
  for (int f = 0; f < mesh->nFaces(); ++f) {
    centroid.row(f) = (mesh->V.row(mesh->F(f, 0)) + mesh->V.row(mesh->F(f, 1)) + mesh->V.row(mesh->F(f, 2))) / 3;
    rho[f] = std::sin(3 * centroid(f, 0)) + noise(rng);
  }
  const auto regionEnergy = [&](const Eigen::VectorXd& r) { return dirichletEnergy(*mesh, r); };
  Eigen::VectorXd smoothed = rho, sharpened = rho;
  brush.mode = BrushMode::Smooth;
  const std::vector<int> changed = painter.dabAt(centre, -1, brush, smoothed);
  brush.mode = BrushMode::Sharpen;
  painter.dabAt(centre, -1, brush, sharpened);
  EXPECT_GT(changed.size(), 50u);
  for (int f = 0; f < mesh->nFaces(); ++f)
    if ((centroid.row(f).transpose() - centre).norm() > brush.radius) {
      EXPECT_EQ(smoothed[f], rho[f]);
      EXPECT_EQ(sharpened[f], rho[f]);
    }
  EXPECT_LT(regionEnergy(smoothed), regionEnergy(rho));
  EXPECT_GT(regionEnergy(sharpened), regionEnergy(rho));
  // Inside the brush the noise goes (smooth) or grows (sharpen); the large-scale part stays.
  const auto noiseRms = [&](const Eigen::VectorXd& r) {
    double sum = 0;
    int n = 0;
    for (int f = 0; f < mesh->nFaces(); ++f)
      if ((centroid.row(f).transpose() - centre).norm() < 0.8 * brush.radius)
        sum += std::pow(r[f] - std::sin(3 * centroid(f, 0)), 2), ++n;
    return std::sqrt(sum / n);
  };
  EXPECT_LT(noiseRms(smoothed), 0.4 * noiseRms(rho));
  EXPECT_GT(noiseRms(sharpened), 1.5 * noiseRms(rho));
  // Near the centre, the surface-wide low-pass: the change agrees within a fifth of its size.
  RhoFilter filter(*mesh);
  Eigen::VectorXd low;
  ASSERT_TRUE(filter.lowPass(rho, 0.0625 * brush.radius * brush.radius, low).ok());
  double error = 0, size = 0;
  for (int f = 0; f < mesh->nFaces(); ++f)
    if ((centroid.row(f).transpose() - centre).norm() < 0.25 * brush.radius) {
      error += std::pow(smoothed[f] - low[f], 2);
      size += std::pow(low[f] - rho[f], 2);
    }
  ASSERT_GT(size, 0.0);
  EXPECT_LT(std::sqrt(error / size), 0.2);
}

// The mask modes paint towards 1 and back to 0, within [0, 1].
TEST(Brush, MaskModesPaintWeightsInTheUnitInterval) {
  const auto mesh = test::sphereMesh(12);
  BrushPainter painter(*mesh);
  Brush brush;
  brush.radius = 0.5;
  brush.strength = 0.7;
  brush.mode = BrushMode::Mask;
  Eigen::VectorXd mask = Eigen::VectorXd::Zero(mesh->nFaces());
  for (int i = 0; i < 5; ++i) painter.dabAt(Eigen::Vector3d(1, 0, 0), -1, brush, mask);
  EXPECT_GT(mask.maxCoeff(), 0.99);
  EXPECT_LE(mask.maxCoeff(), 1.0);
  EXPECT_GE(mask.minCoeff(), 0.0);
  brush.mode = BrushMode::Unmask;
  brush.strength = 1.0;
  brush.falloff = Falloff::Constant;
  painter.dabAt(Eigen::Vector3d(1, 0, 0), -1, brush, mask);
  EXPECT_EQ(mask.maxCoeff(), 0.0);
  BrushMode parsed;
  for (BrushMode m : {BrushMode::Raise, BrushMode::Sharpen, BrushMode::Mask, BrushMode::Unmask})
    EXPECT_TRUE(parseBrushMode(brushModeName(m), parsed) && parsed == m);
  EXPECT_FALSE(parseBrushMode("sideways", parsed));
}

TEST(Brush, TheRegionFollowsTheSurface) {
  auto sphere = test::sphereMesh(16);
  TriMesh flat;
  Eigen::MatrixX3d V = sphere->V;
  V.col(2) *= 0.01;
  ASSERT_TRUE(buildTriMesh(V, sphere->F, flat).ok());
  BrushPainter painter(flat);
  const SurfaceHit h = raycast(flat.V, flat.F, Ray{{0, 0, 5}, {0, 0, -1}});
  ASSERT_TRUE(h.hit);
  Brush brush;
  brush.radius = 0.3;
  Eigen::VectorXd rho = Eigen::VectorXd::Zero(flat.nFaces());
  painter.dab(h, brush, rho);
  int top = 0, bottom = 0;
  for (int f = 0; f < flat.nFaces(); ++f) {
    if (rho[f] == 0) continue;
    const double z = flat.V(flat.F(f, 0), 2) + flat.V(flat.F(f, 1), 2) + flat.V(flat.F(f, 2), 2);
    (z > 0 ? top : bottom)++;
  }
  EXPECT_GT(top, 5);
  EXPECT_EQ(bottom, 0);
  // A hit on the deformed surface (a ray cast on deformed positions: the disk doubled in size and lifted into a
  // bowl) paints around the original point with the hit's barycentric coordinates, not around the deformed point.
  Eigen::MatrixX3d D = 2.0 * flat.V;
  D.col(2) += 0.5 * (D.col(0).array().square() + D.col(1).array().square()).matrix();
  const SurfaceHit onDeformed = raycast(D, flat.F, Ray{{0.3, 0.2, 5}, {0, 0, -1}});
  ASSERT_TRUE(onDeformed.hit);
  ASSERT_GT(onDeformed.point.z(), 0.05); // on the bowl, not the flat disk
  Eigen::Vector3d original = Eigen::Vector3d::Zero();
  for (int k = 0; k < 3; ++k)
    original += onDeformed.barycentric[k] * flat.V.row(flat.F(onDeformed.face, k)).transpose();
  EXPECT_NEAR(original.x(), 0.15, 1e-6); // half the deformed x, y
  EXPECT_NEAR(original.y(), 0.10, 1e-6);
  Eigen::VectorXd viaHit = Eigen::VectorXd::Zero(flat.nFaces()), viaPoint = viaHit, atDeformedPoint = viaHit;
  painter.dab(onDeformed, brush, viaHit);
  painter.dabAt(original, onDeformed.face, brush, viaPoint);
  painter.dabAt(onDeformed.point, -1, brush, atDeformedPoint);
  EXPECT_GT((viaHit.array() != 0).count(), 5);
  EXPECT_LT((viaHit - viaPoint).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_GT((viaHit - atDeformedPoint).cwiseAbs().maxCoeff(), 0.1); // the deformed point is elsewhere on the original
}

// A dab costs its region, not the mesh (a dense grid of the centroids would be 632^3 cells at 800k faces, see
// docs/decisions.md, "The mirror's grid"): on cube spheres of 100k and 1M faces, with the radius scaled so that
// the region holds the same number of faces, a dab examines about as much, with the mirror off and on, the first
// dab included.
TEST(Brush, ADabCostsItsRegionNotTheMesh) {
  struct Cost {
    std::size_t work = 0, changed = 0;
    double bytesPerFace = 0;
  };
  const auto costs = [](int n, bool mirror) {
    auto mesh = test::cubeSphereMesh(n);
    BrushPainter painter(*mesh);
    Brush brush;
    brush.radius = 0.1 * 91.0 / n; // the same share of the surface on both meshes
    brush.mirror[0] = mirror;
    Eigen::VectorXd rho = Eigen::VectorXd::Zero(mesh->nFaces());
    const SurfaceHit hit = raycast(mesh->V, mesh->F, Ray{{0.3, 0.4, 5}, {0, 0, -1}});
    EXPECT_TRUE(hit.hit);
    Cost c;
    for (int k = 0; k < 3; ++k) { // the first dab and two more
      c.changed = painter.dab(hit, brush, rho).size();
      c.work = std::max(c.work, painter.lastDabWork());
    }
    // A stroke's dabs between cursor samples find their face by the grid (no hit face).
    EXPECT_EQ(painter.dabAt(painter.originalPoint(hit), -1, brush, rho).size(), c.changed);
    c.work = std::max(c.work, painter.lastDabWork());
    c.bytesPerFace = static_cast<double>(painter.memoryBytes()) / mesh->nFaces();
    return c;
  };
  for (bool mirror : {false, true}) {
    const Cost small = costs(91, mirror), large = costs(289, mirror); // 99k and 1.0M faces
    std::printf("  mirror %s: 99k faces: %zu faces changed, work %zu, %.0f bytes a face; 1.0M faces: %zu, work %zu, "
                "%.0f bytes a face\n",
                mirror ? "on" : "off", small.changed, small.work, small.bytesPerFace, large.changed, large.work,
                large.bytesPerFace);
    EXPECT_GT(small.changed, 50u);
    EXPECT_LT(large.changed, 2 * small.changed);
    EXPECT_LT(large.work, 2 * small.work);
    EXPECT_LT(large.bytesPerFace, 1.25 * small.bytesPerFace); // a dense grid grows like sqrt(F) a face
  }
}

// The nearest face of a point far from every face (a mirror image inside a model, the centre of a sphere here)
// is the true nearest, found with work of at most about two passes over the faces: the shell search walked
// (2r+1)^3 cells per shell, ~10^9 steps for the centre of a 1M-face sphere.
TEST(Brush, TheNearestFaceOfAFarPointCostsAtMostTheMesh) {
  auto mesh = test::cubeSphereMesh(91); // 99k faces
  BrushPainter painter(*mesh);
  Eigen::MatrixX3d centroids(mesh->nFaces(), 3);
  for (int f = 0; f < mesh->nFaces(); ++f)
    centroids.row(f) = (mesh->V.row(mesh->F(f, 0)) + mesh->V.row(mesh->F(f, 1)) + mesh->V.row(mesh->F(f, 2))) / 3.0;
  Brush brush;
  brush.radius = 0.05;
  brush.mirror[0] = true;
  Eigen::VectorXd rho = Eigen::VectorXd::Zero(mesh->nFaces());
  for (const Eigen::Vector3d& p :
       {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0.1, -0.2, 0.3), Eigen::Vector3d(0.9, 0.1, 0)}) {
    const int f = painter.nearestFace(p);
    ASSERT_GE(f, 0);
    Eigen::Index brute = 0;
    const double bestD = (centroids.rowwise() - p.transpose()).rowwise().squaredNorm().minCoeff(&brute);
    EXPECT_NEAR((centroids.row(f).transpose() - p).squaredNorm(), bestD, 1e-15);
    // Through a dab: a point inside the sphere, and its mirror image (also inside).
    painter.dabAt(p, -1, brush, rho);
    EXPECT_LT(painter.lastDabWork(), 4u * static_cast<std::size_t>(mesh->nFaces()) + 20000u) << p.transpose();
  }
}

// Symmetry: a dab with the x mirror paints the mirror image too, with the same values on mirrored faces.
TEST(Brush, MirroredDabsPaintBothSides) {
  auto sphere = test::sphereMesh(16);
  BrushPainter painter(*sphere);
  const SurfaceHit h = raycast(sphere->V, sphere->F, Ray{{5, 0.3, 0.2}, {-1, 0, 0}});
  ASSERT_TRUE(h.hit);
  Brush brush;
  brush.radius = 0.3;
  brush.mirror[0] = true;
  Eigen::VectorXd rho = Eigen::VectorXd::Zero(sphere->nFaces());
  painter.dab(h, brush, rho);
  double left = 0, right = 0;
  for (int f = 0; f < sphere->nFaces(); ++f) {
    const double x = sphere->V(sphere->F(f, 0), 0) + sphere->V(sphere->F(f, 1), 0) + sphere->V(sphere->F(f, 2), 0);
    (x > 0 ? right : left) += rho[f];
  }
  EXPECT_GT(right, 1.0);
  EXPECT_NEAR(left, right, 0.05 * right); // the icosahedral sphere is symmetric across x = 0
  // nearestFace finds the face of a point on the surface.
  EXPECT_EQ(painter.nearestFace(h.point), h.face);
}

// Stroke spacing: however the cursor samples fall along a path, the dabs sit one step apart along it.
TEST(Brush, StrokeSpacerPlacesDabsOneStepApart) {
  StrokeSpacer spacer;
  const double step = 0.1;
  std::vector<Eigen::Vector3d> dabs;
  // Irregular samples along the x axis from 0 to 1.03: tiny moves, then a jump over several steps.
  for (double x : {0.0, 0.01, 0.02, 0.05, 0.31, 0.32, 0.33, 0.9, 1.03}) {
    const std::vector<Eigen::Vector3d> d = spacer.next(Eigen::Vector3d(x, 0, 0), step);
    dabs.insert(dabs.end(), d.begin(), d.end());
  }
  ASSERT_EQ(dabs.size(), 11u); // 0, 0.1, ..., 1.0
  for (size_t i = 0; i < dabs.size(); ++i) EXPECT_NEAR(dabs[i].x(), 0.1 * static_cast<double>(i), 1e-12);
  // The spacing follows the path, not the straight line: a turn keeps the step along both legs.
  spacer.reset();
  dabs.clear();
  for (const Eigen::Vector3d& p :
       {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0.25, 0, 0), Eigen::Vector3d(0.25, 0.25, 0)}) {
    const std::vector<Eigen::Vector3d> d = spacer.next(p, step);
    dabs.insert(dabs.end(), d.begin(), d.end());
  }
  ASSERT_EQ(dabs.size(), 5u); // path lengths 0, 0.1, 0.2, 0.3, 0.4
  EXPECT_NEAR((dabs[3] - Eigen::Vector3d(0.25, 0.05, 0)).norm(), 0, 1e-12);
  EXPECT_TRUE(spacer.next(Eigen::Vector3d(1, 1, 1), 0).empty()); // a zero step places nothing
}

// A dab at a point off the face list (a spaced dab between samples) paints like a dab from a ray hit there.
TEST(Brush, DabAtAPointMatchesTheDabOfAHit) {
  auto sphere = test::sphereMesh(16);
  BrushPainter painter(*sphere);
  const SurfaceHit h = raycast(sphere->V, sphere->F, Ray{{0.2, 0.1, 5}, {0, 0, -1}});
  ASSERT_TRUE(h.hit);
  Brush brush;
  brush.radius = 0.25;
  Eigen::VectorXd a = Eigen::VectorXd::Zero(sphere->nFaces()), b = a;
  painter.dab(h, brush, a);
  painter.dabAt(painter.originalPoint(h), -1, brush, b);
  EXPECT_GT(a.sum(), 0.1);
  EXPECT_EQ(a, b);
}

// Snapping: the closest point of a triangle in each Voronoi region, and points off a sphere land on it.
TEST(Brush, SnapFindsTheClosestSurfacePoint) {
  const Eigen::Vector3d a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);
  EXPECT_TRUE(closestPointOnTriangle({0.2, 0.3, 5}, a, b, c).isApprox(Eigen::Vector3d(0.2, 0.3, 0)));
  EXPECT_TRUE(closestPointOnTriangle({-1, -1, 0}, a, b, c).isApprox(a));
  EXPECT_TRUE(closestPointOnTriangle({2, -0.5, 1}, a, b, c).isApprox(b));
  EXPECT_TRUE(closestPointOnTriangle({0.5, -2, 0}, a, b, c).isApprox(Eigen::Vector3d(0.5, 0, 0)));
  EXPECT_TRUE(closestPointOnTriangle({1, 1, 0}, a, b, c).isApprox(Eigen::Vector3d(0.5, 0.5, 0)));
  auto sphere = test::sphereMesh(16);
  BrushPainter painter(*sphere);
  for (const Eigen::Vector3d& p :
       {Eigen::Vector3d(0.3, 0.4, 0.87), Eigen::Vector3d(1.1, 0.05, 0), Eigen::Vector3d(0, -0.95, 0.1)}) {
    int face = -1;
    const Eigen::Vector3d q = painter.snap(p, &face);
    ASSERT_GE(face, 0);
    EXPECT_NEAR(q.norm(), 1.0, 0.01);                                      // on the (inscribed) sphere
    EXPECT_LT((q - p.normalized()).norm(), 0.02 + std::abs(p.norm() - 1)); // under the point
  }
}

} // namespace
} // namespace spin
