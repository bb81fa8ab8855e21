#pragma once
// The quaternionic operators of the paper (Sec. 5.2-5.5) and the fast assembly of the eigenproblem matrix.
//
//   D   (Eq. 5)  |F| x |V|, D_ij = -e_j / (2 A_i), e_j the edge of face i opposite vertex j, counter-clockwise
//   B   (5.3)    |F| x |V|, B_ij = 1/3 for the corners of face i;  R = P B with P = diag(rho)
//   A = D - R    the discrete (D - rho)
//   M_F, M_V     (5.4) face areas; one third of the incident areas. Adjoint X* = X^H M_F.
//
// The solver never forms these quaternion matrices: DiracAssembler writes E = S A^H M_F A S (S a diagonal
// vertex scaling: M_V^{-1/2} rescaled to mean 1 for Eq. 7, the identity for SpinXForm's E and for the left side
// of Eq. 6) straight into a fixed complex Hermitian pattern (see quaternion.h), upper triangle only. The real
// 4|V| forms below exist to check it.

#include "spin/mesh/tri_mesh.h"
#include "spin/numerics/quaternion.h"

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <complex>
#include <vector>

namespace spin {

using ComplexMatrix = Eigen::SparseMatrix<std::complex<double>, Eigen::ColMajor, int>;

// === Quaternion vectors <-> complex form
/// #V by 4 quaternions (w x y z per row) -> 2#V complex vector (r1, r2 per vertex; quaternion.h).
Eigen::VectorXcd toComplexForm(const Eigen::MatrixX4d& q);
/// Inverse of toComplexForm.
Eigen::MatrixX4d fromComplexForm(const Eigen::VectorXcd& c);

// === Real 4x4-block forms (paper Sec. 5.1), for checks and small problems
Eigen::SparseMatrix<double> diracReal(const TriMesh& mesh);     // D: 4#F by 4#V
Eigen::SparseMatrix<double> averagingReal(const TriMesh& mesh); // B: 4#F by 4#V
Eigen::SparseMatrix<double> faceMassReal(const TriMesh& mesh);  // M_F: 4#F by 4#F

/// Which Hermitian matrix a DiracAssembler writes.
enum class DiracProduct {
  AhMA,   // S A^H M_F A S: the left side of Eq. 6 and 7 (positive semi-definite)
  BhMASym // (B^H M_F A + (B^H M_F A)^H) / 2: the right side of Eq. 6 (exactly B^H M_F A on closed meshes)
};

/// Builds the sparsity pattern of E once per mesh and scatters new values into it for every rho.
class DiracAssembler {
public:
  explicit DiracAssembler(const TriMesh& mesh);

  /// A matrix with E's pattern (upper triangle of the 2#V complex Hermitian form), values zero.
  const ComplexMatrix& pattern() const { return pattern_; }

  /// Writes the product for rhoPerFace (#F) and vertexScale (#V, S's diagonal) into E, which must have
  /// pattern()'s structure (a copy of it). Only values change; no allocation.
  void assemble(const Eigen::VectorXd& rhoPerFace, const Eigen::VectorXd& vertexScale, DiracProduct product,
                ComplexMatrix& E) const;

  int nVertices() const { return nVertices_; }

private:
  int nVertices_ = 0;
  Eigen::MatrixX3i F_;
  Eigen::VectorXd area_;           // #F
  std::vector<Eigen::Vector3d> e_; // 3 per face: edge opposite corner c, counter-clockwise
  // Per face: for the pairs (0,1), (1,2), (2,0) the value offsets of (2j,2k) and (2j,2k+1) with j<k, and
  // whether corner order was swapped to make j<k; for the corners the offsets of (2v,2v) and (2v+1,2v+1).
  struct FaceSlots {
    int pair[3][2];
    bool swapped[3];
    int diag[3][2];
  };
  std::vector<FaceSlots> slots_;
  ComplexMatrix pattern_;
};

/// E x for E stored as the upper triangle of a Hermitian matrix.
Eigen::VectorXcd hermitianProduct(const ComplexMatrix& upper, const Eigen::VectorXcd& x);

/// Right multiplication by the quaternion j in the complex form q = c0 + j c1 (quaternion.h):
/// q j = -conj(c1) + j conj(c0). Antiunitary with J^2 = -1; it commutes with every quaternion matrix acting from
/// the left (the Dirac operators, E, their factors), and J x is orthogonal to x in any such inner product: x and
/// J x span the quaternionic line of x, and every eigenvalue of such a matrix is double in the complex form.
Eigen::VectorXcd quaternionJ(const Eigen::VectorXcd& x);

} // namespace spin
