#pragma once
// SpinSolver's insides, shared by its translation units: spin_solver.cpp (set-up, the solves, the preview, the
// reconstruction) and spin_solver_boundary.cpp (the boundary conditions of Sec. 5.7). Not a public header.

#include "spin/solver/spin_solver.h"

#include "spin/base/tolerances.h"
#include "spin/mesh/geometry.h"
#include "spin/numerics/cholmod_threads.h"
#include "spin/numerics/dirac.h"
#include "spin/numerics/lanczos.h"
#include "spin/numerics/quaternion.h"

#include "boundary_schur.h"
#include "factorization_count.h"
#include "spin/numerics/quaternion_cholesky.h"

#include <Eigen/CholmodSupport>
#include <Eigen/Dense>
#include <cfloat>
#include <chrono>
#include <cmath>
#include <functional>
#include <memory>
#include <utility>
#include <vector>

namespace spin {
namespace solver_detail {

class Stopwatch {
public:
  double lap() {
    const auto now = std::chrono::steady_clock::now();
    const double s = std::chrono::duration<double>(now - last_).count();
    last_ = now;
    return s;
  }

private:
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

// Complex vector of lambda = 1 at every vertex.
inline Eigen::VectorXcd onesQuaternion(int nV) {
  Eigen::VectorXcd x = Eigen::VectorXcd::Zero(2 * nV);
  for (int v = 0; v < nV; ++v) x[2 * v] = 1.0;
  return x;
}

// Scales each vertex's pair (r1, r2) by s_v.
inline Eigen::VectorXcd scalePerVertex(const Eigen::VectorXcd& x, const Eigen::VectorXd& s, bool divide) {
  Eigen::VectorXcd y(x.size());
  for (int v = 0; v < s.size(); ++v) {
    const double f = divide ? 1.0 / s[v] : s[v];
    y[2 * v] = x[2 * v] * f;
    y[2 * v + 1] = x[2 * v + 1] * f;
  }
  return y;
}

// CHOLMOD's supernodal factor (the Laplacian's, the boundary's) with nested dissection, analysis in a given
// order and access to its ordering and storage.
template <typename Matrix, int UpLo>
class SupernodalFactor : public Eigen::CholmodSupernodalLLT<Matrix, UpLo> {
public:
  explicit SupernodalFactor(bool nestedDissection) {
    cholmod_common& c = this->cholmod();
    c.print = 0;                   // failures come back as a Status, not as text on stderr
    if (!nestedDissection) return; // CHOLMOD's defaults: AMD, METIS when AMD fills in too much
    // Nested dissection gave 30 % fewer flops than AMD at 14k vertices and matched METIS at 220k. CHOLMOD's
    // default supernode relaxation (4/16/48): with the vertex graph's ordering the larger 16/48/128 stores
    // 34-38 % more of L (249M against 186M complex entries at 1.8M faces) and makes the factorisation and the
    // solves slower at every size measured (docs/performance.md).
    c.nmethods = 1;
    c.method[0].ordering = CHOLMOD_NESDIS;
    c.postorder = 1;
  }
  // The symbolic analysis in a given fill-reducing order (perm[k]: the row eliminated k-th), postordered by
  // CHOLMOD; false when CHOLMOD refused it (out of memory).
  bool analyzeInOrder(const Matrix& matrix, std::vector<int>& perm) {
    cholmod_common& c = this->cholmod();
    if (this->m_cholmodFactor) cholmod_free_factor(&this->m_cholmodFactor, &c);
    const int methods = c.nmethods, ordering = c.method[0].ordering;
    c.nmethods = 1;
    c.method[0].ordering = CHOLMOD_GIVEN;
    cholmod_sparse A = Eigen::viewAsCholmod(matrix.template selfadjointView<UpLo>());
    this->m_cholmodFactor = cholmod_analyze_p(&A, perm.data(), nullptr, 0, &c);
    c.nmethods = methods;
    c.method[0].ordering = ordering;
    this->m_isInitialized = true;
    this->m_analysisIsOk = this->m_cholmodFactor != nullptr;
    this->m_factorizationIsOk = false;
    this->m_info = this->m_cholmodFactor ? Eigen::Success : Eigen::NumericalIssue;
    return this->m_cholmodFactor != nullptr;
  }
  // The fill-reducing order of the last analysis (n entries), empty before one.
  std::vector<int> permutation() const {
    const cholmod_factor* L = this->m_cholmodFactor;
    if (!L || !L->Perm) return {};
    const int* p = static_cast<const int*>(L->Perm);
    return std::vector<int>(p, p + L->n);
  }
  // Complex (or real) entries L's supernodal storage holds: every supernode's columns as full rectangles.
  double storedEntries() const {
    return this->m_cholmodFactor ? static_cast<double>(this->m_cholmodFactor->xsize) : 0.0;
  }
};

// E's real form in a pattern kept per mesh: 4 unknowns per vertex, or 2 at the `turned` vertices (the columns U
// of Sec. 5.7), each block of E written straight into its place (no triplets, no products of sparse matrices).
struct LayoutBlock {
  int j, k;  // vertices, j <= k
  int entry; // E's value index of the block's first complex entry (column 2k, row 2j)
  int slots; // index into slots: the value index of each of the block's columns' first row
};
struct BlockLayout {
  bool ready = false;
  std::vector<char> reduced;
  std::vector<int> offset; // #V + 1
  std::vector<LayoutBlock> blocks;
  std::vector<int> slots;
  Eigen::SparseMatrix<double> matrix; // the upper triangle; values of the last assemble()
  void build(const ComplexMatrix& E, const std::vector<char>& turned);
  void assemble(const ComplexMatrix& E, const std::vector<Eigen::Matrix<double, 4, 2>>& U);
};

} // namespace solver_detail

using namespace solver_detail;

// === Internals

struct SpinSolver::Internals {
  std::shared_ptr<const TriMesh> mesh;
  Status setup;
  SetupTimes setupTimes;

  Eigen::VectorXd faceArea, vertexArea;
  Eigen::VectorXd standardScale; // V = M_V^{-1/2} rescaled to mean 1 (Eq. 7)
  Eigen::VectorXd ones;
  Eigen::VectorXd cotW; // per edge
  std::unique_ptr<DiracAssembler> assembler;

  ComplexMatrix E, Enew, R;  // values of the factored matrix; preview scratch; right side of Eq. 6
  QuaternionCholesky factor; // of E + factorShift, quaternion-structured (quaternion_cholesky.h)
  bool factorValid = false;
  EigenVariant factorVariant = EigenVariant::Standard;
  double factorShift = 0;

  Eigen::SparseMatrix<double> laplacian; // full, for residuals
  // Last vertex pinned; factored once. Its nested-dissection order of the vertex graph is E's too (in 2x2
  // blocks): one ordering for both factorisations.
  SupernodalFactor<Eigen::SparseMatrix<double>, Eigen::Lower> lap{true};

  bool haveLambda = false;
  Eigen::VectorXcd lastLambda; // complex form of the last lambda (not scaled by V)
  // The rho lastLambda solves, while it is the last solve()'s (lastSolved()).
  Eigen::VectorXd solvedRho;
  bool solvedRhoValid = false;
  std::uint64_t solvedSerial = 0;
  // The smallest eigenvector of the factored matrix (scaled form), from the solve that factorised it: the
  // direction the factor amplifies most, deflated out of the preview's corrections.
  Eigen::VectorXcd factorVector;
  Eigen::MatrixXcd previewBasis, previewProducts; // #2V x 4 work space of preview(), kept between calls

  // The spurious kernel of D on a coarse open surface (spin_solver_kernel.cpp): with the free boundary, a
  // coarse open part (no interior vertex, a strip, a short cylinder) has exact discrete spin transformations of
  // rho = 0 besides the constants, so E's smallest eigenvector for a faint rho is any mix of them, far from the
  // identity. Their span K (the complex form, scaled as the standard variant's lambda-hat, orthonormal, closed
  // under J, orthogonal to the constants) is lifted out of the eigenproblem: the solve takes the smallest
  // eigenvector of E + sigma K K^H (sigma = E's mean diagonal), through the Woodbury identity with the factor
  // of E, so the result depends continuously on rho and rho -> 0 gives the identity.
  Eigen::MatrixXcd spuriousKernel; // #2V x k, empty when there is none (or the part is too large to look)
  void findSpuriousKernel();

  Status factorize(EigenVariant variant);
  void solveWithBoundary(const Eigen::VectorXd& rho, const SpinOptions& options, const CancelToken& cancel,
                         SpinResult& result, Stopwatch& sw);
  Eigen::MatrixX3d tangents(BoundaryTangent kind) const;
  BoundaryTangent boundaryTangentKind = BoundaryTangent::Outgoing; // of the last boundary solve
  // The unit target tangents of the boundary vertices of the last boundary-constrained solve (#V, zero inside):
  // the reconstruction makes every boundary edge parallel to the target at its start.
  Eigen::MatrixX3d boundaryTarget;
  Eigen::MatrixX3d boundaryTangentField;              // the T the targets turned (of boundaryTangentKind)
  Eigen::MatrixX3d boundaryNormals;                   // vertex normals of the mesh
  std::vector<Eigen::Matrix<double, 4, 2>> boundaryU; // per boundary vertex: U's columns W and W T~
  BlockLayout reducedLayout;                          // 4 unknowns inside, 2 at the boundary (turned by U)
  BlockLayout fullLayout;                             // 4 everywhere: Er, for the Schur route
  std::unique_ptr<BoundarySchur> schur;
  bool schurUnusable = false; // too large a boundary, or its analysis failed: the reduced matrix's own factor
  int schurLimit = 1200;      // boundary vertices, at most (setBoundarySchurLimit)
  Eigen::VectorXd schurRho;   // the rho the Schur route's factor is of
  SupernodalFactor<Eigen::SparseMatrix<double>, Eigen::Upper> boundaryFactor{true}; // the reduced matrix's own
  bool boundaryAnalyzed = false, boundaryFactorValid = false;
  Eigen::VectorXd boundaryFactorVector; // the last boundary solve's eigenvector (reduced, unit)
  bool boundaryReady() const { return (schur && schur->factored()) || boundaryFactorValid; }
  Status prepareBoundarySolves(const ComplexMatrix& Ecur, const Eigen::VectorXd* exactFor, SpinResult& result,
                               bool& exact);
  void boundarySolve(const Eigen::VectorXd& y, Eigen::VectorXd& x);
  Status boundaryColumns(const SpinOptions& options);
  Eigen::VectorXd toReduced(const Eigen::VectorXcd& lambdaComplex) const;
  Eigen::VectorXcd fromReduced(const Eigen::VectorXd& x) const;
  void previewWithBoundary(const Eigen::VectorXd& rho, const ComplexMatrix& Enew, const SpinOptions& options,
                           const CancelToken& cancel, SpinResult& result, Stopwatch& sw);
  Eigen::MatrixXd edgeCoupling;      // of the exact edge constraints, per edge set (constrainBoundaryEdges)
  std::vector<int> edgeCouplingKey;  // the edges (a, b, a, b, ...) it is of
  double constraintResidual = 0;     // of the last constrained reconstruction: worst |sin| of an edge's angle
  double boundaryEdgeWeightUsed = 0; // of the last constrained reconstruction (infinite: exact)
  Status constrainBoundaryEdges(Eigen::MatrixX3d& f, Eigen::MatrixX3d& multiplierTerm, double weight);
  Status reconstruct(const Eigen::VectorXcd& lambdaComplex, const SpinOptions& options, SpinResult& result);
  void finish(const Eigen::VectorXcd& lambdaComplex, const SpinOptions& options, SpinResult& result, Stopwatch& sw);
};

// A mesh of several parts (spin_solver_parts.cpp).
struct SpinSolver::Parts {
  struct Part {
    std::shared_ptr<TriMesh> mesh;
    std::vector<int> vertices, faces;   // the part's vertex / face i is the whole mesh's vertices[i] / faces[i]
    std::unique_ptr<SpinSolver> solver; // null for a rigid part
    double area = 0;
  };
  std::vector<Part> parts;
};

} // namespace spin
