// The spurious kernel of the Dirac operator on a coarse open surface, and its removal from the eigenproblem
// (spin_solver_internals.h, SpinSolver::Internals::spuriousKernel; docs/method.md, "Coarse open parts").
//
// With the free boundary, D lambda = 0 has a solution for every lambda in the kernel of D: the constants (the
// identity) and, on a coarse open part, more. Counting: a disk of V vertices has F = 2V - B - 2 triangles, so
// D (F x V quaternions) has at least V - F = 2 - (interior vertices) kernel dimensions: a strip, a quad of two
// triangles, a fan with no inner vertex have one besides the constants; a short cylinder (no interior vertex
// either) has one too. Measured on E(0): quad of 2 faces, strip of 8 and cylinder of 12 eight zero eigenvalues
// (two quaternionic dimensions), a lidless box of 10 faces four (the constants only). For rho = eps the smallest
// eigenvector of E is then whichever mix of these minimises eps^2 |B lambda|^2: a surface far from the input
// however small eps is (the cylinder moved 0.89 of its radius at rho = 1e-6 / radius). Those extra solutions
// are free discrete conformal motions that no rho asks for; the solve excludes them.

#include "spin_solver_internals.h"

#include <Eigen/Eigenvalues>

namespace spin {

namespace {
// Parts up to this many vertices are examined (a dense eigensolve of the 2V x 2V complex E(0): about 0.1 s at
// 400 vertices). Larger open parts are fine enough to have interior vertices everywhere but in special cases
// (long ribbons, which are not examined: see docs/method.md).
constexpr int kMaxKernelVertices = 400;
// An eigenvalue of E(0) below this fraction of its mean diagonal is in the kernel (the kernel's are at rounding,
// 1e-16 of the diagonal; the next eigenvalues of the coarse parts measured are 0.1 and above).
constexpr double kKernelTolerance = 1e-10;
} // namespace

void SpinSolver::Internals::findSpuriousKernel() {
  spuriousKernel.resize(0, 0);
  const TriMesh& m = *mesh;
  const int nV = m.nVertices();
  if (m.closed() || nV > kMaxKernelVertices || nV < 3) return;
  ComplexMatrix E0 = assembler->pattern();
  assembler->assemble(Eigen::VectorXd::Zero(m.nFaces()), standardScale, DiracProduct::AhMA, E0);
  const Eigen::MatrixXcd upper = Eigen::MatrixXcd(E0);
  const Eigen::MatrixXcd full = upper.selfadjointView<Eigen::Upper>();
  const double diag = full.diagonal().real().cwiseAbs().mean();
  if (!(diag > 0)) return;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXcd> eigen(full);
  if (eigen.info() != Eigen::Success) return;
  int k = 0;
  while (k < eigen.eigenvalues().size() && eigen.eigenvalues()[k] < kKernelTolerance * diag) ++k;
  if (k <= 2) return; // the constants alone
  // The constants in lambda-hat's complex form: lambda = 1 and lambda = j, scaled by 1 / V (lambda = V lambda-hat).
  Eigen::MatrixXcd constants = Eigen::MatrixXcd::Zero(2 * nV, 2);
  for (int v = 0; v < nV; ++v) constants(2 * v, 0) = constants(2 * v + 1, 1) = 1.0 / standardScale[v];
  const Eigen::HouseholderQR<Eigen::MatrixXcd> qc(constants);
  const Eigen::MatrixXcd C = qc.householderQ() * Eigen::MatrixXcd::Identity(2 * nV, 2);
  Eigen::MatrixXcd kernel = eigen.eigenvectors().leftCols(k);
  kernel -= C * (C.adjoint() * kernel);
  // An orthonormal basis of what is left (k - 2 columns: the span stays closed under J).
  Eigen::JacobiSVD<Eigen::MatrixXcd> svd(kernel, Eigen::ComputeThinU);
  int rank = 0;
  while (rank < svd.singularValues().size() && svd.singularValues()[rank] > 1e-6) ++rank;
  if (rank > 0) spuriousKernel = svd.matrixU().leftCols(rank);
}

} // namespace spin
