// The BVH gives exactly the hits of the brute-force ray cast, before and after a refit to new positions.

#include "spin/mesh/bvh.h"
#include "test_util.h"

#include <gtest/gtest.h>

#include <random>

namespace spin {
namespace {

void expectSameHits(const TriangleBvh& bvh, const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, int rays,
                    unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  int hits = 0;
  for (int i = 0; i < rays; ++i) {
    Ray ray;
    ray.origin = Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized() * 4.0;
    const Eigen::Vector3d aim(0.8 * u(rng), 0.8 * u(rng), 0.8 * u(rng));
    ray.direction = (aim - ray.origin) * (0.5 + std::abs(u(rng)));
    for (bool front : {true, false}) {
      const SurfaceHit a = raycast(V, F, ray, front), b = bvh.raycast(ray, front);
      ASSERT_EQ(a.hit, b.hit) << "ray " << i;
      if (!a.hit) continue;
      ++hits;
      EXPECT_EQ(a.face, b.face) << "ray " << i;
      EXPECT_EQ(a.t, b.t);
      EXPECT_EQ(a.barycentric, b.barycentric);
    }
  }
  EXPECT_GT(hits, rays / 2); // most rays aim at the surface
}

TEST(Bvh, HitsAreThoseOfTheBruteForceCast) {
  auto sphere = test::sphereMesh(24);
  TriangleBvh bvh(sphere->V, sphere->F);
  EXPECT_EQ(bvh.nFaces(), sphere->nFaces());
  expectSameHits(bvh, sphere->V, sphere->F, 300, 1);
  // A ray along an axis (zero direction components: the slab test's 0 * inf case) and one that misses.
  Ray axis{{0, 0, 5}, {0, 0, -1}};
  EXPECT_EQ(bvh.raycast(axis).face, raycast(sphere->V, sphere->F, axis).face);
  EXPECT_TRUE(bvh.raycast(axis).hit);
  EXPECT_FALSE(bvh.raycast(Ray{{0, 0, 5}, {0, 0, 1}}).hit);
}

TEST(Bvh, RefitFollowsNewPositions) {
  auto sphere = test::sphereMesh(24);
  TriangleBvh bvh(sphere->V, sphere->F);
  // A bumpy, stretched, shifted copy: the same faces at other places.
  Eigen::MatrixX3d W = sphere->V;
  for (int v = 0; v < W.rows(); ++v) {
    const double bump = 1.0 + 0.3 * std::sin(5 * W(v, 0)) * std::cos(3 * W(v, 1));
    W.row(v) = (W.row(v) * bump).cwiseProduct(Eigen::RowVector3d(1.4, 0.7, 1.0)) + Eigen::RowVector3d(0.2, 0, -0.1);
  }
  bvh.refit(W);
  expectSameHits(bvh, W, sphere->F, 300, 2);
}

// The nearest point is the brute-force nearest over every face, for points inside, on and outside the surface,
// with and without a (far) hint face; its barycentric coordinates give the point back.
TEST(Bvh, NearestPointsAreThoseOfTheBruteForceSearch) {
  auto sphere = test::sphereMesh(16);
  const Eigen::MatrixX3d& V = sphere->V;
  const Eigen::MatrixX3i& F = sphere->F;
  TriangleBvh bvh(V, F);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < 300; ++i) {
    const Eigen::Vector3d p = Eigen::Vector3d(u(rng), u(rng), u(rng)) * (i % 3 == 0 ? 0.5 : i % 3 == 1 ? 1.0 : 2.5);
    double best = 1e300;
    for (int f = 0; f < F.rows(); ++f)
      best =
          std::min(best, (closestPointOnTriangle(p, V.row(F(f, 0)), V.row(F(f, 1)), V.row(F(f, 2))) - p).squaredNorm());
    for (int hint : {-1, 0, static_cast<int>(F.rows()) - 1}) {
      double d2 = -1;
      const SurfaceHit h = bvh.nearest(p, hint, &d2);
      ASSERT_TRUE(h.hit);
      EXPECT_NEAR(d2, best, 1e-14) << "point " << i;
      EXPECT_NEAR((h.point - p).squaredNorm(), d2, 1e-14);
      const Eigen::Vector3d back = h.barycentric[0] * V.row(F(h.face, 0)).transpose() +
                                   h.barycentric[1] * V.row(F(h.face, 1)).transpose() +
                                   h.barycentric[2] * V.row(F(h.face, 2)).transpose();
      EXPECT_LT((back - h.point).norm(), 1e-12);
      EXPECT_GE(h.barycentric.minCoeff(), 0.0);
      EXPECT_NEAR(h.barycentric.sum(), 1.0, 1e-12);
    }
  }
}

} // namespace
} // namespace spin
