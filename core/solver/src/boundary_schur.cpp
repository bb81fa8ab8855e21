#include "boundary_schur.h"

#include "factorization_count.h"
#include "spin/numerics/cholmod_threads.h"

#include <Eigen/CholmodSupport>
#include <algorithm>

// LAPACK and BLAS in OpenBLAS (which the project links for CHOLMOD).
extern "C" {
void dpotrf_(const char* uplo, const int* n, double* a, const int* lda, int* info);
void dpotrs_(const char* uplo, const int* n, const int* nrhs, const double* a, const int* lda, double* b,
             const int* ldb, int* info);
void dlauum_(const char* uplo, const int* n, double* a, const int* lda, int* info);
}

namespace spin::solver_detail {

BoundarySchur::BoundarySchur() {
  cholmod_start(&common_);
  common_.print = 0;
}

BoundarySchur::~BoundarySchur() {
  for (cholmod_dense** d : {&rhs_, &x_, &work1_, &work2_})
    if (*d) cholmod_free_dense(d, &common_);
  if (L_) cholmod_free_factor(&L_, &common_);
  cholmod_finish(&common_);
}

std::size_t BoundarySchur::denseBytes() const {
  return static_cast<std::size_t>(L22_.size() + Z_.size() + S_.size()) * sizeof(double);
}

Status BoundarySchur::analyze(const Eigen::SparseMatrix<double>& upper, const std::vector<int>& boundary,
                              const std::vector<int>& reducedOffset) {
  if (L_) cholmod_free_factor(&L_, &common_);
  factored_ = false;
  const int n = static_cast<int>(upper.rows()), nV = n / 4;
  std::vector<char> onBoundary(nV, 0);
  for (int v : boundary) onBoundary[v] = 1;
  nBoundary_ = 4 * static_cast<int>(boundary.size());
  nInterior_ = n - nBoundary_;
  if (nInterior_ <= 0 || nBoundary_ <= 0) return Status::invalid("no interior or no boundary");
  // The interior block alone, for its nested-dissection order.
  std::vector<int> interior, position(n, -1);
  for (int v = 0; v < nV; ++v)
    if (!onBoundary[v])
      for (int k = 0; k < 4; ++k)
        position[4 * v + k] = static_cast<int>(interior.size()), interior.push_back(4 * v + k);
  std::vector<Eigen::Triplet<double>> t;
  for (int c = 0; c < upper.outerSize(); ++c)
    for (Eigen::SparseMatrix<double>::InnerIterator it(upper, c); it; ++it)
      if (position[it.row()] >= 0 && position[c] >= 0) t.emplace_back(position[it.row()], position[c], 1.0);
  Eigen::SparseMatrix<double> A(nInterior_, nInterior_);
  A.setFromTriplets(t.begin(), t.end());
  const Eigen::SparseMatrix<double>& interiorUpper = A;
  cholmod_sparse a = Eigen::viewAsCholmod(interiorUpper.selfadjointView<Eigen::Upper>());
  common_.nmethods = 1;
  common_.method[0].ordering = CHOLMOD_NESDIS;
  common_.postorder = 1;
  common_.supernodal = CHOLMOD_SUPERNODAL;
  cholmod_factor* order = cholmod_analyze(&a, &common_);
  if (!order) return Status::fail(StatusCode::FactorizationFailed, "the interior ordering failed");
  perm_.resize(n);
  const int* interiorPerm = static_cast<const int*>(order->Perm);
  for (int p = 0; p < nInterior_; ++p) perm_[p] = interior[interiorPerm[p]];
  cholmod_free_factor(&order, &common_);
  for (std::size_t b = 0; b < boundary.size(); ++b)
    for (int k = 0; k < 4; ++k) perm_[nInterior_ + 4 * static_cast<int>(b) + k] = 4 * boundary[b] + k;
  // Er in that order, as given: no postordering, which could move an interior part after the boundary.
  common_.nmethods = 1;
  common_.method[0].ordering = CHOLMOD_GIVEN;
  common_.postorder = 0;
  common_.nrelax[0] = 16;
  common_.nrelax[1] = 48;
  common_.nrelax[2] = 128;
  cholmod_sparse e = Eigen::viewAsCholmod(upper.selfadjointView<Eigen::Upper>());
  L_ = cholmod_analyze_p(&e, perm_.data(), nullptr, 0, &common_);
  if (!L_) return Status::fail(StatusCode::FactorizationFailed, "the boundary-last analysis failed");
  const int* used = static_cast<const int*>(L_->Perm);
  if (!L_->is_super || !std::equal(perm_.begin(), perm_.end(), used)) {
    cholmod_free_factor(&L_, &common_);
    return Status::fail(StatusCode::FactorizationFailed, "the boundary-last order was not kept");
  }
  reducedOf_.resize(nInterior_);
  for (int p = 0; p < nInterior_; ++p) reducedOf_[p] = reducedOffset[perm_[p] / 4] + perm_[p] % 4;
  boundary_ = boundary;
  boundaryReduced_.resize(boundary.size());
  for (std::size_t b = 0; b < boundary.size(); ++b) boundaryReduced_[b] = reducedOffset[boundary[b]];
  return Status::success();
}

Status BoundarySchur::factorize(const Eigen::SparseMatrix<double>& upper, double shift) {
  limitCholmodOpenMPThreads();
  factored_ = false;
  if (!L_) return Status::fail(StatusCode::InternalError, "not analysed");
  cholmod_sparse e = Eigen::viewAsCholmod(upper.selfadjointView<Eigen::Upper>());
  double beta[2] = {shift, 0};
  countFactorization();
  cholmod_factorize_p(&e, beta, nullptr, 0, L_, &common_);
  if (common_.status != CHOLMOD_OK || L_->minor < L_->n)
    return Status::fail(StatusCode::FactorizationFailed, "the boundary-constrained E is not definite");
  // L22: the trailing nBoundary_ columns and rows of the supernodal factor.
  const int nI = nInterior_, nB = nBoundary_;
  L22_.setZero(nB, nB);
  const int* super = static_cast<const int*>(L_->super);
  const int* pi = static_cast<const int*>(L_->pi);
  const int* px = static_cast<const int*>(L_->px);
  const int* s = static_cast<const int*>(L_->s);
  const double* x = static_cast<const double*>(L_->x);
  for (std::size_t k = 0; k < L_->nsuper; ++k) {
    const int k1 = super[k], k2 = super[k + 1];
    if (k2 <= nI) continue;
    const int nrow = pi[k + 1] - pi[k];
    for (int j = std::max(k1, nI); j < k2; ++j)
      for (int r = j - k1; r < nrow; ++r) {
        const int i = s[pi[k] + r];
        if (i >= nI) L22_(i - nI, j - nI) = x[px[k] + (j - k1) * nrow + r];
      }
  }
  // Z = L22 L22^T with LAPACK's triangular product (U U^T for upper U): reversed, L22 is upper triangular.
  Z_ = L22_.reverse();
  int info = 0;
  const char up = 'U';
  dlauum_(&up, &nB, Z_.data(), &nB, &info);
  if (info != 0) return Status::fail(StatusCode::FactorizationFailed, "the boundary Schur complement failed");
  Z_ = Z_.reverse().eval();
  Z_.triangularView<Eigen::StrictlyUpper>() = Z_.transpose().eval(); // the lower triangle is Z's
  factored_ = true;
  return Status::success();
}

Status BoundarySchur::setColumns(const std::vector<Eigen::Matrix<double, 4, 2>>& U) {
  const int nb = static_cast<int>(boundary_.size()), ns = 2 * nb;
  U_.resize(nb);
  for (int b = 0; b < nb; ++b) U_[b] = U[boundary_[b]];
  // W = Z U (columns block by block), then S = U^T W.
  Eigen::MatrixXd W(nBoundary_, ns);
  for (int b = 0; b < nb; ++b) W.middleCols<2>(2 * b).noalias() = Z_.middleCols<4>(4 * b) * U_[b];
  S_.resize(ns, ns);
  for (int a = 0; a < nb; ++a) S_.middleRows<2>(2 * a).noalias() = U_[a].transpose() * W.middleRows<4>(4 * a);
  int info = 0;
  const char lo = 'L';
  dpotrf_(&lo, &ns, S_.data(), &ns, &info);
  if (info != 0)
    return Status::fail(StatusCode::FactorizationFailed, "the boundary's Schur complement is not definite");
  return Status::success();
}

void BoundarySchur::solve(const Eigen::VectorXd& y, Eigen::VectorXd& out) {
  const int n = nInterior_ + nBoundary_, nI = nInterior_, nb = static_cast<int>(boundary_.size()), ns = 2 * nb;
  if (!rhs_) rhs_ = cholmod_zeros(n, 1, CHOLMOD_REAL, &common_);
  double* b = static_cast<double*>(rhs_->x);
  for (int p = 0; p < nI; ++p) b[p] = y[reducedOf_[p]];
  std::fill(b + nI, b + n, 0.0);
  // Forward: L [z_I; q] = [y_I; 0], so L21 z_I = -L22 q.
  cholmod_solve2(CHOLMOD_L, L_, rhs_, nullptr, &x_, nullptr, &work1_, &work2_, &common_);
  double* z = static_cast<double*>(x_->x);
  const Eigen::Map<const Eigen::VectorXd> q(z + nI, nBoundary_);
  const Eigen::VectorXd t = -(L22_.triangularView<Eigen::Lower>() * q);
  // The boundary's reduced unknowns: S x_b = y_b - U^T L21 z_I.
  Eigen::VectorXd xb(ns);
  for (int a = 0; a < nb; ++a)
    xb.segment<2>(2 * a) = y.segment<2>(boundaryReduced_[a]) - U_[a].transpose() * t.segment<4>(4 * a);
  int info = 0, one = 1;
  const char lo = 'L';
  dpotrs_(&lo, &ns, &one, S_.data(), &ns, xb.data(), &ns, &info);
  // Backward: L^T [x_I; U x_b] = [z_I; L22^T U x_b].
  Eigen::VectorXd ub(nBoundary_);
  for (int a = 0; a < nb; ++a) ub.segment<4>(4 * a) = U_[a] * xb.segment<2>(2 * a);
  const Eigen::VectorXd w = L22_.triangularView<Eigen::Lower>().transpose() * ub;
  std::copy(z, z + nI, b);
  std::copy(w.data(), w.data() + nBoundary_, b + nI);
  cholmod_solve2(CHOLMOD_Lt, L_, rhs_, nullptr, &x_, nullptr, &work1_, &work2_, &common_);
  const double* xi = static_cast<const double*>(x_->x);
  out.resize(y.size());
  for (int p = 0; p < nI; ++p) out[reducedOf_[p]] = xi[p];
  for (int a = 0; a < nb; ++a) out.segment<2>(boundaryReduced_[a]) = xb.segment<2>(2 * a);
}

} // namespace spin::solver_detail
