// The quaternion conventions and the operators of Sec. 5: the complex form is exact, E = S A^H M_F A S is
// Hermitian positive semi-definite, constants are in the kernel of D.

#include "spin/numerics/dirac.h"
#include "spin/numerics/quaternion.h"
#include "test_util.h"

#include <Eigen/Dense>
#include <random>

namespace spin {
namespace {

Eigen::Vector4d vec(const Quaternion& q) {
  return {q.w, q.x, q.y, q.z};
}

TEST(Quaternion, HamiltonRulesAndLeftMatrix) {
  const Quaternion i(0, 1, 0, 0), j(0, 0, 1, 0), k(0, 0, 0, 1);
  EXPECT_EQ(vec(i * j), vec(k));
  EXPECT_EQ(vec(j * k), vec(i));
  EXPECT_EQ(vec(k * i), vec(j));
  EXPECT_EQ(vec(i * j * k), vec(Quaternion::real(-1)));
  std::mt19937 rng(1);
  std::normal_distribution<double> g;
  for (int t = 0; t < 20; ++t) {
    const Quaternion q(g(rng), g(rng), g(rng), g(rng)), r(g(rng), g(rng), g(rng), g(rng));
    EXPECT_LT((q.leftMatrix() * vec(r) - vec(q * r)).norm(), 1e-14);
    // Real transpose of the block is the block of the conjugate (Sec. 5.1).
    EXPECT_LT((q.leftMatrix().transpose() - q.conj().leftMatrix()).norm(), 1e-15);
    // Complex form: [p1 -conj(p2); p2 conj(p1)] (r1, r2) is q r.
    const std::complex<double> a = q.p1() * r.p1() - std::conj(q.p2()) * r.p2();
    const std::complex<double> b = q.p2() * r.p1() + std::conj(q.p1()) * r.p2();
    const Quaternion qr = q * r;
    EXPECT_LT(std::abs(a - qr.p1()) + std::abs(b - qr.p2()), 1e-14);
    const Quaternion back = Quaternion::fromComplex(q.p1(), q.p2());
    EXPECT_EQ(vec(back), vec(q));
  }
}

// The real 4|V| vector of a complex-form vector.
Eigen::VectorXd realOf(const Eigen::VectorXcd& c) {
  const Eigen::MatrixX4d q = fromComplexForm(c);
  Eigen::VectorXd r(4 * q.rows());
  for (int v = 0; v < q.rows(); ++v) r.segment<4>(4 * v) = q.row(v).transpose();
  return r;
}

TEST(Dirac, ComplexAssemblyEqualsRealFourByFourForm) {
  auto mesh = test::sphereMesh(3);
  const int nV = mesh->nVertices(), nF = mesh->nFaces();
  std::mt19937 rng(7);
  std::normal_distribution<double> g;
  Eigen::VectorXd rho(nF), scale(nV);
  for (int f = 0; f < nF; ++f) rho[f] = g(rng);
  for (int v = 0; v < nV; ++v) scale[v] = 1.0 + 0.3 * std::abs(g(rng));

  // Real form of A = D - P B and E = S^T A^T M_F A S, straight from Sec. 5.
  Eigen::SparseMatrix<double> P(4 * nF, 4 * nF), Sr(4 * nV, 4 * nV);
  std::vector<Eigen::Triplet<double>> tp, ts;
  for (int i = 0; i < 4 * nF; ++i) tp.emplace_back(i, i, rho[i / 4]);
  for (int i = 0; i < 4 * nV; ++i) ts.emplace_back(i, i, scale[i / 4]);
  P.setFromTriplets(tp.begin(), tp.end());
  Sr.setFromTriplets(ts.begin(), ts.end());
  const Eigen::SparseMatrix<double> A = diracReal(*mesh) - P * averagingReal(*mesh);
  const Eigen::SparseMatrix<double> Ereal =
      Sr * Eigen::SparseMatrix<double>(A.transpose()) * faceMassReal(*mesh) * A * Sr;

  DiracAssembler assembler(*mesh);
  ComplexMatrix E = assembler.pattern();
  assembler.assemble(rho, scale, DiracProduct::AhMA, E);
  for (int t = 0; t < 5; ++t) {
    Eigen::VectorXcd x(2 * nV);
    for (int i = 0; i < x.size(); ++i) x[i] = {g(rng), g(rng)};
    const Eigen::VectorXd lhs = realOf(hermitianProduct(E, x));
    const Eigen::VectorXd rhs = Ereal * realOf(x);
    EXPECT_LT((lhs - rhs).norm() / rhs.norm(), 1e-13);
  }
  // Only the upper triangle is stored (hermitianProduct mirrors it), with a real diagonal: a Hermitian matrix's
  // diagonal is real, and an imaginary part there would be a sign error in the quaternion blocks.
  double lowerStored = 0, diagonalImag = 0, diagonalMax = 0;
  for (int c = 0; c < E.outerSize(); ++c)
    for (ComplexMatrix::InnerIterator it(E, c); it; ++it) {
      if (it.row() > it.col()) lowerStored = std::max(lowerStored, std::abs(it.value()));
      if (it.row() == it.col())
        diagonalImag = std::max(diagonalImag, std::abs(it.value().imag())),
        diagonalMax = std::max(diagonalMax, std::abs(it.value()));
    }
  EXPECT_EQ(lowerStored, 0.0);
  EXPECT_LT(diagonalImag, 1e-14 * diagonalMax);

  // B^H M_F A is Hermitian on a closed mesh, and the assembler's symmetrised right side equals it.
  const Eigen::SparseMatrix<double> BhA =
      Eigen::SparseMatrix<double>(averagingReal(*mesh).transpose()) * faceMassReal(*mesh) * A;
  EXPECT_LT((BhA - Eigen::SparseMatrix<double>(BhA.transpose())).norm() / BhA.norm(), 1e-13);
  ComplexMatrix R = assembler.pattern();
  assembler.assemble(rho, Eigen::VectorXd::Ones(nV), DiracProduct::BhMASym, R);
  Eigen::VectorXcd x(2 * nV);
  for (int i = 0; i < x.size(); ++i) x[i] = {g(rng), g(rng)};
  const Eigen::VectorXd rhs = BhA * realOf(x);
  EXPECT_LT((realOf(hermitianProduct(R, x)) - rhs).norm() / rhs.norm(), 1e-13);
}

TEST(Dirac, PositiveSemiDefiniteWithConstantKernelAtZeroRho) {
  auto mesh = test::sphereMesh(2);
  const int nV = mesh->nVertices();
  DiracAssembler assembler(*mesh);
  ComplexMatrix E = assembler.pattern();
  const Eigen::VectorXd ones = Eigen::VectorXd::Ones(nV);
  assembler.assemble(Eigen::VectorXd::Constant(mesh->nFaces(), 0.7), ones, DiracProduct::AhMA, E);
  Eigen::MatrixXcd dense = Eigen::MatrixXcd(ComplexMatrix(E.selfadjointView<Eigen::Upper>()));
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXcd> eig(dense);
  EXPECT_GT(eig.eigenvalues().minCoeff(), -1e-12 * eig.eigenvalues().maxCoeff());

  // rho = 0: D 1 = 0 exactly (the edges of each triangle close), so constants span E's kernel.
  assembler.assemble(Eigen::VectorXd::Zero(mesh->nFaces()), ones, DiracProduct::AhMA, E);
  Eigen::VectorXcd one = Eigen::VectorXcd::Zero(2 * nV);
  for (int v = 0; v < nV; ++v) one[2 * v] = 1.0;
  EXPECT_LT(hermitianProduct(E, one).norm(), 1e-12);
  const Eigen::VectorXd D1 = diracReal(*mesh) * Eigen::VectorXd(realOf(one));
  EXPECT_LT(D1.norm(), 1e-12);
  dense = Eigen::MatrixXcd(ComplexMatrix(E.selfadjointView<Eigen::Upper>()));
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXcd> eig0(dense);
  // Complex multiplicity 2 of the quaternionic kernel {constants}: exactly two (near) zero eigenvalues.
  EXPECT_LT(std::abs(eig0.eigenvalues()[1]), 1e-12);
  EXPECT_GT(eig0.eigenvalues()[2], 1e-3);
}

} // namespace
} // namespace spin
