// The BVH gives exactly the hits of the brute-force ray cast, before and after a refit to new positions.

#include "spin/bvh.h"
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

} // namespace
} // namespace spin
