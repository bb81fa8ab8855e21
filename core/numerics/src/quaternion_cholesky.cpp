#include "spin/numerics/quaternion_cholesky.h"

#include "spin/base/file_read.h"
#include "spin/base/memory.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cholmod.h>
#include <memory>
#include <thread>

extern "C" {
// LAPACK and BLAS (OpenBLAS), Fortran calling convention.
void zpotrf_(const char* uplo, const int* n, std::complex<double>* a, const int* lda, int* info);
void ztrsm_(const char* side, const char* uplo, const char* transa, const char* diag, const int* m, const int* n,
            const std::complex<double>* alpha, const std::complex<double>* a, const int* lda, std::complex<double>* b,
            const int* ldb);
void zherk_(const char* uplo, const char* trans, const int* n, const int* k, const double* alpha,
            const std::complex<double>* a, const int* lda, const double* beta, std::complex<double>* c, const int* ldc);
void zgemm_(const char* transa, const char* transb, const int* m, const int* n, const int* k,
            const std::complex<double>* alpha, const std::complex<double>* a, const int* lda,
            const std::complex<double>* b, const int* ldb, const std::complex<double>* beta, std::complex<double>* c,
            const int* ldc);
}

namespace spin::solver_detail {

namespace {
using cd = std::complex<double>;

// CHOLMOD's supernodal analysis of a pattern in a given order.
struct Symbolic {
  cholmod_common c;
  cholmod_factor* L = nullptr;
  Symbolic() {
    cholmod_start(&c);
    c.print = 0;
  }
  ~Symbolic() {
    if (L) cholmod_free_factor(&L, &c);
    cholmod_finish(&c);
  }
  Symbolic(const Symbolic&) = delete;
  Symbolic& operator=(const Symbolic&) = delete;
};
} // namespace

bool QuaternionCholesky::analyze(const ComplexMatrix& E, const std::vector<int>& vertexOrder) {
  const double parallelFrom = parallelFrom_;
  *this = QuaternionCholesky();
  parallelFrom_ = parallelFrom;
  const int nV = static_cast<int>(E.cols() / 2);
  if (E.cols() != 2 * nV || E.rows() != E.cols() || static_cast<int>(vertexOrder.size()) != nV || nV == 0 ||
      !E.isCompressed()) {
    error_ = "the quaternion factorisation needs a compressed 2|V| matrix and an order of all |V| vertices";
    return false;
  }
  const int* outer = E.outerIndexPtr();
  const int* inner = E.innerIndexPtr();

  // The vertex graph (upper triangle): vertex j < v is a neighbour of v where column 2v or 2v+1 has a row of j.
  std::vector<int> colPtr(nV + 1, 0), rowIdx;
  rowIdx.reserve(E.nonZeros() / 2);
  std::vector<int> mark(nV, -1);
  for (int v = 0; v < nV; ++v) {
    for (int c = 2 * v; c <= 2 * v + 1; ++c)
      for (int p = outer[c]; p < outer[c + 1]; ++p) {
        const int j = inner[p] / 2;
        if (j <= v && mark[j] != v) mark[j] = v, rowIdx.push_back(j);
      }
    std::sort(rowIdx.begin() + colPtr[v], rowIdx.end());
    colPtr[v + 1] = static_cast<int>(rowIdx.size());
  }
  cholmod_sparse A{};
  A.nrow = A.ncol = nV;
  A.nzmax = rowIdx.size();
  A.p = colPtr.data();
  A.i = rowIdx.data();
  A.stype = 1;
  A.itype = CHOLMOD_INT;
  A.xtype = CHOLMOD_PATTERN;
  A.dtype = CHOLMOD_DOUBLE;
  A.sorted = 1;
  A.packed = 1;

  Symbolic sym;
  sym.c.nmethods = 1;
  sym.c.method[0].ordering = CHOLMOD_GIVEN;
  sym.c.postorder = 1;
  sym.c.supernodal = CHOLMOD_SUPERNODAL;
  // CHOLMOD's relaxation counts columns; a vertex is two of E's complex columns, so its defaults (4, 16, 48)
  // halved give the supernodes CHOLMOD chose for E's 2|V| form.
  sym.c.nrelax[0] = 2;
  sym.c.nrelax[1] = 8;
  sym.c.nrelax[2] = 24;
  std::vector<int> order = vertexOrder;
  sym.L = cholmod_analyze_p(&A, order.data(), nullptr, 0, &sym.c);
  if (!sym.L || !sym.L->is_super) {
    error_ = "CHOLMOD's symbolic analysis of the vertex graph failed (out of memory?)";
    return false;
  }
  const cholmod_factor& L = *sym.L;
  nSuper_ = static_cast<int>(L.nsuper);
  const int* Lsuper = static_cast<const int*>(L.super);
  const int* Lpi = static_cast<const int*>(L.pi);
  const int* Ls = static_cast<const int*>(L.s);
  const int* Lperm = static_cast<const int*>(L.Perm);
  perm_.assign(Lperm, Lperm + nV);
  super_.assign(Lsuper, Lsuper + nSuper_ + 1);
  rowPtr_.assign(Lpi, Lpi + nSuper_ + 1);
  rows_.assign(Ls, Ls + Lpi[nSuper_]);
  iperm_.assign(nV, -1);
  for (int k = 0; k < nV; ++k) iperm_[perm_[k]] = k;

  superOf_.assign(nV, 0);
  std::vector<int>& superOf = superOf_;
  for (int s = 0; s < nSuper_; ++s)
    for (int k = super_[s]; k < super_[s + 1]; ++k) superOf[k] = s;
  parent_.assign(nSuper_, -1);
  lPtr_.assign(nSuper_ + 1, 0);
  for (int s = 0; s < nSuper_; ++s) {
    const int n = super_[s + 1] - super_[s], r = rowPtr_[s + 1] - rowPtr_[s], m = r - n;
    for (int i = 0; i < n; ++i)
      if (rows_[rowPtr_[s] + i] != super_[s] + i) return error_ = "unexpected supernode layout from CHOLMOD", false;
    std::sort(rows_.begin() + rowPtr_[s] + n, rows_.begin() + rowPtr_[s + 1]);
    if (m > 0) parent_[s] = superOf[rows_[rowPtr_[s] + n]];
    if (m > 0 && parent_[s] <= s) return error_ = "CHOLMOD's supernodes are not postordered", false;
    lPtr_[s + 1] = lPtr_[s] + 2 * static_cast<std::size_t>(r) * n;
    maxDiagonal_ = std::max(maxDiagonal_, 4 * static_cast<std::size_t>(n) * n);
    maxFront_ = std::max(maxFront_, static_cast<std::size_t>(r) * r);
  }
  // Each update's rows must be among its parent's (what extend-add needs); and the stack's deepest size.
  std::vector<int> local(nV, -1);
  std::size_t depth = 0, maxDepth = 0;
  std::vector<std::pair<int, std::size_t>> pending; // (supernode, size)
  for (int s = 0; s < nSuper_; ++s) {
    for (int i = rowPtr_[s]; i < rowPtr_[s + 1]; ++i) local[rows_[i]] = s;
    while (!pending.empty() && parent_[pending.back().first] == s) {
      const int c = pending.back().first;
      for (int i = rowPtr_[c] + super_[c + 1] - super_[c]; i < rowPtr_[c + 1]; ++i)
        if (local[rows_[i]] != s) return error_ = "a supernode's update rows are not in its parent's", false;
      depth -= pending.back().second;
      pending.pop_back();
    }
    const std::size_t m = rowPtr_[s + 1] - rowPtr_[s] - (super_[s + 1] - super_[s]);
    if (m > 0) {
      pending.emplace_back(s, 2 * m * m);
      depth += 2 * m * m;
      maxDepth = std::max(maxDepth, depth);
    }
  }

  // E's quaternions: the value indices of p1 = E(2j, 2v) and p2 = E(2j+1, 2v) for j < v, and the diagonal.
  diagonal_.assign(nV, -1);
  struct Placed {
    Entry e;
    int row, col; // steps
  };
  std::vector<std::vector<Placed>> bySuper(nSuper_);
  for (int v = 0; v < nV; ++v) {
    const int c = 2 * v;
    for (int p = outer[c]; p < outer[c + 1]; ++p) {
      const int row = inner[p], j = row / 2;
      if (j == v) {
        if (row == c) diagonal_[iperm_[v]] = p;
        continue;
      }
      if (j > v) continue;
      Entry e{-1, -1, 0, false};
      if (row % 2 == 0) {
        e.p1 = p;
        if (p + 1 < outer[c + 1] && inner[p + 1] == row + 1) e.p2 = ++p;
      } else {
        e.p2 = p;
      }
      const int a = iperm_[j], b = iperm_[v];
      e.conj = a < b; // the front's lower triangle holds Q(v, j), the conjugate of E's block Q(j, v)
      const int colStep = std::min(a, b);
      bySuper[superOf[colStep]].push_back({e, std::max(a, b), colStep});
    }
  }
  for (int k = 0; k < nV; ++k)
    if (diagonal_[k] < 0) return error_ = "E's pattern lacks a diagonal entry", false;
  entryPtr_.assign(nSuper_ + 1, 0);
  for (int s = 0; s < nSuper_; ++s) {
    const int r = rowPtr_[s + 1] - rowPtr_[s];
    for (int i = 0; i < r; ++i) local[rows_[rowPtr_[s] + i]] = i;
    for (const Placed& q : bySuper[s]) {
      Entry e = q.e;
      e.front = local[q.row] + (q.col - super_[s]) * r;
      entries_.push_back(e);
    }
    entryPtr_[s + 1] = static_cast<int>(entries_.size());
    std::vector<Placed>().swap(bySuper[s]);
  }
  splitForSolves();
  nV_ = nV;
  // What the factor and its work space take, known now: refused with the figures when it would not fit in the
  // memory the machine has now (the process would be killed halfway through the factorisation otherwise).
  factorBytes_ = (lPtr_[nSuper_] + maxDepth + 3 * maxFront_ + maxDiagonal_) * sizeof(cd);
  refusedForMemory_ = false;
  if (const std::uint64_t available = availableMemoryBytes(); available > 0 && factorBytes_ > available) {
    error_ = "the factor of E needs " + describeBytes(factorBytes_) + " of memory and " + describeBytes(available) +
             " are available";
    refusedForMemory_ = true;
    return false;
  }
  // The factor's and the stack's pages, touched once here (first-touch faults made a first factorisation slow).
  try {
    L_ = HugeBuffer<cd>(lPtr_[nSuper_]);
    stack_ = HugeBuffer<cd>(maxDepth);
    frontA_ = HugeBuffer<cd>(maxFront_);
    frontB_ = HugeBuffer<cd>(maxFront_);
    gram_ = HugeBuffer<cd>(maxFront_);
    diagonalWork_ = HugeBuffer<cd>(maxDiagonal_);
  } catch (const std::bad_alloc&) {
    nV_ = 0;
    error_ = "the factor of E needs " + describeBytes(factorBytes_) + " of memory, which could not be allocated";
    refusedForMemory_ = true;
    return false;
  }
  return true;
}

// The solves' two threads: subtrees of about equal storage, found by opening the heaviest subtree into its
// children (its root joins the serial part) until two bins balance within 10 %. Serial for small factors.
void QuaternionCholesky::splitForSolves() {
  for (auto& r : ranges_) r.clear();
  serial_.clear();
  owner_.assign(nSuper_, -1);
  std::vector<double> weight(nSuper_, 0.0);
  std::vector<int> first(nSuper_);
  std::vector<std::vector<int>> children(nSuper_);
  double total = 0;
  for (int s = 0; s < nSuper_; ++s) {
    weight[s] += static_cast<double>(lPtr_[s + 1] - lPtr_[s]);
    total += static_cast<double>(lPtr_[s + 1] - lPtr_[s]);
    if (parent_[s] >= 0) {
      weight[parent_[s]] += weight[s];
      children[parent_[s]].push_back(s);
    }
  }
  for (int s = 0; s < nSuper_; ++s) first[s] = s; // the first supernode of each subtree (postorder)
  for (int s = 0; s < nSuper_; ++s)
    if (parent_[s] >= 0) first[parent_[s]] = std::min(first[parent_[s]], first[s]);
  std::vector<int> open, top;
  for (int s = 0; s < nSuper_; ++s)
    if (parent_[s] < 0) open.push_back(s);
  std::vector<int> bin[2];
  for (int step = 0; total >= parallelFrom_ && step < 256 && !open.empty(); ++step) {
    std::sort(open.begin(), open.end(), [&](int a, int b) { return weight[a] > weight[b]; });
    double load[2] = {0, 0};
    for (auto& b : bin) b.clear();
    for (int s : open) { // the heaviest first, each into the lighter bin
      const int t = load[0] <= load[1] ? 0 : 1;
      load[t] += weight[s];
      bin[t].push_back(s);
    }
    if (!bin[1].empty() && std::max(load[0], load[1]) <= 1.1 * 0.5 * (load[0] + load[1])) break;
    const int heaviest = open.front();
    if (children[heaviest].empty()) break;
    top.push_back(heaviest);
    open.erase(open.begin());
    open.insert(open.end(), children[heaviest].begin(), children[heaviest].end());
    for (auto& b : bin) b.clear();
  }
  if (bin[1].empty()) { // one thread: everything serial, in order
    serial_.resize(nSuper_);
    for (int s = 0; s < nSuper_; ++s) serial_[s] = s;
    return;
  }
  for (int t = 0; t < 2; ++t) {
    for (int s : bin[t]) {
      ranges_[t].emplace_back(first[s], s);
      for (int k = first[s]; k <= s; ++k) owner_[k] = t;
    }
    std::sort(ranges_[t].begin(), ranges_[t].end());
  }
  for (int s = 0; s < nSuper_; ++s)
    if (owner_[s] < 0) serial_.push_back(s);
}

bool QuaternionCholesky::factorize(const ComplexMatrix& E, double shift) {
  factored_ = false;
  if (!analysed() || E.cols() != 2 * nV_) return error_ = "the factorisation was not analysed for this matrix", false;
  const cd* ev = E.valuePtr();
  struct Update {
    int super;
    std::size_t offset;
  };
  std::vector<Update> updates;
  std::vector<int> local(nV_, -1);
  std::size_t top = 0; // of the update stack
  const cd one(1.0), zero(0.0);
  const double minusOne = -1.0, plusOne = 1.0;
  for (int s = 0; s < nSuper_; ++s) {
    const int k1 = super_[s], n = super_[s + 1] - k1, r = rowPtr_[s + 1] - rowPtr_[s], m = r - n;
    const int* rows = &rows_[rowPtr_[s]];
    cd* Fa = frontA_.data(); // E's even rows and even columns of the front (lower triangle)
    cd* Fb = frontB_.data(); // its even rows and odd columns (antisymmetric, strictly lower triangle)
    std::fill(Fa, Fa + static_cast<std::size_t>(r) * r, zero);
    std::fill(Fb, Fb + static_cast<std::size_t>(r) * r, zero);
    for (int q = entryPtr_[s]; q < entryPtr_[s + 1]; ++q) {
      const Entry& e = entries_[q];
      cd p1 = e.p1 >= 0 ? ev[e.p1] : zero, p2 = e.p2 >= 0 ? ev[e.p2] : zero;
      if (e.conj) p1 = std::conj(p1), p2 = -p2;
      Fa[e.front] += p1;
      Fb[e.front] -= std::conj(p2);
    }
    for (int c = 0; c < n; ++c) Fa[c + static_cast<std::size_t>(c) * r] += ev[diagonal_[k1 + c]].real() + shift;
    for (int i = 0; i < r; ++i) local[rows[i]] = i;
    while (!updates.empty() && parent_[updates.back().super] == s) { // extend-add the children's updates
      const int c = updates.back().super;
      const int nc = super_[c + 1] - super_[c], mc = rowPtr_[c + 1] - rowPtr_[c] - nc;
      const int* crow = &rows_[rowPtr_[c] + nc];
      const cd* Ua = &stack_[updates.back().offset];
      const cd* Ub = Ua + static_cast<std::size_t>(mc) * mc;
      for (int j = 0; j < mc; ++j) {
        cd* colA = Fa + static_cast<std::size_t>(local[crow[j]]) * r;
        cd* colB = Fb + static_cast<std::size_t>(local[crow[j]]) * r;
        const cd* ua = Ua + static_cast<std::size_t>(j) * mc;
        const cd* ub = Ub + static_cast<std::size_t>(j) * mc;
        for (int i = j; i < mc; ++i) {
          const int li = local[crow[i]];
          colA[li] += ua[i];
          colB[li] += ub[i];
        }
      }
      top = updates.back().offset;
      updates.pop_back();
    }

    // The diagonal block in the complex form, pairs interleaved, factored whole.
    const int n2 = 2 * n;
    cd* L11 = diagonalWork_.data(); // 2n x 2n; its even rows are kept
    for (int b = 0; b < n; ++b)
      for (int a = b; a < n; ++a) {
        const cd fa = Fa[a + static_cast<std::size_t>(b) * r], fb = Fb[a + static_cast<std::size_t>(b) * r];
        L11[2 * a + static_cast<std::size_t>(2 * b) * n2] = fa;
        L11[2 * a + 1 + static_cast<std::size_t>(2 * b) * n2] = -std::conj(fb);
        if (a > b) L11[2 * a + static_cast<std::size_t>(2 * b + 1) * n2] = fb;
        L11[2 * a + 1 + static_cast<std::size_t>(2 * b + 1) * n2] = std::conj(fa);
      }
    int info = 0;
    zpotrf_("L", &n2, L11, &n2, &info);
    // A pivot that kept less than kSingular of its column's diagonal is rounding noise: E is singular to working
    // precision (rho = 0 on a closed surface: the constants). Refused like a negative one, so that the caller
    // shifts; such a factor would amplify rounding by ~1e16 along the kernel.
    constexpr double kSingular = 1e-13;
    for (int c = 0; c < n2 && info == 0; ++c) {
      const double pivot = L11[c + static_cast<std::size_t>(c) * n2].real();
      if (!(pivot * pivot > kSingular * (ev[diagonal_[k1 + c / 2]].real() + shift))) info = c + 1;
    }
    if (info != 0) {
      error_ = "E is not positive definite to working precision (pivot " + std::to_string(info) + " of supernode " +
               std::to_string(s) + ")";
      return false;
    }
    // The supernode's even rows, r x 2n (column-major, leading dimension r): L11's, then R's.
    cd* Ls = &L_[lPtr_[s]];
    for (int c = 0; c < n2; ++c)
      for (int a = 0; a < n; ++a)
        Ls[a + static_cast<std::size_t>(c) * r] = c <= 2 * a ? L11[2 * a + static_cast<std::size_t>(c) * n2] : zero;
    if (m == 0) continue;
    // R: the even rows of the off-diagonal part, m x 2n, then R = R L11^-H.
    cd* R = Ls + n;
    for (int b = 0; b < n; ++b)
      for (int i = 0; i < m; ++i) {
        R[i + static_cast<std::size_t>(2 * b) * r] = Fa[n + i + static_cast<std::size_t>(b) * r];
        R[i + static_cast<std::size_t>(2 * b + 1) * r] = Fb[n + i + static_cast<std::size_t>(b) * r];
      }
    ztrsm_("R", "L", "C", "N", &m, &n2, &one, L11, &n2, R, &r);
    // The update's even-even part: F22a - R R^H; its even-odd part: F22b - (Ro Re^T - Re Ro^T), Re and Ro the
    // even and odd columns of R (the odd rows of L are the even ones conjugated, columns swapped in pairs).
    cd* A22 = Fa + n + static_cast<std::size_t>(n) * r;
    cd* B22 = Fb + n + static_cast<std::size_t>(n) * r;
    zherk_("L", "N", &m, &n2, &minusOne, R, &r, &plusOne, A22, &r);
    const int ld2 = 2 * r;
    zgemm_("N", "T", &m, &m, &n, &one, R + r, &ld2, R, &ld2, &zero, gram_.data(), &m);
    const std::size_t offset = top;
    top += 2 * static_cast<std::size_t>(m) * m;
    cd* Ua = &stack_[offset];
    cd* Ub = Ua + static_cast<std::size_t>(m) * m;
    for (int j = 0; j < m; ++j) {
      const cd* a = A22 + static_cast<std::size_t>(j) * r;
      const cd* bcol = B22 + static_cast<std::size_t>(j) * r;
      const cd* g = &gram_[static_cast<std::size_t>(j) * m];
      for (int i = j; i < m; ++i) {
        Ua[i + static_cast<std::size_t>(j) * m] = a[i];
        Ub[i + static_cast<std::size_t>(j) * m] = bcol[i] - (g[i] - gram_[j + static_cast<std::size_t>(i) * m]);
      }
    }
    updates.push_back({s, offset});
  }
  factored_ = true;
  return true;
}

// The solves read each supernode's even rows once. Row a's odd partner is the even row conjugated with its
// columns swapped in pairs, L(2a+1, 2b) = -conj(L(2a, 2b+1)) and L(2a+1, 2b+1) = conj(L(2a, 2b)), and the
// diagonal quaternions are real: L(2b, 2b) = L(2b+1, 2b+1) = d_b, L(2b, 2b+1) = 0. Complex products are
// written out in real arithmetic (std::complex's operator* checks for NaN and does not vectorise).
// y holds (re, im) of unknown 2k, then of 2k+1, per step k.

// L y = b for supernode s's columns. Updates to rows of supernodes this thread does not own (`me`: a subtree
// thread, or -1 for the serial part) go to `delta` (the same layout), summed into y after the threads join.
void QuaternionCholesky::forward(int s, int me, double* y, double* delta, std::vector<double>& w) const {
  const int k1 = super_[s], n = super_[s + 1] - k1, r = rowPtr_[s + 1] - rowPtr_[s];
  const int* rows = &rows_[rowPtr_[s]];
  const double* Ls = reinterpret_cast<const double*>(&L_[lPtr_[s]]);
  w.assign(4 * static_cast<std::size_t>(r), 0.0);
  std::copy(y + 4 * static_cast<std::size_t>(k1), y + 4 * static_cast<std::size_t>(k1 + n), w.begin());
  for (int c = 0; c < n; ++c) {
    const double* e = Ls + 2 * static_cast<std::size_t>(2 * c) * r; // column 2c: (re, im) per row
    const double* o = e + 2 * static_cast<std::size_t>(r);          // column 2c+1
    const double d = e[2 * c];
    const double ur = w[4 * c] / d, ui = w[4 * c + 1] / d, vr = w[4 * c + 2] / d, vi = w[4 * c + 3] / d;
    w[4 * c] = ur, w[4 * c + 1] = ui, w[4 * c + 2] = vr, w[4 * c + 3] = vi;
    // even rows: -= e u + o v; odd rows: -= conj(e conj(v) - o conj(u))
    for (int a = c + 1; a < r; ++a) {
      const double er = e[2 * a], ei = e[2 * a + 1], or_ = o[2 * a], oi = o[2 * a + 1];
      w[4 * a] -= er * ur - ei * ui + or_ * vr - oi * vi;
      w[4 * a + 1] -= er * ui + ei * ur + or_ * vi + oi * vr;
      w[4 * a + 2] -= er * vr + ei * vi - or_ * ur - oi * ui;
      w[4 * a + 3] -= -(ei * vr - er * vi) + (oi * ur - or_ * ui);
    }
  }
  std::copy(w.begin(), w.begin() + 4 * static_cast<std::ptrdiff_t>(n), y + 4 * static_cast<std::size_t>(k1));
  for (int a = n; a < r; ++a) {
    double* t = (owner_[superOf_[rows[a]]] == me ? y : delta) + 4 * static_cast<std::size_t>(rows[a]);
    for (int q = 0; q < 4; ++q) t[q] += w[4 * a + q];
  }
}

// L^H x = y for supernode s's columns, the rows below them final. Writes only s's own steps.
void QuaternionCholesky::backward(int s, double* y, std::vector<double>& w) const {
  const int k1 = super_[s], n = super_[s + 1] - k1, r = rowPtr_[s + 1] - rowPtr_[s];
  const int* rows = &rows_[rowPtr_[s]];
  const double* Ls = reinterpret_cast<const double*>(&L_[lPtr_[s]]);
  w.resize(4 * static_cast<std::size_t>(r));
  for (int a = 0; a < r; ++a)
    for (int t = 0; t < 4; ++t) w[4 * a + t] = y[4 * static_cast<std::size_t>(rows[a]) + t];
  for (int c = n - 1; c >= 0; --c) {
    const double* e = Ls + 2 * static_cast<std::size_t>(2 * c) * r;
    const double* o = e + 2 * static_cast<std::size_t>(r);
    // x(2c) -= sum conj(e) x_even - o x_odd; x(2c+1) -= sum conj(o) x_even + e x_odd
    double s0r = 0, s0i = 0, s1r = 0, s1i = 0;
    for (int a = c + 1; a < r; ++a) {
      const double er = e[2 * a], ei = e[2 * a + 1], or_ = o[2 * a], oi = o[2 * a + 1];
      const double xr = w[4 * a], xi = w[4 * a + 1], zr = w[4 * a + 2], zi = w[4 * a + 3];
      s0r += er * xr + ei * xi - (or_ * zr - oi * zi);
      s0i += er * xi - ei * xr - (or_ * zi + oi * zr);
      s1r += or_ * xr + oi * xi + (er * zr - ei * zi);
      s1i += or_ * xi - oi * xr + (er * zi + ei * zr);
    }
    const double d = e[2 * c];
    w[4 * c] = (w[4 * c] - s0r) / d;
    w[4 * c + 1] = (w[4 * c + 1] - s0i) / d;
    w[4 * c + 2] = (w[4 * c + 2] - s1r) / d;
    w[4 * c + 3] = (w[4 * c + 3] - s1i) / d;
  }
  std::copy(w.begin(), w.begin() + 4 * static_cast<std::ptrdiff_t>(n), y + 4 * static_cast<std::size_t>(k1));
}

// The two subtree threads each take their ranges of supernodes (postorder: a subtree is a contiguous range),
// the serial part (their common ancestors) comes after them going down the factor and before them going up.
Eigen::VectorXcd QuaternionCholesky::solve(const Eigen::VectorXcd& b) const {
  const int nV = nV_;
  std::vector<double> y(4 * static_cast<std::size_t>(nV));
  for (int k = 0; k < nV; ++k) {
    const cd u = b[2 * perm_[k]], v = b[2 * perm_[k] + 1];
    y[4 * k] = u.real(), y[4 * k + 1] = u.imag(), y[4 * k + 2] = v.real(), y[4 * k + 3] = v.imag();
  }
  const bool split = !ranges_[1].empty();
  std::vector<double> w;
  std::unique_ptr<double[]> delta[2];
  const auto forwardRanges = [&](int t) {
    std::vector<double> work;
    double* d = delta[t].get();
    for (const std::pair<int, int>& range : ranges_[t])
      for (int s = range.first; s <= range.second; ++s) forward(s, t, y.data(), d, work);
  };
  const auto backwardRanges = [&](int t) {
    std::vector<double> work;
    for (auto range = ranges_[t].rbegin(); range != ranges_[t].rend(); ++range)
      for (int s = range->second; s >= range->first; --s) backward(s, y.data(), work);
  };
  if (split) {
    for (int t = 0; t < 2; ++t) {
      delta[t].reset(new double[4 * static_cast<std::size_t>(nV)]); // only the serial part's steps are used
      for (int s : serial_)
        std::fill(delta[t].get() + 4 * static_cast<std::size_t>(super_[s]),
                  delta[t].get() + 4 * static_cast<std::size_t>(super_[s + 1]), 0.0);
    }
    std::thread other(forwardRanges, 1);
    forwardRanges(0);
    other.join();
    for (int s : serial_)
      for (std::size_t i = 4 * static_cast<std::size_t>(super_[s]); i < 4 * static_cast<std::size_t>(super_[s + 1]);
           ++i)
        y[i] += delta[0][i] + delta[1][i];
  }
  for (int s : serial_) forward(s, -1, y.data(), nullptr, w);
  for (auto s = serial_.rbegin(); s != serial_.rend(); ++s) backward(*s, y.data(), w);
  if (split) {
    std::thread other(backwardRanges, 1);
    backwardRanges(0);
    other.join();
  }
  Eigen::VectorXcd x(2 * static_cast<Eigen::Index>(nV));
  for (int k = 0; k < nV; ++k) {
    x[2 * perm_[k]] = {y[4 * k], y[4 * k + 1]};
    x[2 * perm_[k] + 1] = {y[4 * k + 2], y[4 * k + 3]};
  }
  return x;
}

} // namespace spin::solver_detail
