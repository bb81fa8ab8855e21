// The dense block operations (basis products, Rayleigh-Ritz) run through the optimised BLAS.
#define EIGEN_USE_BLAS
#include "spin/dirac_spectrum.h"

#include "spin/dirac.h"

#include <Eigen/CholmodSupport>
#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <random>

namespace spin {

namespace {

using Block = Eigen::MatrixXcd;

Block hermitianProductBlock(const ComplexMatrix& upper, const Block& X) {
  Block Y(X.rows(), X.cols());
  for (int c = 0; c < X.cols(); ++c) Y.col(c) = hermitianProduct(upper, X.col(c));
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
bool orthonormalize(const ComplexMatrix& L, Block& X, Block& LX) {
  LX = hermitianProductBlock(L, X);
  Eigen::MatrixXcd G = X.adjoint() * LX;
  G = 0.5 * (G + G.adjoint());
  Eigen::LLT<Eigen::MatrixXcd> llt(G);
  if (llt.info() != Eigen::Success) return false;
  const Eigen::MatrixXcd Rinv = llt.matrixU().solve(Eigen::MatrixXcd::Identity(G.rows(), G.cols()));
  X = X * Rinv;
  LX = LX * Rinv;
  return true;
}

} // namespace

DiracSpectrum diracSpectrum(const TriMesh& mesh, int K, double tolerance) {
  const auto start = std::chrono::steady_clock::now();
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
  std::mt19937 rng(12345);
  std::normal_distribution<double> gauss;
  Block X(n, b);
  for (int i = 0; i < X.size(); ++i) X.data()[i] = {gauss(rng), gauss(rng)};
  deflateConstants(X);
  Block LX;
  if (!orthonormalize(L, X, LX)) return out.status = Status::fail(StatusCode::InternalError, "bad start block"), out;
  Block Q(n, 0), LQ(n, 0), RQ(n, 0);
  Eigen::MatrixXcd T(0, 0);
  std::vector<std::pair<double, int>> order;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXcd> ritz;
  int nextCheck = 2 * wanted + 2 * b;
  std::vector<double> previousTheta;
  bool settledNow = false;
  int checkedAt = -1;
  for (int blocks = 0;; ++blocks) {
    // Append X to the basis; extend T = Q^H R Q by the new columns and rows.
    const int m0 = static_cast<int>(Q.cols());
    const Block RX = hermitianProductBlock(R, X);
    Q.conservativeResize(n, m0 + b);
    LQ.conservativeResize(n, m0 + b);
    RQ.conservativeResize(n, m0 + b);
    Q.rightCols(b) = X;
    LQ.rightCols(b) = LX;
    RQ.rightCols(b) = RX;
    Eigen::MatrixXcd Tn = Eigen::MatrixXcd::Zero(m0 + b, m0 + b);
    Tn.topLeftCorner(m0, m0) = T;
    Tn.rightCols(b) = Q.adjoint() * RX;
    Tn.bottomLeftCorner(b, m0) = Tn.topRightCorner(m0, b).adjoint();
    T = 0.5 * (Tn + Tn.adjoint());
    const int m = m0 + b;

    // Converged? Check every few blocks once the basis can hold the wanted pairs.
    const bool last = m + b > maxVectors;
    if (m >= nextCheck || last) {
      nextCheck = m + std::max(b, m / 4); // checks are dense m x m eigensolves: a geometric schedule

      // Eigenvalues only first (several times cheaper): vectors and residuals once the wanted ones settle.
      ritz.compute(T, Eigen::EigenvaluesOnly);
      std::vector<double> wantedTheta;
      {
        std::vector<double> mags;
        for (int i = 0; i < m; ++i) mags.push_back(ritz.eigenvalues()[i]);
        std::sort(mags.begin(), mags.end(), [](double p, double q) { return std::abs(p) > std::abs(q); });
        wantedTheta.assign(mags.begin(), mags.begin() + std::min<int>(wanted, m));
      }
      bool settled = previousTheta.size() == wantedTheta.size();
      for (size_t k = 0; settled && k < wantedTheta.size(); ++k)
        settled = std::abs(wantedTheta[k] - previousTheta[k]) <= 1e-9 * std::abs(wantedTheta[k]);
      settledNow = settled;
      checkedAt = m;
      previousTheta = wantedTheta;
    }
    if ((m == checkedAt && settledNow) || last) {
      ritz.compute(T);
      order.clear();
      for (int i = 0; i < m; ++i) order.emplace_back(-std::abs(ritz.eigenvalues()[i]), i);
      std::sort(order.begin(), order.end());
      bool all = true;
      for (int k = 0; k < wanted && all; ++k) {
        const Eigen::VectorXcd y = ritz.eigenvectors().col(order[k].second);
        const double theta = ritz.eigenvalues()[order[k].second];
        const Eigen::VectorXcd Lx = LQ * y, Rx = RQ * y;
        const double gamma = 1.0 / theta;
        all = (Lx - gamma * Rx).norm() / (std::abs(gamma) * Rx.norm()) < tolerance;
      }
      if (all || last) {
        // The pairs: sort the wanted Ritz values and take every second one.
        std::vector<int> chosen;
        for (int k = 0; k < wanted; ++k) chosen.push_back(order[k].second);
        std::sort(chosen.begin(), chosen.end(),
                  [&](int p, int q) { return ritz.eigenvalues()[p] < ritz.eigenvalues()[q]; });
        for (size_t k = 0; k + 1 < chosen.size(); k += 2) {
          const int i = chosen[k];
          const Eigen::VectorXcd y = ritz.eigenvectors().col(i);
          const double gamma = 1.0 / ritz.eigenvalues()[i];
          const Eigen::VectorXcd x = Q * y, Lx = LQ * y, Rx = RQ * y;
          out.eigenvalues.push_back(gamma);
          out.vectors.push_back(fromComplexForm(x));
          out.residuals.push_back((Lx - gamma * Rx).norm() / (std::abs(gamma) * Rx.norm()));
        }
        for (size_t k = 0; k + 1 < chosen.size(); k += 2) { // a pair must really be one double eigenvalue
          const double a = 1.0 / ritz.eigenvalues()[chosen[k]], c = 1.0 / ritz.eigenvalues()[chosen[k + 1]];
          if (std::abs(a - c) > 1e-6 * std::max(1.0, std::abs(a)))
            out.status = Status::fail(StatusCode::InternalError, "complex eigenvalues did not pair up");
        }
        if (!all)
          out.status = Status::fail(StatusCode::NotConverged, "the Dirac spectrum did not converge within " +
                                                                  std::to_string(m) + " Lanczos vectors");
        break;
      }
    }

    // Next block: W = S X, reorthogonalised twice against the basis, then L-orthonormalised.
    Block W = factor.solve(RX);
    out.solves += b;
    deflateConstants(W);
    for (int pass = 0; pass < 2; ++pass) W -= Q * (LQ.adjoint() * W);
    if (!orthonormalize(L, W, LX)) { // breakdown: continue with fresh random directions
      for (int i = 0; i < W.size(); ++i) W.data()[i] = {gauss(rng), gauss(rng)};
      deflateConstants(W);
      for (int pass = 0; pass < 2; ++pass) W -= Q * (LQ.adjoint() * W);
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

} // namespace spin
