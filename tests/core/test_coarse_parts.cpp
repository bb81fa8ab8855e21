// A faint rho makes a faint change on every part, however coarse. With the free boundary, a coarse open part (no
// interior vertex: a quad of two triangles, a strip, a short cylinder) has exact discrete spin transformations of
// rho = 0 besides the identity (the kernel of D has more than the constants); unless the solve excludes them, the
// smallest eigenvector for rho = eps is any mix of them, and the part jumps by a large fraction of its size
// however small eps is (measured before the fix: the 12-face cylinder moved 0.89 of its radius at eps = 1e-6).

#include "spin/mesh/primitives.h"
#include "spin/solver/spin_solver.h"
#include "test_util.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

namespace spin {
namespace {

struct Coarse {
  std::string name;
  Eigen::MatrixX3d V;
  Eigen::MatrixX3i F;
};

Coarse quad() {
  Coarse m{"a quad of 2 triangles", Eigen::MatrixX3d(4, 3), Eigen::MatrixX3i(2, 3)};
  m.V << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0;
  m.F << 0, 1, 2, 0, 2, 3;
  return m;
}

Coarse strip() { // 4 quads in a row, 8 triangles, every vertex on the boundary
  Coarse m{"a strip of 8", Eigen::MatrixX3d(10, 3), Eigen::MatrixX3i(8, 3)};
  for (int i = 0; i <= 4; ++i) m.V.row(2 * i) << i, 0, 0, m.V.row(2 * i + 1) << i, 1, 0;
  for (int i = 0; i < 4; ++i)
    m.F.row(2 * i) << 2 * i, 2 * i + 2, 2 * i + 3, m.F.row(2 * i + 1) << 2 * i, 2 * i + 3, 2 * i + 1;
  return m;
}

Coarse box() { // a unit box without its lid: 5 squares, 10 triangles, normals out
  Coarse m{"a lidless box of 10", Eigen::MatrixX3d(8, 3), Eigen::MatrixX3i(10, 3)};
  m.V << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0, 0, 1, 1, 0, 1, 1, 1, 1, 0, 1, 1;
  m.F << 0, 2, 1, 0, 3, 2, 0, 1, 5, 0, 5, 4, 1, 2, 6, 1, 6, 5, 2, 3, 7, 2, 7, 6, 3, 0, 4, 3, 4, 7;
  return m;
}

Coarse cylinder() { // 6 segments, one ring of quads: 12 triangles, open at both ends
  Coarse m{"a 12-face cylinder", Eigen::MatrixX3d(12, 3), Eigen::MatrixX3i(12, 3)};
  for (int i = 0; i < 6; ++i) {
    const double a = 2 * M_PI * i / 6;
    m.V.row(i) << std::cos(a), std::sin(a), 0;
    m.V.row(6 + i) << std::cos(a), std::sin(a), 1;
  }
  for (int i = 0; i < 6; ++i) {
    const int j = (i + 1) % 6;
    m.F.row(2 * i) << i, j, 6 + j;
    m.F.row(2 * i + 1) << i, 6 + j, 6 + i;
  }
  return m;
}

double radiusOf(const Eigen::MatrixX3d& V) {
  const Eigen::RowVector3d c = 0.5 * (V.colwise().minCoeff() + V.colwise().maxCoeff());
  return (V.rowwise() - c).rowwise().norm().maxCoeff();
}

// rho of size eps / radius, not constant (a constant on a flat piece is special), never zero.
Eigen::VectorXd faintRho(int nFaces, double eps, double radius) {
  Eigen::VectorXd rho(nFaces);
  for (int f = 0; f < nFaces; ++f) rho[f] = eps / radius * (1.0 + 0.5 * std::sin(3.0 * f + 1.0));
  return rho;
}

struct Outcome {
  double qMax = 0, moved = 0; // moved: the largest displacement / the part's radius
};

Outcome solveFaint(const Coarse& c, double eps) {
  auto mesh = std::make_shared<TriMesh>();
  EXPECT_TRUE(buildTriMesh(c.V, c.F, *mesh).ok()) << c.name;
  const double radius = radiusOf(mesh->V);
  SpinSolver solver(mesh);
  EXPECT_TRUE(solver.setupStatus().ok()) << c.name;
  const SpinResult r = solver.solve(faintRho(mesh->nFaces(), eps, radius), SpinOptions());
  EXPECT_TRUE(r.status.ok()) << c.name << ": " << r.status.message;
  EXPECT_TRUE(r.converged) << c.name;
  return {r.qMax, (r.positions - mesh->V).rowwise().norm().maxCoeff() / radius};
}

TEST(CoarseParts, AFaintRhoMakesAFaintChangeOnEveryCoarseOpenPart) {
  for (const Coarse& c : {quad(), strip(), box(), cylinder()}) {
    const Outcome faint = solveFaint(c, 1e-3);
    EXPECT_LT(faint.qMax, 1.1) << c.name;
    EXPECT_LT(faint.moved, 1e-2) << c.name;
    // Continuity at rho = 0: a thousand times fainter, a thousand times smaller a change (to within 10x).
    const Outcome fainter = solveFaint(c, 1e-6);
    EXPECT_LT(fainter.moved, 1e-2 * std::max(faint.moved, 1e-12) + 1e-12) << c.name;
    EXPECT_LT(fainter.qMax, 1.0 + 1e-4) << c.name;
  }
}

// The same parts side by side in one mesh (solved part by part, as a model of many small open parts is).
TEST(CoarseParts, AnOpenMeshWithTheFreeBoundaryIsNoted) {
  TriMesh open, closed;
  ASSERT_TRUE(buildTriMesh(box().V, box().F, open).ok());
  Eigen::MatrixX3d V;
  Eigen::MatrixX3i F;
  icosahedralSphere(2, V, F);
  ASSERT_TRUE(buildTriMesh(V, F, closed).ok());
  SpinOptions o;
  EXPECT_EQ(freeBoundaryNote(open, o).rfind("the mesh has 1 boundary loop;", 0), 0u) << freeBoundaryNote(open, o);
  EXPECT_EQ(freeBoundaryNote(closed, o), "");
  o.boundary = BoundaryCondition::Given;
  EXPECT_EQ(freeBoundaryNote(open, o), "");
}

TEST(CoarseParts, AModelOfManyCoarsePartsStaysPut) {
  std::vector<Coarse> parts = {quad(), strip(), box(), cylinder()};
  Eigen::MatrixX3d V(0, 3);
  Eigen::MatrixX3i F(0, 3);
  std::vector<std::pair<int, int>> range; // each part's vertices
  double shift = 0;
  for (const Coarse& c : parts) {
    const int v0 = static_cast<int>(V.rows()), f0 = static_cast<int>(F.rows());
    V.conservativeResize(v0 + c.V.rows(), 3);
    F.conservativeResize(f0 + c.F.rows(), 3);
    V.bottomRows(c.V.rows()) = c.V.rowwise() + Eigen::RowVector3d(shift, 0, 0);
    F.bottomRows(c.F.rows()) = c.F.array() + v0;
    range.emplace_back(v0, static_cast<int>(c.V.rows()));
    shift += 6;
  }
  auto mesh = std::make_shared<TriMesh>();
  ASSERT_TRUE(buildTriMeshReporting(modelFromArrays(V, F), *mesh).ok());
  ASSERT_EQ(mesh->nComponents, 4);
  const double radius = radiusOf(mesh->V);
  SpinSolver solver(mesh);
  ASSERT_TRUE(solver.setupStatus().ok());
  const SpinResult r = solver.solve(faintRho(mesh->nFaces(), 1e-3, radius), SpinOptions());
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  EXPECT_LT(r.qMax, 1.1);
  for (std::size_t k = 0; k < parts.size(); ++k) {
    const auto [v0, n] = range[k];
    const Eigen::MatrixX3d before = mesh->V.middleRows(v0, n), after = r.positions.middleRows(v0, n);
    EXPECT_LT((after - before).rowwise().norm().maxCoeff(), 1e-2 * radiusOf(before)) << parts[k].name;
  }
}

// A result far from conformal is never only "converged": qualityWarning says how many faces, which part and which
// faces (numbered from 1).
TEST(CoarseParts, APoorResultSaysWhatAndWhere) {
  auto mesh = std::make_shared<TriMesh>();
  Eigen::MatrixX3d V(0, 3);
  Eigen::MatrixX3i F(0, 3);
  for (const Coarse& c : {quad(), strip()}) {
    const int v0 = static_cast<int>(V.rows()), f0 = static_cast<int>(F.rows());
    V.conservativeResize(v0 + c.V.rows(), 3);
    F.conservativeResize(f0 + c.F.rows(), 3);
    V.bottomRows(c.V.rows()) = c.V.rowwise() + Eigen::RowVector3d(3.0 * v0, 0, 0);
    F.bottomRows(c.F.rows()) = c.F.array() + v0;
  }
  ASSERT_TRUE(buildTriMeshReporting(modelFromArrays(V, F), *mesh).ok());
  SpinResult r;
  r.qcPerFace = Eigen::VectorXd::Ones(mesh->nFaces());
  r.qMax = 1.05;
  EXPECT_EQ(qualityWarning(r, *mesh), "");
  r.qcPerFace[4] = 40, r.qcPerFace[6] = 7, r.qcPerFace[0] = 3; // faces 5 and 7 are the strip's, 1 the quad's
  r.qMax = 40;
  const std::string w = qualityWarning(r, *mesh);
  EXPECT_NE(w.find("Q_max 40: 3 faces have Q above 2"), std::string::npos) << w;
  EXPECT_NE(w.find("most in part 2 of 2 (faces 5, 7)"), std::string::npos) << w;
}

} // namespace
} // namespace spin
