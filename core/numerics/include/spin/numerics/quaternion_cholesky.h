#pragma once
// A supernodal multifrontal Cholesky factorisation of a quaternion-Hermitian matrix given in its complex form
// (quaternion.h: vertex v owns the complex unknowns 2v and 2v+1). For the solver and its tests (namespace
// solver_detail), not an interface for programs.
//
// E's complex Cholesky factor in the vertices' order, pairs kept together, is itself quaternionic: every 2x2
// block of L is a quaternion [p1 -conj(p2); p2 conj(p1)] and its diagonal blocks are real multiples of the
// identity. So an odd row of L is the even row above it, conjugated and with its columns swapped in pairs,
// and CHOLMOD (which cannot know this) computes and stores every entry twice. Here only the even rows of each
// supernode's off-diagonal part are formed and kept: the triangular solve of a front touches half the rows,
// its update to the parent is two half-size products (E's even-even part by one HERK, its even-odd part, which
// is antisymmetric, by one GEMM), and L takes half the memory. The diagonal blocks are factored whole (zpotrf
// of the 2n x 2n complex form), a small share of the work on surface meshes.
//
// The symbolic work is CHOLMOD's: its supernodal analysis of the |V|-node vertex graph in the given order
// (relaxed supernodes, postordered). The numeric work is a multifrontal sweep over the postordered supernodes
// with a stack of update matrices, BLAS/LAPACK (OpenBLAS) for every dense step.

#include "spin/numerics/huge_buffer.h"

#include "spin/numerics/dirac.h"

#include <Eigen/Core>
#include <complex>
#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace spin::solver_detail {

class QuaternionCholesky {
public:
  using cd = std::complex<double>;

  /// The symbolic analysis of E's pattern (the upper triangle of its complex form, as DiracAssembler builds it)
  /// in the order `vertexOrder` (vertexOrder[k]: the vertex eliminated k-th; all of them), which CHOLMOD may
  /// postorder. Allocates and touches the factor's storage. False (and `error()` says why) when CHOLMOD refused.
  bool analyze(const ComplexMatrix& E, const std::vector<int>& vertexOrder);
  /// The numeric factorisation of E + shift I (E with analyze()'s pattern). False when E + shift is not
  /// positive definite to working precision; the factor is then unusable until the next success.
  bool factorize(const ComplexMatrix& E, double shift);
  /// x = (E + shift)^{-1} b with the last successful factorisation.
  Eigen::VectorXcd solve(const Eigen::VectorXcd& b) const;

  bool analysed() const { return nV_ > 0; }
  bool factored() const { return factored_; }
  const std::string& error() const { return error_; }
  /// Complex entries the factor stores: the even rows of every supernode.
  double storedEntries() const { return static_cast<double>(L_.size()); }
  /// The bytes the factor and its work space take (set by analyze(), also when it refused for want of memory).
  std::uint64_t factorBytes() const { return factorBytes_; }
  /// The last analyze() refused because the factor would not fit in the available memory (error() says so).
  bool refusedForMemory() const { return refusedForMemory_; }
  /// The elimination order actually used (postordered): order()[k] is the vertex eliminated k-th.
  const std::vector<int>& order() const { return perm_; }
  int supernodes() const { return nSuper_; }
  /// The solves run on two threads (two sets of subtrees, then their common ancestors) from this many stored
  /// entries of L on (default 2M, about 30k vertices); takes effect at the next analyze().
  void setParallelSolvesFrom(double entries) { parallelFrom_ = entries; }
  /// 2 where the last analyze() split the solves, else 1.
  int solveThreads() const { return ranges_[1].empty() ? 1 : 2; }

private:
  struct Entry { // one quaternion of E's pattern as it lands in a front
    int p1, p2;  // E's value indices of p1 and p2 (-1: structurally zero)
    int front;   // index in the front's column-major n-column block
    bool conj;   // the front holds the conjugate quaternion (E's block lies above the diagonal there)
  };
  int nV_ = 0, nSuper_ = 0;
  double parallelFrom_ = 2e6;
  std::uint64_t factorBytes_ = 0;
  bool refusedForMemory_ = false;
  bool factored_ = false;
  std::string error_;
  std::vector<int> perm_, iperm_;  // perm_[k]: vertex eliminated k-th; iperm_[v]: its step
  std::vector<int> super_;         // nSuper + 1: the first step of each supernode
  std::vector<int> rowPtr_, rows_; // each supernode's rows (steps), its own columns first
  std::vector<int> parent_;        // the supernode a supernode's update goes to (-1: a root)
  std::vector<std::size_t> lPtr_;  // nSuper + 1: where a supernode's even rows (r x 2n: L11's, then R's) start
  std::vector<int> entryPtr_;      // nSuper + 1 into entries_
  std::vector<Entry> entries_;     // E's quaternions in each supernode's columns
  std::vector<int> superOf_;       // per step: its supernode
  // The solves' split (splitForSolves): per thread, ranges [first, last] of supernodes (whole subtrees); the
  // supernodes of neither, in order; per supernode its thread or -1.
  std::vector<std::pair<int, int>> ranges_[2];
  std::vector<int> serial_, owner_;
  void splitForSolves();
  void forward(int s, int me, double* y, double* delta, std::vector<double>& w) const;
  void backward(int s, double* y, std::vector<double>& w) const;
  std::vector<int> diagonal_;   // per step: E's value index of the vertex's (2v, 2v) entry
  std::size_t maxFront_ = 0;    // the largest front, rows squared
  std::size_t maxDiagonal_ = 0; // the largest diagonal block's complex form, (2n)^2
  HugeBuffer<cd> L_;
  // Scratch of factorize(), kept between calls.
  HugeBuffer<cd> frontA_, frontB_, gram_, stack_, diagonalWork_;
};

} // namespace spin::solver_detail
