// Projection of an arbitrary deformation onto a spin transformation (Sec. 7.2, Figures 21 and 22).

#include "spin/mesh/geometry.h"
#include "spin/mesh/primitives.h"
#include "spin/solver/projection.h"
#include "test_util.h"

#include <Eigen/Geometry>

namespace spin {
namespace {

std::shared_ptr<TriMesh> barMesh(Eigen::MatrixX3d& V) {
  Eigen::MatrixX3i F;
  cubeSphere(16, V, F);
  V.col(0) *= 3.0; // a rounded bar along x
  auto m = std::make_shared<TriMesh>();
  EXPECT_TRUE(buildTriMesh(V, F, *m).ok());
  return m;
}

TEST(Projection, AConformalTargetComesBackAsItself) {
  Eigen::MatrixX3d V;
  auto bar = barMesh(V);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.8, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Eigen::MatrixX3d target = (2.0 * V * R.transpose()).rowwise() + Eigen::RowVector3d(1, 2, 3);
  for (EigenVariant v : {EigenVariant::Generalized, EigenVariant::Standard}) {
    SpinOptions o;
    o.variant = v;
    const ProjectionResult p = projectDeformation(bar, target, 0.0, o);
    ASSERT_TRUE(p.status.ok()) << p.status.message;
    EXPECT_LT(p.distance, 1e-9) << variantName(v);
    EXPECT_LT(p.qMean - 1.0, 1e-9);
    EXPECT_LT(p.rho.cwiseAbs().maxCoeff(), 1e-8); // a similarity needs no change of curvature
  }
}

// Figure 22: a bent bar. The least-squares reconstruction from the best-fit similarities stays close but sheared;
// the spin transformation is far more conformal; the blend trades one for the other (Figure 21).
TEST(Projection, ABentBarIsMoreConformalThanLeastSquaresAndTheBlendTradesOff) {
  Eigen::MatrixX3d V;
  auto bar = barMesh(V);
  const double R = 2.0;
  Eigen::MatrixX3d bent = V;
  for (int i = 0; i < V.rows(); ++i) {
    bent(i, 0) = (R - V(i, 1)) * std::sin(V(i, 0) / R);
    bent(i, 1) = R - (R - V(i, 1)) * std::cos(V(i, 0) / R);
  }
  SpinOptions o;
  o.variant = EigenVariant::Generalized; // the paper found Eq. 6 more robust here
  const ProjectionResult spin = projectDeformation(bar, bent, 0.0, o);
  const ProjectionResult half = projectDeformation(bar, bent, 0.5, o);
  const ProjectionResult ls = leastSquaresFromSimilarities(bar, bent);
  ASSERT_TRUE(spin.status.ok() && half.status.ok() && ls.status.ok()) << spin.status.message;
  std::printf("  Q_mean: spin %.4f, blend 0.5 %.4f, least squares %.4f; distance %.3f, %.3f, %.3f\n", spin.qMean,
              half.qMean, ls.qMean, spin.distance, half.distance, ls.distance);
  EXPECT_LT(spin.qMean - 1.0, 0.25 * (ls.qMean - 1.0));
  EXPECT_LT(spin.qMean, half.qMean);
  EXPECT_LT(half.qMean, ls.qMean);
  EXPECT_GT(spin.distance, half.distance);
  EXPECT_GT(half.distance, ls.distance);
  const ProjectionResult one = projectDeformation(bar, bent, 1.0, o); // blend 1 is the least-squares result
  EXPECT_NEAR(one.qMean, ls.qMean, 1e-9);
  EXPECT_EQ(projectDeformation(bar, bent, 1.5, o).status.code, StatusCode::InvalidInput);
  EXPECT_EQ(projectDeformation(bar, bent.topRows(10), 0.0, o).status.code, StatusCode::InvalidInput);
}

} // namespace
} // namespace spin
