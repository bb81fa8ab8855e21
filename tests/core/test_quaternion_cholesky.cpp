// The quaternion-structured supernodal Cholesky factorisation (spin/numerics/quaternion_cholesky.h) against
// CHOLMOD's factorisation of the same complex matrix, and against the truths it relies on.

#include "spin/numerics/quaternion_cholesky.h"
#include "spin_solver_internals.h"

#include "spin/mesh/geometry.h"
#include "spin/mesh/primitives.h"
#include "spin/mesh/tri_mesh.h"
#include "spin/numerics/dirac.h"
#include "test_util.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <vector>

namespace {

using namespace spin;
using namespace spin::solver_detail;

struct Problem {
  TriMesh mesh;
  ComplexMatrix E; // upper triangle of E = S A^H M_F A S for two bumps of rho (positive definite)
};

Problem painted(int N, bool open = false) {
  Problem s;
  // open: the faces of the upper half only, a disk-like cap with a boundary
  s.mesh = open ? *test_support::cubeSphereCapMesh(N) : *test_support::cubeSphereMesh(N);
  const Eigen::VectorXd rho = test::twoBumpRho(s.mesh);
  DiracAssembler assembler(s.mesh);
  s.E = assembler.pattern();
  Eigen::VectorXd scale = vertexAreas(s.mesh.V, s.mesh.F).cwiseSqrt().cwiseInverse();
  scale /= scale.mean();
  assembler.assemble(rho, scale, DiracProduct::AhMA, s.E);
  return s;
}

Eigen::VectorXcd randomVector(Eigen::Index n, unsigned seed) {
  std::mt19937 gen(seed);
  std::normal_distribution<double> g;
  Eigen::VectorXcd b(n);
  for (Eigen::Index i = 0; i < n; ++i) b[i] = {g(gen), g(gen)};
  return b;
}

// Relative residual of (E + shift) x = b.
double residual(const ComplexMatrix& E, double shift, const Eigen::VectorXcd& x, const Eigen::VectorXcd& b) {
  return (hermitianProduct(E, x) + shift * x - b).norm() / b.norm();
}

std::vector<int> nestedDissection(const TriMesh& mesh) {
  SupernodalFactor<Eigen::SparseMatrix<double>, Eigen::Lower> lap(true);
  const Eigen::SparseMatrix<double> L = cotanLaplacian(mesh, cotanWeights(mesh));
  lap.analyzePattern(L);
  return lap.permutation();
}

TEST(QuaternionCholesky, SolvesAsCholmodDoesInEveryOrder) {
  const Problem p = painted(12); // 866 vertices
  const int nV = p.mesh.nVertices();
  Eigen::CholmodSupernodalLLT<ComplexMatrix, Eigen::Upper> reference;
  reference.cholmod().print = 0;
  const double shift = 1e-3 * meanDiagonal(p.E);
  reference.setShift(shift);
  reference.compute(p.E);
  ASSERT_EQ(reference.info(), Eigen::Success);
  const Eigen::VectorXcd b = randomVector(2 * nV, 7);
  const Eigen::VectorXcd expected = reference.solve(b);
  ASSERT_LT(residual(p.E, shift, expected, b), 1e-12);

  std::vector<int> identity(nV), shuffled(nV);
  std::iota(identity.begin(), identity.end(), 0);
  shuffled = identity;
  std::shuffle(shuffled.begin(), shuffled.end(), std::mt19937(3));
  for (const std::vector<int>& order : {identity, shuffled, nestedDissection(p.mesh)}) {
    QuaternionCholesky q;
    ASSERT_TRUE(q.analyze(p.E, order)) << q.error();
    ASSERT_TRUE(q.factorize(p.E, shift)) << q.error();
    const Eigen::VectorXcd x = q.solve(b);
    EXPECT_LT(residual(p.E, shift, x, b), 1e-12);
    EXPECT_LT((x - expected).norm() / expected.norm(), 1e-11);
    EXPECT_GT(q.supernodes(), 1);
  }
}

TEST(QuaternionCholesky, StoresHalfOfWhatCholmodStoresAndRefactorsInPlace) {
  const Problem p = painted(32, true); // an open cap: boundary vertices too
  const int nV = p.mesh.nVertices();
  std::vector<int> order = nestedDissection(p.mesh);
  QuaternionCholesky q;
  ASSERT_TRUE(q.analyze(p.E, order)) << q.error();
  ASSERT_TRUE(q.factorize(p.E, 0.0)) << q.error();
  const Eigen::VectorXcd b = randomVector(2 * nV, 11);
  const Eigen::VectorXcd x = q.solve(b);
  EXPECT_LT(residual(p.E, 0.0, x, b), 1e-10);
  // J (right multiplication by the quaternion j) commutes with E and so with its inverse.
  EXPECT_LT((q.solve(quaternionJ(b)) - quaternionJ(x)).norm() / x.norm(), 1e-12);

  // CHOLMOD in the same order, expanded to the 2|V| unknowns: the same fill, every entry stored.
  SupernodalFactor<ComplexMatrix, Eigen::Upper> cholmod(true);
  std::vector<int> blocks(2 * nV);
  for (int k = 0; k < nV; ++k) blocks[2 * k] = 2 * q.order()[k], blocks[2 * k + 1] = 2 * q.order()[k] + 1;
  ASSERT_TRUE(cholmod.analyzeInOrder(p.E, blocks));
  const double full = cholmod.storedEntries();
  EXPECT_LT(q.storedEntries(), 0.7 * full) << q.storedEntries() << " against " << full;

  // A new rho in the same pattern: the factor is rewritten, and solves the new matrix.
  ComplexMatrix E2 = p.E;
  for (int k = 0; k < E2.nonZeros(); ++k) E2.valuePtr()[k] *= 2.0;
  ASSERT_TRUE(q.factorize(E2, 0.0));
  EXPECT_LT((q.solve(b) - 0.5 * x).norm() / x.norm(), 1e-10);
}

TEST(QuaternionCholesky, TwoThreadSolvesMatchTheSerialOnes) {
  const Problem p = painted(32); // 6,146 vertices
  const std::vector<int> order = nestedDissection(p.mesh);
  QuaternionCholesky serial, split;
  split.setParallelSolvesFrom(0);
  ASSERT_TRUE(serial.analyze(p.E, order) && split.analyze(p.E, order));
  EXPECT_EQ(serial.solveThreads(), 1);
  EXPECT_EQ(split.solveThreads(), 2);
  ASSERT_TRUE(serial.factorize(p.E, 0.0) && split.factorize(p.E, 0.0));
  for (unsigned seed : {1u, 2u, 3u}) {
    const Eigen::VectorXcd b = randomVector(p.E.rows(), seed);
    const Eigen::VectorXcd x = serial.solve(b), y = split.solve(b);
    EXPECT_LT((x - y).norm() / x.norm(), 1e-13);
    EXPECT_LT(residual(p.E, 0.0, y, b), 1e-10);
  }
}

TEST(QuaternionCholesky, RefusesAnIndefiniteMatrixAndBadInput) {
  const Problem p = painted(8);
  const int nV = p.mesh.nVertices();
  std::vector<int> order(nV);
  std::iota(order.begin(), order.end(), 0);
  QuaternionCholesky q;
  ASSERT_TRUE(q.analyze(p.E, order));
  EXPECT_FALSE(q.factorize(p.E, -10.0 * meanDiagonal(p.E)));
  EXPECT_FALSE(q.factored());
  EXPECT_NE(q.error().find("not positive definite"), std::string::npos) << q.error();
  ASSERT_TRUE(q.factorize(p.E, 1e-6 * meanDiagonal(p.E)));
  EXPECT_TRUE(q.factored());

  // rho = 0 on a closed surface: the constants span E's kernel, and a factor of it would be rounding noise.
  ComplexMatrix E0 = p.E;
  DiracAssembler(p.mesh).assemble(Eigen::VectorXd::Zero(p.mesh.nFaces()), Eigen::VectorXd::Ones(nV), DiracProduct::AhMA,
                                  E0);
  EXPECT_FALSE(q.factorize(E0, 0.0));
  EXPECT_TRUE(q.factorize(E0, 1e-12 * meanDiagonal(E0))) << q.error();

  QuaternionCholesky bad;
  EXPECT_FALSE(bad.analyze(p.E, std::vector<int>(nV - 1)));
  EXPECT_FALSE(bad.error().empty());
  EXPECT_FALSE(bad.factorize(p.E, 0.0));
}

} // namespace
