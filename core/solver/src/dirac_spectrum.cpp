// The dense block operations (basis products, Rayleigh-Ritz) run through the optimised BLAS.
#define EIGEN_USE_BLAS
#include "spin/solver/dirac_spectrum.h"

#include "spin/numerics/cholmod_threads.h"
#include "spin/numerics/dirac.h"

#include <Eigen/CholmodSupport>
#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <random>
#include <tuple>
#include <vector>

#include <nlohmann/json.hpp>

namespace spin {

namespace {

using Block = Eigen::MatrixXcd;

} // namespace
} // namespace spin

// LAPACK's MRRR Hermitian eigensolver (in OpenBLAS, which the project links): eigenvalues, and eigenvectors of
// an index range only, from a blocked (BLAS-3) tridiagonal reduction.
extern "C" void zheevr_(const char* jobz, const char* range, const char* uplo, const int* n, std::complex<double>* a,
                        const int* lda, const double* vl, const double* vu, const int* il, const int* iu,
                        const double* abstol, int* m, double* w, std::complex<double>* z, const int* ldz, int* isuppz,
                        std::complex<double>* work, const int* lwork, double* rwork, const int* lrwork, int* iwork,
                        const int* liwork, int* info, std::size_t, std::size_t, std::size_t);

namespace spin {
namespace {

/// Eigenvalues (ascending) of the Hermitian A, and with `vectors` the eigenvectors of the 1-based index range
/// [il, iu] (all values are returned only without vectors). A is overwritten. @return false when LAPACK fails.
// Debian 12's OpenBLAS 0.3.21 zgemv_n Haswell kernel (called by zheevr's reduction, zlatrd) reads up to a column
// past the end of its matrix (OpenBLAS issue 4013): harmless while the next bytes are mapped, a segfault when the
// matrix or the workspace ends a thread's malloc arena (the spectrum on a worker thread, as the Python module
// runs it). So the matrix and the workspace each get kOverread spare columns of n after their end.
constexpr int kOverread = 4;

bool hermitianEigen(Eigen::MatrixXcd& A, bool vectors, int il, int iu, Eigen::VectorXd& values, Eigen::MatrixXcd& Z) {
  const int n = static_cast<int>(A.rows());
  Eigen::MatrixXcd padded(n, n + kOverread);
  padded.leftCols(n) = A;
  padded.rightCols(kOverread).setZero();
  const char jobz = vectors ? 'V' : 'N', range = vectors ? 'I' : 'A', uplo = 'U';
  const double vl = 0, vu = 0, abstol = 0; // 0: LAPACK's default (eps times the norm)
  int found = 0, info = 0;
  values.resize(n);
  Z.resize(vectors ? n : 1, vectors ? std::max(1, iu - il + 1) : 1);
  std::vector<int> isuppz(2 * std::max(1, n));
  const int ldz = static_cast<int>(Z.rows());
  // Workspace query, then the call.
  std::complex<double> workSize;
  double rworkSize = 0;
  int iworkSize = 0, query = -1;
  zheevr_(&jobz, &range, &uplo, &n, padded.data(), &n, &vl, &vu, &il, &iu, &abstol, &found, values.data(), Z.data(),
          &ldz, isuppz.data(), &workSize, &query, &rworkSize, &query, &iworkSize, &query, &info, 1, 1, 1);
  if (info != 0) return false;
  const int lwork = static_cast<int>(workSize.real()), lrwork = static_cast<int>(rworkSize), liwork = iworkSize;
  std::vector<std::complex<double>> work(std::max(1, lwork) + static_cast<std::size_t>(kOverread) * (n + 1));
  std::vector<double> rwork(std::max(1, lrwork));
  std::vector<int> iwork(std::max(1, liwork));
  zheevr_(&jobz, &range, &uplo, &n, padded.data(), &n, &vl, &vu, &il, &iu, &abstol, &found, values.data(), Z.data(),
          &ldz, isuppz.data(), work.data(), &lwork, rwork.data(), &lrwork, iwork.data(), &liwork, &info, 1, 1, 1);
  A = padded.leftCols(n); // overwritten, as zheevr leaves it
  if (info != 0) return false;
  values.conservativeResize(found);
  return true;
}

// Blocks are J-paired: column 2k+1 is J of column 2k. Every operator here (L, R, the factor of L, the projection
// onto a paired basis) commutes with J, so only the even columns are computed and the odd ones follow.
void fillPairs(Block& X) {
  for (Eigen::Index c = 0; c + 1 < X.cols(); c += 2) X.col(c + 1) = quaternionJ(X.col(c));
}
Block productPairs(const ComplexMatrix& upper, const Block& X) {
  Block Y(X.rows(), X.cols());
  for (Eigen::Index c = 0; c + 1 < X.cols(); c += 2) Y.col(c) = hermitianProduct(upper, X.col(c));
  fillPairs(Y);
  return Y;
}

// Removes the constant quaternion fields (complex form: (1, 0) and (0, 1) at every vertex).
void deflateConstants(Block& X) {
  const int nV = static_cast<int>(X.rows() / 2);
  for (int c = 0; c < X.cols(); ++c)
    for (int k = 0; k < 2; ++k) {
      std::complex<double> mean = 0;
      for (int v = 0; v < nV; ++v) mean += X(2 * v + k, c);
      mean /= nV;
      for (int v = 0; v < nV; ++v) X(2 * v + k, c) -= mean;
    }
}

// Makes the columns of X orthonormal in the inner product <x, y> = x^H L y (LX = L X, updated alike).
// Returns false when X is (numerically) rank deficient.
// X must be J-paired; Gram-Schmidt in the interleaved order (x1, J x1, x2, J x2, ...) keeps it paired (J x_k is
// orthogonal to x_k and to everything J-invariant before it), so the result is paired up to rounding, which
// fillPairs then removes.
bool orthonormalize(const ComplexMatrix& L, Block& X, Block& LX) {
  LX = productPairs(L, X);
  Eigen::MatrixXcd G = X.adjoint() * LX;
  G = 0.5 * (G + G.adjoint());
  Eigen::LLT<Eigen::MatrixXcd> llt(G);
  if (llt.info() != Eigen::Success) return false;
  const Eigen::MatrixXcd Rinv = llt.matrixU().solve(Eigen::MatrixXcd::Identity(G.rows(), G.cols()));
  X = X * Rinv;
  LX = LX * Rinv;
  fillPairs(X);
  fillPairs(LX);
  return true;
}

} // namespace

DiracSpectrum diracSpectrum(const TriMesh& mesh, int K, double tolerance, const CancelToken& cancel,
                            const SpectrumProgress& progress) {
  const auto start = std::chrono::steady_clock::now();
  const auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  if (progress) progress(0.0, "factorising D*D");
  DiracSpectrum out;
  if (K < 1) return out.status = Status::invalid("ask for at least one eigenvalue"), out;
  if (!mesh.closed())
    return out.status = Status::invalid("the Dirac spectrum needs a closed mesh (B*D is Hermitian only there)"), out;
  const int nV = mesh.nVertices(), n = 2 * nV;
  if (K > nV - 1) return out.status = Status::invalid("the mesh has too few vertices for that many eigenvalues"), out;

  // L = D^H M_F D and R = B^H M_F D (rho = 0), upper triangles of the complex form.
  DiracAssembler assembler(mesh);
  ComplexMatrix L = assembler.pattern(), R = assembler.pattern();
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(mesh.nFaces()), ones = Eigen::VectorXd::Ones(nV);
  assembler.assemble(zero, ones, DiracProduct::AhMA, L);
  assembler.assemble(zero, ones, DiracProduct::BhMASym, R);
  double meanDiag = 0;
  for (int c = 0; c < n; ++c) meanDiag += L.valuePtr()[L.outerIndexPtr()[c + 1] - 1].real();
  meanDiag /= n;
  Eigen::CholmodSupernodalLLT<ComplexMatrix, Eigen::Upper> factor;
  factor.cholmod().print = 0;
  factor.setShift(1e-10 * meanDiag); // L is singular on the constants, which are deflated anyway
  limitCholmodOpenMPThreads();
  factor.compute(L);
  if (factor.info() != Eigen::Success)
    return out.status = Status::fail(StatusCode::FactorizationFailed, "D*D could not be factorised"), out;

  // The constants: gamma = 0, four real copies.
  out.eigenvalues.push_back(0.0);
  out.vectors.push_back(Eigen::MatrixX4d::Zero(nV, 4));
  out.vectors.back().col(0).setOnes();
  out.residuals.push_back(0.0);
  // In the complex form every quaternionic eigenvalue is exactly double (lambda and lambda j), and a block
  // method finds both copies: look for twice as many and keep one of each pair.
  const int wanted = 2 * (K - 1);
  if (wanted == 0) return out;

  // Block Lanczos on S = (D*D)^{-1} B*D in the D*D inner product, with full reorthogonalisation.
  const int b = 8;
  const int maxVectors = std::min(n - 2, 8 * wanted + 512);
  const double factorSeconds = elapsed();
  // The fraction of the run's time done, for `progress`. The basis size the run ends at starts from what it
  // was on spheres of 16k and 64k vertices (about 4.5 vectors per wanted value plus 64) and grows when the
  // Ritz values settle more slowly; the time to reach it is extrapolated from the time so far as
  // alpha m + beta m^2 (a solve per vector, and a reorthogonalisation that grows with the basis).
  double expectedVectors = 4.5 * wanted + 64, shown = 0;
  int noneSettledAt = 0;
  std::vector<double> lanczosSeconds; // after each block
  auto report = [&](int m, const char* stage) {
    if (!progress) return;
    const double t = elapsed() - factorSeconds;
    lanczosSeconds.push_back(t);
    expectedVectors = std::max(expectedVectors, static_cast<double>(m + b));
    double predicted = t * expectedVectors / m; // linear until there are two points to fit
    const size_t blocksDone = lanczosSeconds.size();
    if (blocksDone >= 4) {
      const double h = static_cast<double>(b * (blocksDone / 2)), th = lanczosSeconds[blocksDone / 2 - 1];
      const double beta = std::max(0.0, (t - th * m / h) / (static_cast<double>(m) * m - h * m));
      const double alpha = std::max(0.0, (t - beta * m * m) / m);
      predicted = alpha * expectedVectors + beta * expectedVectors * expectedVectors;
    }
    shown = std::max(shown, std::min(0.99, elapsed() / std::max(factorSeconds + predicted, 1e-9)));
    progress(shown, stage);
  };
  std::mt19937 rng(12345);
  std::normal_distribution<double> gauss;
  Block X(n, b);
  for (int i = 0; i < X.size(); ++i) X.data()[i] = {gauss(rng), gauss(rng)};
  fillPairs(X); // b / 2 random directions and their J images: the basis stays J-invariant
  deflateConstants(X);
  Block LX;
  if (!orthonormalize(L, X, LX)) return out.status = Status::fail(StatusCode::InternalError, "bad start block"), out;
  // The basis and its products, allocated once (growing them block by block copied them every time).
  Block Q(n, maxVectors + b), LQ(n, maxVectors + b), RQ(n, maxVectors + b);
  Eigen::MatrixXcd T = Eigen::MatrixXcd::Zero(maxVectors + b, maxVectors + b); // upper triangle used
  int nextCheck = 2 * wanted + 2 * b;
  std::vector<double> previousTheta;
  bool settledNow = false;
  int checkedAt = -1;
  Eigen::Index basisSize = 0;
  // The Hermitian T of the first m vectors, for LAPACK (its upper triangle is what zheevr reads).
  auto projected = [&](int m) { return Eigen::MatrixXcd(T.topLeftCorner(m, m)); };
  Eigen::VectorXd theta;
  Eigen::MatrixXcd Y;
  for (int blocks = 0;; ++blocks) {
    if (cancel.cancelled()) return out.status = Status::cancelled("the Dirac spectrum was cancelled"), out;
    // Append X to the basis; extend T = Q^H R Q by the new columns and rows.
    const int m0 = static_cast<int>(basisSize);
    const Block RX = productPairs(R, X);
    Q.middleCols(m0, b) = X;
    LQ.middleCols(m0, b) = LX;
    RQ.middleCols(m0, b) = RX;
    const int m = m0 + b;
    basisSize = m;
    // T's new columns (its upper triangle is used), for the even columns x; those of J x follow from the pairs
    // of the basis (q, J q): q^H R J x = -conj((J q)^H R x) and (J q)^H R J x = conj(q^H R x).
    {
      Block RXe(n, b / 2);
      for (int k = 0; k < b / 2; ++k) RXe.col(k) = RX.col(2 * k);
      const Eigen::MatrixXcd Te = Q.leftCols(m).adjoint() * RXe;
      for (int k = 0; k < b / 2; ++k) {
        T.block(0, m0 + 2 * k, m, 1) = Te.col(k);
        for (int i = 0; i + 1 < m; i += 2) {
          T(i, m0 + 2 * k + 1) = -std::conj(Te(i + 1, k));
          T(i + 1, m0 + 2 * k + 1) = std::conj(Te(i, k));
        }
      }
    }

    // Converged? Check every few blocks once the basis can hold the wanted pairs.
    const bool last = m + b > maxVectors;
    if (m >= nextCheck || last) {
      // Checks are dense m x m eigensolves: every tenth of the basis (a quarter went up to 160 vectors past
      // convergence). The residuals are computed once the wanted Ritz values change by less than 1e-6 between
      // checks (measured on the sphere: residuals 8e-7 there; 1e-9 waited 80 vectors longer); a failed residual
      // test only means going on.
      nextCheck = m + std::max(b, m / 10);

      // Eigenvalues only first (several times cheaper): vectors and residuals once the wanted ones settle.
      Eigen::MatrixXcd A = projected(m);
      if (!hermitianEigen(A, false, 0, 0, theta, Y))
        return out.status = Status::fail(StatusCode::InternalError, "LAPACK zheevr failed"), out;
      std::vector<double> wantedTheta;
      {
        std::vector<double> mags;
        for (int i = 0; i < m; ++i) mags.push_back(theta[i]);
        std::sort(mags.begin(), mags.end(), [](double p, double q) { return std::abs(p) > std::abs(q); });
        wantedTheta.assign(mags.begin(), mags.begin() + std::min<int>(wanted, m));
      }
      bool settled = previousTheta.size() == wantedTheta.size();
      int nSettled = 0;
      for (size_t k = 0; k < wantedTheta.size() && k < previousTheta.size(); ++k)
        if (std::abs(wantedTheta[k] - previousTheta[k]) <= 1e-6 * std::abs(wantedTheta[k])) ++nSettled;
      settled = settled && nSettled == static_cast<int>(wantedTheta.size());
      if (nSettled == 0) noneSettledAt = m;
      if (settled) // the residuals are tested now; one more check if they fail
        expectedVectors = std::max(expectedVectors, static_cast<double>(nextCheck));
      else if (nSettled > 0)
        expectedVectors = std::max(
            expectedVectors, 1.25 * (noneSettledAt + (m - noneSettledAt) * static_cast<double>(wanted) / nSettled));
      settledNow = settled;
      checkedAt = m;
      previousTheta = wantedTheta;
    }
    if ((m == checkedAt && settledNow) || last) {
      // The wanted Ritz values are those of largest |theta|: the q most negative and the p most positive
      // (ascending values). Their vectors only, in two index ranges.
      Eigen::MatrixXcd A = projected(m);
      Eigen::VectorXd all = theta; // the check at this m computed them already, unless this is the last block
      if (checkedAt != m && !hermitianEigen(A, false, 0, 0, all, Y))
        return out.status = Status::fail(StatusCode::InternalError, "LAPACK zheevr failed"), out;
      int lo = 0, hi = m - 1; // take from both ends, the larger |theta| first
      for (int k = 0; k < wanted; ++k) (std::abs(all[lo]) >= std::abs(all[hi]) ? ++lo : --hi);
      const int q = lo, p = m - 1 - hi;
      Eigen::MatrixXcd vectors(m, q + p);
      Eigen::VectorXd values(q + p);
      for (const auto& [il, iu, at] : {std::tuple{1, q, 0}, std::tuple{m - p + 1, m, q}}) {
        if (iu < il) continue;
        Eigen::MatrixXcd B = projected(m);
        Eigen::VectorXd w;
        if (!hermitianEigen(B, true, il, iu, w, Y) || w.size() != iu - il + 1)
          return out.status = Status::fail(StatusCode::InternalError, "LAPACK zheevr failed"), out;
        vectors.middleCols(at, iu - il + 1) = Y;
        values.segment(at, iu - il + 1) = w;
      }
      // Residuals with the true operators, for one vector of each pair (the wanted values ascending: the q
      // negative ones, then the p positive ones; the copies x and xj of a pair are adjacent and have the same
      // residual, since J commutes with both operators).
      const int half = (q + p) / 2;
      Eigen::MatrixXcd one(m, half);
      for (int k = 0; k < half; ++k) one.col(k) = vectors.col(2 * k);
      const Block LX2 = LQ.leftCols(m) * one, RX2 = RQ.leftCols(m) * one;
      bool allConverged = true;
      std::vector<double> residual(half);
      for (int k = 0; k < half; ++k) {
        const double gamma = 1.0 / values[2 * k];
        residual[k] = (LX2.col(k) - gamma * RX2.col(k)).norm() / (std::abs(gamma) * RX2.col(k).norm());
        allConverged = allConverged && residual[k] < tolerance;
      }
      const bool all2 = allConverged;
      if (all2 || last) {
        std::vector<int> chosen(q + p);
        std::iota(chosen.begin(), chosen.end(), 0);
        const Block X2 = Q.leftCols(m) * one;
        for (int k = 0; k < half; ++k) {
          out.eigenvalues.push_back(1.0 / values[2 * k]);
          out.vectors.push_back(fromComplexForm(X2.col(k)));
          out.residuals.push_back(residual[k]);
        }
        for (size_t k = 0; k + 1 < chosen.size(); k += 2) { // a pair must really be one double eigenvalue
          const double a = 1.0 / values[chosen[k]], c = 1.0 / values[chosen[k + 1]];
          if (std::abs(a - c) > 1e-6 * std::max(1.0, std::abs(a)))
            out.status = Status::fail(StatusCode::InternalError, "complex eigenvalues did not pair up");
        }
        if (!all2)
          out.status = Status::fail(StatusCode::NotConverged, "the Dirac spectrum did not converge within " +
                                                                  std::to_string(m) + " Lanczos vectors");
        break;
      }
    }

    report(m, "Lanczos iteration");

    // Next block: W = S X, reorthogonalised twice against the basis, then L-orthonormalised.
    // Only the even columns are solved: the factor of L commutes with J.
    Block W(n, b);
    {
      Block even(n, b / 2);
      for (int k = 0; k < b / 2; ++k) even.col(k) = RX.col(2 * k);
      const Block solved = factor.solve(even);
      for (int k = 0; k < b / 2; ++k) W.col(2 * k) = solved.col(k);
      fillPairs(W);
    }
    out.solves += b / 2;
    deflateConstants(W);
    // Reorthogonalisation against the basis, twice (one pass whose coefficients came from T, or a second pass
    // only when a column lost half its norm, both measured: the 55k-vertex sphere then stopped converging, the
    // factor's shift making L-orthogonality drift), on the even columns only: the basis is J-invariant, so the
    // projection commutes with J.
    {
      const int h = b / 2;
      Block We(n, h);
      for (int k = 0; k < h; ++k) We.col(k) = W.col(2 * k);
      for (int pass = 0; pass < 2; ++pass) {
        const Eigen::MatrixXcd C = LQ.leftCols(m).adjoint() * We;
        We.noalias() -= Q.leftCols(m) * C;
      }
      for (int k = 0; k < h; ++k) W.col(2 * k) = We.col(k);
      fillPairs(W);
    }
    if (!orthonormalize(L, W, LX)) { // breakdown: continue with fresh random directions
      for (int i = 0; i < W.size(); ++i) W.data()[i] = {gauss(rng), gauss(rng)};
      fillPairs(W);
      deflateConstants(W);
      for (int pass = 0; pass < 2; ++pass) W.noalias() -= Q.leftCols(m) * (LQ.leftCols(m).adjoint() * W);
      if (!orthonormalize(L, W, LX))
        return out.status = Status::fail(StatusCode::InternalError, "the Lanczos basis broke down"), out;
    }
    X = W;
  }
  // Ascending by |gamma| (the constants first).
  std::vector<int> idx(out.eigenvalues.size());
  std::iota(idx.begin(), idx.end(), 0);
  std::stable_sort(idx.begin(), idx.end(),
                   [&](int a, int c) { return std::abs(out.eigenvalues[a]) < std::abs(out.eigenvalues[c]); });
  DiracSpectrum sorted;
  sorted.status = out.status;
  sorted.solves = out.solves;
  for (int i : idx) {
    sorted.eigenvalues.push_back(out.eigenvalues[i]);
    sorted.vectors.push_back(std::move(out.vectors[i]));
    sorted.residuals.push_back(out.residuals[i]);
  }
  sorted.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return sorted;
}

std::string meshSummaryJson(const TriMesh& m) {
  // The genus and the boundary loops are null where they are not defined (a mesh with problems: loops need a
  // manifold, consistently oriented surface), and the genus is given per part for several.
  nlohmann::json j = {
      {"vertices", m.nVertices()},
      {"faces", m.nFaces()},
      {"edges", m.nEdges()},
      {"boundary_loops", m.genusDefined() ? nlohmann::json(m.nBoundaryLoops()) : nlohmann::json(nullptr)},
      {"genus", m.genusDefined() ? nlohmann::json(m.genus) : nlohmann::json(nullptr)},
      {"components", m.nComponents},
      {"euler_characteristic", m.eulerCharacteristic},
      {"has_uv", m.hasUV}};
  if (m.nComponents > 1) j["part_genus"] = m.partGenus;
  return j.dump();
}

std::string spectrumJson(const DiracSpectrum& spec, const TriMesh& mesh, const std::string& input, int K) {
  std::vector<double> real;
  for (double g : spec.eigenvalues) real.insert(real.end(), 4, g); // lambda q for every quaternion q
  nlohmann::json j = {{"command", "spectrum"},
                      {"input", input},
                      {"count", K},
                      {"eigenvalues", real},
                      {"quaternionic", spec.eigenvalues},
                      {"residuals", spec.residuals},
                      {"solves", spec.solves},
                      {"seconds", spec.seconds}};
  j.update(nlohmann::json::parse(meshSummaryJson(mesh)));
  return j.dump(2);
}

} // namespace spin
