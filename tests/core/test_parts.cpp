// Several parts solved part by part, and the operators' properties on the irregular meshes of tests/data (not
// only on the generated regular spheres): E Hermitian and positive semi-definite, the cotan Laplacian symmetric
// with one constant per part in its kernel, and rho = 0 giving the input back.

#include "spin/io/obj_io.h"
#include "spin/mesh/geometry.h"
#include "spin/mesh/mesh_repair.h"
#include "spin/mesh/tri_mesh.h"
#include "spin/numerics/dirac.h"
#include "spin/solver/spin_solver.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <memory>
#include <string>

namespace spin {
namespace {

const std::string kData = SPIN_TEST_DATA_DIR;

// A mesh of tests/data, repaired with the default options (and welded when asked).
std::shared_ptr<TriMesh> repaired(const std::string& name, bool weld = false) {
  ObjModel m, fixed;
  EXPECT_TRUE(readObj(kData + "/" + name, m).ok());
  RepairOptions o;
  o.weld = weld;
  RepairReport r;
  EXPECT_TRUE(repairModel(m, o, fixed, r).ok());
  auto mesh = std::make_shared<TriMesh>();
  const Status s = buildTriMeshReporting(fixed, *mesh);
  EXPECT_TRUE(s.ok() && mesh->solvable()) << s.message << mesh->problems.summary();
  return mesh;
}

// The largest distance between two immersions, relative to the mesh's size.
double distance(const Eigen::MatrixX3d& a, const Eigen::MatrixX3d& b) {
  const double size = (a.colwise().maxCoeff() - a.colwise().minCoeff()).norm();
  return (a - b).rowwise().norm().maxCoeff() / size;
}

TEST(Parts, RhoZeroGivesEveryPartBackAndABumpMovesOnlyItsPart) {
  auto mesh = repaired("two_parts.obj");
  ASSERT_EQ(mesh->nComponents, 2);
  SpinSolver solver(mesh);
  ASSERT_TRUE(solver.setupStatus().ok()) << solver.setupStatus().message;
  SpinOptions o;
  const SpinResult zero = solver.solve(Eigen::VectorXd::Zero(mesh->nFaces()), o);
  ASSERT_TRUE(zero.status.ok()) << zero.status.message;
  EXPECT_LT(distance(mesh->V, zero.positions), 1e-8); // each part placed in the original frame: assembled
  ASSERT_EQ(zero.parts.size(), 2u);
  EXPECT_FALSE(zero.parts[0].rigid);
  EXPECT_EQ(zero.parts[0].faces + zero.parts[1].faces, mesh->nFaces());

  // A bump on the first part (the sphere on the left, x < 0).
  Eigen::VectorXd rho = Eigen::VectorXd::Zero(mesh->nFaces());
  for (int f = 0; f < mesh->nFaces(); ++f) {
    const Eigen::Vector3d c =
        (mesh->V.row(mesh->F(f, 0)) + mesh->V.row(mesh->F(f, 1)) + mesh->V.row(mesh->F(f, 2))) / 3;
    if (mesh->faceComponent[f] == 0) rho[f] = 3.0 * std::exp(-((c - Eigen::Vector3d(-1.2, 1, 0)).squaredNorm()) / 0.2);
  }
  const SpinResult bump = solver.solve(rho, o);
  ASSERT_TRUE(bump.status.ok()) << bump.status.message;
  double moved0 = 0, moved1 = 0;
  for (int v = 0; v < mesh->nVertices(); ++v) {
    const double d = (bump.positions.row(v) - mesh->V.row(v)).norm();
    (mesh->V(v, 0) < 0 ? moved0 : moved1) = std::max(mesh->V(v, 0) < 0 ? moved0 : moved1, d);
  }
  std::printf("  bump on part 1: part 1 moves up to %.3f, part 2 %.2e; Q_mean %.4f (parts %.4f, %.4f)\n", moved0,
              moved1, bump.qMean, bump.parts[0].qMean, bump.parts[1].qMean);
  EXPECT_GT(moved0, 0.05);
  EXPECT_LT(moved1, 1e-8);
  // Overall Q_mean is the area-weighted mean of the parts'.
  double a0 = 0, a1 = 0;
  const Eigen::VectorXd area = faceAreas(mesh->V, mesh->F);
  for (int f = 0; f < mesh->nFaces(); ++f) (mesh->faceComponent[f] == 0 ? a0 : a1) += area[f];
  EXPECT_NEAR(bump.qMean, (a0 * bump.parts[0].qMean + a1 * bump.parts[1].qMean) / (a0 + a1), 1e-12);
  EXPECT_GT(bump.parts[0].qMean, 1.0);
  EXPECT_LT(bump.parts[1].qMean, 1 + 1e-8);

  // The preview takes every part too, and lands near the converged surface.
  const SpinResult preview = solver.preview(rho * 1.01, o);
  ASSERT_TRUE(preview.status.ok()) << preview.status.message;
  EXPECT_EQ(preview.parts.size(), 2u);
  EXPECT_LT(distance(bump.positions, preview.positions), 0.01);
}

TEST(Parts, TinyPartsStayRigid) {
  // The bow-tie repaired: two fans of 6 triangles; and a lone triangle added to a sphere stays put.
  ObjModel m;
  ASSERT_TRUE(readObj(kData + "/torus.obj", m).ok());
  const int base = static_cast<int>(m.positions.size());
  m.positions.push_back({5, 0, 0}), m.positions.push_back({6, 0, 0}), m.positions.push_back({5, 1, 0});
  for (int k = 0; k < 3; ++k) m.cornerV.push_back(base + k), m.cornerVT.push_back(-1), m.cornerVN.push_back(-1);
  m.cornerVT.assign(m.cornerV.size(), -1);
  m.polyStart.push_back(static_cast<int>(m.cornerV.size()));
  m.polyMaterial.push_back(-1), m.polyLine.push_back(0);
  auto mesh = std::make_shared<TriMesh>();
  ASSERT_TRUE(buildTriMeshReporting(m, *mesh).ok());
  ASSERT_EQ(mesh->nComponents, 2);
  SpinSolver solver(mesh);
  ASSERT_TRUE(solver.setupStatus().ok()) << solver.setupStatus().message;
  const SpinResult r = solver.solve(Eigen::VectorXd::Constant(mesh->nFaces(), 0.5), SpinOptions());
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  ASSERT_EQ(r.parts.size(), 2u);
  EXPECT_TRUE(r.parts[1].rigid);
  const int last = mesh->nVertices() - 1;
  EXPECT_EQ(r.positions.row(last), mesh->V.row(last));
}

TEST(Parts, MeshesWithProblemsAreNotSolved) {
  ObjModel m;
  ASSERT_TRUE(readObj(kData + "/flipped_part.obj", m).ok());
  auto mesh = std::make_shared<TriMesh>();
  ASSERT_TRUE(buildTriMeshReporting(m, *mesh).ok());
  SpinSolver solver(mesh);
  EXPECT_FALSE(solver.setupStatus().ok());
  EXPECT_NE(solver.setupStatus().message.find("repair"), std::string::npos) << solver.setupStatus().message;
}

// The operators on irregular meshes: a torus (genus 1), a disk with a vertex of valence 64 and obtuse
// triangles, the repaired bow-tie (two parts), the repaired flipped grid and the welded uv sphere.
TEST(IrregularMeshes, OperatorPropertiesHold) {
  const std::vector<std::pair<std::string, bool>> meshes = {{"torus.obj", false},
                                                            {"high_valence.obj", false},
                                                            {"bowtie.obj", false},
                                                            {"flipped_part.obj", false},
                                                            {"duplicate_seams.obj", true}};
  for (const auto& [name, weld] : meshes) {
    SCOPED_TRACE(name);
    auto mesh = repaired(name, weld);
    const int nV = mesh->nVertices();
    // The cotan Laplacian: symmetric, positive semi-definite, one constant per part in its kernel.
    const Eigen::SparseMatrix<double> L = cotanLaplacian(*mesh);
    EXPECT_LT((L - Eigen::SparseMatrix<double>(L.transpose())).norm(), 1e-13 * L.norm());
    EXPECT_LT((L * Eigen::VectorXd::Ones(nV)).norm(), 1e-12 * L.norm());
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> le{Eigen::MatrixXd(L)};
    const double top = le.eigenvalues().maxCoeff();
    EXPECT_GT(le.eigenvalues()[0], -1e-12 * top);
    EXPECT_LT(std::abs(le.eigenvalues()[mesh->nComponents - 1]), 1e-10 * top);
    EXPECT_GT(le.eigenvalues()[mesh->nComponents], 1e-8 * top);
    // E = A^H M_F A: Hermitian and positive semi-definite for a rho, the constants in its kernel at rho = 0.
    DiracAssembler assembler(*mesh);
    ComplexMatrix E = assembler.pattern();
    const Eigen::VectorXd ones = Eigen::VectorXd::Ones(nV);
    assembler.assemble(Eigen::VectorXd::Constant(mesh->nFaces(), 0.7), ones, DiracProduct::AhMA, E);
    const Eigen::MatrixXcd dense = Eigen::MatrixXcd(ComplexMatrix(E.selfadjointView<Eigen::Upper>()));
    EXPECT_LT((dense - dense.adjoint()).norm(), 1e-14 * dense.norm());
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXcd> ee(dense, Eigen::EigenvaluesOnly);
    EXPECT_GT(ee.eigenvalues().minCoeff(), -1e-11 * ee.eigenvalues().maxCoeff());
    assembler.assemble(Eigen::VectorXd::Zero(mesh->nFaces()), ones, DiracProduct::AhMA, E);
    Eigen::VectorXcd one = Eigen::VectorXcd::Zero(2 * nV);
    for (int v = 0; v < nV; ++v) one[2 * v] = 1.0;
    EXPECT_LT(hermitianProduct(E, one).norm(), 1e-11 * E.norm());
    // rho = 0 gives the input back (every part in place).
    SpinSolver solver(mesh);
    ASSERT_TRUE(solver.setupStatus().ok()) << solver.setupStatus().message;
    const SpinResult r = solver.solve(Eigen::VectorXd::Zero(mesh->nFaces()), SpinOptions());
    ASSERT_TRUE(r.status.ok()) << r.status.message;
    EXPECT_LT(distance(mesh->V, r.positions), 1e-7);
    EXPECT_LT(r.qMean - 1, 1e-8);
  }
}

} // namespace
} // namespace spin
