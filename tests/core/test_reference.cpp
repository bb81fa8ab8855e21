// Parity with SpinXForm v0.1, the paper's research code, on its own example (../shared/reference): the
// spinxform variant reproduces its output to the file's rounding; the default variant is converged and no
// less conformal.

#include "spin/io/obj_io.h"
#include "spin/io/rho_source.h"
#include "spin/mesh/geometry.h"
#include "spin/mesh/tri_mesh.h"
#include "spin/solver/spin_solver.h"

#include <gtest/gtest.h>

#include <filesystem>

namespace spin {
namespace {

const std::string kDir = std::string(SPIN_SHARED_DIR) + "/reference/spinxform-bumpy";

class SpinXFormReference : public ::testing::Test {
protected:
  void SetUp() override {
    if (!std::filesystem::exists(kDir + "/sphere.obj"))
      GTEST_SKIP() << "SpinXForm reference data not found at " << kDir << " (it lives beside the project)";
    ObjModel model, refModel;
    mesh_ = std::make_shared<TriMesh>();
    Status s = loadMesh(kDir + "/sphere.obj", model, *mesh_);
    ASSERT_TRUE(s.ok()) << s.message;
    TriMesh refMesh;
    s = loadMesh(kDir + "/reference_solution.obj", refModel, refMesh);
    ASSERT_TRUE(s.ok()) << s.message;
    ASSERT_EQ(refMesh.nVertices(), mesh_->nVertices());
    ASSERT_EQ(refMesh.F, mesh_->F);
    reference_ = refMesh.V;
    GrayImage image;
    s = loadGrayImage(kDir + "/bumpy.tga", image);
    ASSERT_TRUE(s.ok()) << s.message;
    s = rhoFromImage(*mesh_, image, 5.0, rho_);
    ASSERT_TRUE(s.ok()) << s.message;
  }
  std::shared_ptr<TriMesh> mesh_;
  Eigen::MatrixX3d reference_;
  Eigen::VectorXd rho_;
};

TEST_F(SpinXFormReference, SpinXFormVariantReproducesItsOutput) {
  SpinSolver solver(mesh_);
  SpinOptions o;
  o.variant = EigenVariant::SpinXForm;
  o.placement = Placement::Unit;
  const SpinResult r = solver.solve(rho_, o);
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  const double maxError = (r.positions - reference_).rowwise().norm().maxCoeff();
  std::printf("  spinxform variant: max vertex error %.3g, Q_mean %.5f, residual %.3g\n", maxError, r.qMean,
              r.eigenResidual);
  EXPECT_LE(maxError, 2e-6);
}

TEST_F(SpinXFormReference, DefaultVariantIsCloseAndNoLessConformal) {
  SpinSolver solver(mesh_);
  SpinOptions o;
  o.placement = Placement::Unit;
  const SpinResult r = solver.solve(rho_, o);
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  EXPECT_TRUE(r.converged);
  const Eigen::VectorXd distance = (r.positions - reference_).rowwise().norm();
  const double maxError = distance.maxCoeff();
  const double rmsError = std::sqrt(distance.squaredNorm() / distance.size());
  const QuasiConformalStats refQ =
      quasiConformalStats(quasiConformalError(mesh_->V, reference_, mesh_->F), faceAreas(mesh_->V, mesh_->F));
  std::printf("  standard variant: vertex difference rms %.3g max %.3g, Q_mean %.5f (SpinXForm %.5f)\n", rmsError,
              maxError, r.qMean, refQ.mean);
  // Radius 1 in unit placement. Eq. 7 weights by M_V^{-1/2} where SpinXForm's E does not, and it is converged
  // where SpinXForm stops after 3 steps: it differs by 0.9 % rms (1.8 % at the worst vertex) and is more conformal.
  EXPECT_LE(rmsError, 0.01);
  EXPECT_LE(maxError, 0.02);
  EXPECT_LE(r.qMean, 1.0516);
  EXPECT_LE(r.qMean, refQ.mean + 1e-4);
}

} // namespace
} // namespace spin
