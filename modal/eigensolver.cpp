#include "modal/eigensolver.hpp"

#include <cholmod.h>
#include <omp.h>

#include <Spectra/MatOp/SparseSymMatProd.h>
#include <Spectra/SymGEigsShiftSolver.h>
#include <Eigen/Dense>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <limits>
#include <mutex>
#include <numbers>
#include <numeric>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "fem/errors.hpp"
#include "fem/huge_pages.hpp"
#include "modal/blas_threads.hpp"

namespace halewing::modal {

struct SymbolicReuse::Impl {
  std::mutex mutex;
  cholmod_common c;
  cholmod_factor* L = nullptr;  // symbolic (cholmod_analyze of P, natural order), never factorized
  std::vector<int> p, i;        // the pattern it was made for
  std::vector<int> perm;        // the fill-reducing permutation (L is P = A(perm, perm)'s, natural order)
  Ordering ordering = Ordering::Metis;
  double lnz = 0, fl = 0;  // cholmod_analyze's statistics
  long analyses = 0, reuses = 0;
  Impl() { cholmod_start(&c); }
  ~Impl() {
    if (L) cholmod_free_factor(&L, &c);
    cholmod_finish(&c);
  }
};
SymbolicReuse::SymbolicReuse() : impl_(std::make_unique<Impl>()) {}
SymbolicReuse::~SymbolicReuse() = default;
long SymbolicReuse::analyses() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->analyses;
}
long SymbolicReuse::reuses() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->reuses;
}

namespace {

using SpMat = Eigen::SparseMatrix<double>;
using Mat = Eigen::MatrixXd;
using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// An uninitialised n x b block advised for huge pages before its first write (fem/huge_pages.hpp):
// the Krylov blocks and their products, about 30 MB each on the strip, are made and freed in every
// block step.
template <class Matrix = Eigen::MatrixXd>
Matrix fresh_block(Eigen::Index n, Eigen::Index b) {
  Matrix X(n, b);
  fem::advise_huge_pages(X.data(), size_t(n) * size_t(b) * sizeof(double));
  return X;
}

// CHOLMOD's large blocks (the factor's values and indices: 0.9 GB on the solid strip of issue #20)
// advised for transparent huge pages (fem/huge_pages.hpp): 220 000 fewer page faults in the
// numeric factorization. glibc returns blocks this large untouched, so the advice comes first.
void* huge_malloc(size_t n) {
  void* p = std::malloc(n);
  fem::advise_huge_pages(p, n);
  return p;
}
void* huge_calloc(size_t n, size_t size) {
  void* p = std::calloc(n, size);
  fem::advise_huge_pages(p, n * size);
  return p;
}
void* huge_realloc(void* q, size_t n) {
  void* p = std::realloc(q, n);
  fem::advise_huge_pages(p, n);
  return p;
}
void use_huge_pages_in_cholmod() {
  static std::once_flag once;
  std::call_once(once, [] {
    SuiteSparse_config.malloc_func = huge_malloc;
    SuiteSparse_config.calloc_func = huge_calloc;
    SuiteSparse_config.realloc_func = huge_realloc;
  });
}

// CHOLMOD's view (no copy) of a symmetric n x n matrix stored as its lower triangle, CSC with sorted
// rows: the pattern only when x is null.
cholmod_sparse lower_triangle_view(Eigen::Index n, const int* p, const int* i, const double* x = nullptr) {
  cholmod_sparse S{};
  S.nrow = S.ncol = size_t(n);
  S.nzmax = size_t(p[n]);
  S.p = const_cast<int*>(p);
  S.i = const_cast<int*>(i);
  S.x = const_cast<double*>(x);
  S.stype = -1;
  S.itype = CHOLMOD_INT;
  S.xtype = x ? CHOLMOD_REAL : CHOLMOD_PATTERN;
  S.dtype = CHOLMOD_DOUBLE;
  S.sorted = 1;
  S.packed = 1;
  return S;
}

// METIS nested dissection of a symmetric pattern (lower triangle, CSC, sorted rows) through its
// supervariables: runs of consecutive columns with one and the same pattern of the full symmetric
// matrix, as the 3 (solid) or 6 (shell) DOFs of a mesh node have. METIS then orders a graph of a
// third or a sixth of the vertices and a ninth or a 36th of the edges: on the solid strip of issue
// #20 (291 600 DOFs, 97 200 nodes) the ordering took 2 s of the 2.3 s that cholmod_analyze spent
// on the DOF graph. Returns the DOF permutation (each supervariable's columns kept together, in
// their order), or nothing when the pattern has no supervariables to speak of (fewer than 1.5
// columns each) or METIS fails: the caller then orders the DOF graph itself.
std::vector<int> metis_on_supervariables(const int* ap, const int* ai, Eigen::Index n, cholmod_common* c) {
  // A hash of each column's full pattern (its lower part and the row of the upper part), summed
  // over the row indices, with the column count. Merging needs equal hashes and lower parts that
  // agree entry by entry; the upper parts rest on the hash, and a collision there would only merge
  // two columns of different patterns: a coarser graph for METIS, still a valid permutation.
  auto mix = [](std::uint64_t x) {
    x += 0x9e3779b97f4a7c15ULL;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
    return x ^ (x >> 31);
  };
  std::vector<std::uint64_t> hash(static_cast<size_t>(n), 0);
  std::vector<int> count(static_cast<size_t>(n), 0);
  for (Eigen::Index j = 0; j < n; ++j)
    for (int q = ap[j]; q < ap[j + 1]; ++q) {
      const int i = ai[q];
      hash[size_t(j)] += mix(std::uint64_t(i));
      ++count[size_t(j)];
      if (i != j) {
        hash[size_t(i)] += mix(std::uint64_t(j));
        ++count[size_t(i)];
      }
    }
  // Columns j and j + 1 have the same full pattern when their hashes and counts agree and (the exact
  // test) the lower part of j equals the lower part of j + 1 with j + 1 added in front: j + 1's upper
  // part then is j's upper part plus j itself, which the hash of the whole pattern has confirmed.
  auto same = [&](Eigen::Index j) {
    const Eigen::Index k = j + 1;
    if (hash[size_t(j)] != hash[size_t(k)] || count[size_t(j)] != count[size_t(k)]) return false;
    const int nj = ap[j + 1] - ap[j], nk = ap[k + 1] - ap[k];
    if (nj != nk + 1 || nj < 2 || ai[ap[j]] != j || ai[ap[j] + 1] != k) return false;
    return std::equal(ai + ap[j] + 1, ai + ap[j + 1], ai + ap[k]);
  };
  std::vector<int> group(static_cast<size_t>(n));  // supervariable of each column (ascending)
  std::vector<int> first;             // first column of each supervariable
  for (Eigen::Index j = 0; j < n; ++j) {
    if (j == 0 || !same(j - 1)) first.push_back(int(j));
    group[size_t(j)] = int(first.size()) - 1;
  }
  const Eigen::Index ng = Eigen::Index(first.size());
  first.push_back(int(n));
  if (ng < 1 || 2 * n < 3 * ng) return {};
  // The supervariable graph's lower triangle: the rows of each group's first column, as groups.
  std::vector<int> gp(size_t(ng) + 1, 0), gi;
  gi.reserve(size_t(ap[n]) / 4);
  for (Eigen::Index g = 0; g < ng; ++g) {
    const int j = first[size_t(g)];
    int last = -1;
    for (int q = ap[j]; q < ap[j + 1]; ++q) {
      const int h = group[size_t(ai[q])];
      if (h != last) gi.push_back(h);
      last = h;
    }
    gp[size_t(g) + 1] = int(gi.size());
  }
  cholmod_sparse G = lower_triangle_view(ng, gp.data(), gi.data());
  std::vector<int> gperm(static_cast<size_t>(ng));
  if (!cholmod_metis(&G, nullptr, 0, 0, gperm.data(), c)) return {};
  std::vector<int> perm;
  perm.reserve(size_t(n));
  for (Eigen::Index k = 0; k < ng; ++k)
    for (int j = first[size_t(gperm[size_t(k)])]; j < first[size_t(gperm[size_t(k)]) + 1]; ++j) perm.push_back(j);
  return perm;
}

// Blocks of right-hand sides for models of at least this many DOFs are solved in two halves at once
// (CholmodShiftInvert::solve_block); below it a solve takes milliseconds and stays one call.
constexpr Eigen::Index kSplitSolveRows = 20000;

// (K - sigma M)^{-1} through one CHOLMOD supernodal Cholesky factorization, called through CHOLMOD's
// own interface rather than Eigen's wrapper so that
//  - K - sigma M is formed, permuted, as the one matrix CHOLMOD factorizes without a copy of its own
//    (see set_shift), and freed right after the factorization: no matrix copy is alive while the
//    factor is in use;
//  - the fill-reducing ordering is chosen (METIS nested dissection of the nodes' graph: see
//    docs/performance.md for the measurements against AMD; EigenSettings::ordering = [solver]
//    ordering chooses another);
//  - blocks of right-hand sides are solved together (BLAS-3 on the supernodes) with reused workspace.
class CholmodShiftInvert {
 public:
  using Scalar = double;
  CholmodShiftInvert(const SpMat& K, const SpMat& M, Ordering ordering, SymbolicReuse* reuse = nullptr)
      : K_(K), M_(M), ordering_(ordering), reuse_(reuse) {
    use_huge_pages_in_cholmod();
    cholmod_start(&c_);
    c_.supernodal = CHOLMOD_SUPERNODAL;
    c_.final_ll = 1;
    c_.quick_return_if_not_posdef = 1;
    if (ordering == Ordering::Best) {
      c_.nmethods = 0;  // CHOLMOD's default: AMD, then METIS when AMD's fill is poor
    } else {
      c_.nmethods = 1;
      c_.method[0].ordering = ordering == Ordering::Amd      ? CHOLMOD_AMD
                              : ordering == Ordering::Nesdis ? CHOLMOD_NESDIS
                                                             : CHOLMOD_METIS;
    }
  }
  ~CholmodShiftInvert() {
    if (L_) cholmod_free_factor(&L_, &c_);
    cholmod_finish(&c_);
  }
  CholmodShiftInvert(const CholmodShiftInvert&) = delete;
  CholmodShiftInvert& operator=(const CholmodShiftInvert&) = delete;

  Eigen::Index rows() const { return K_.rows(); }
  Eigen::Index cols() const { return K_.cols(); }
  // Factorizes P = A(p, p), A = K - sigma M, for a fill-reducing permutation p (METIS on the
  // supervariable graph, then the elimination tree's postorder from cholmod_analyze_p on A's
  // pattern; that analysis is P's too). P is built here, in CHOLMOD's
  // lower-triangle form, straight from K and M, and factorized in its natural order: CHOLMOD then
  // takes it as it is (cholmod_factorize copies a permuted lower-triangle input twice, A2 = (PAP)^T
  // and A1 = A2^T, and a values array of A would have lived next to them). While the numeric
  // factorization runs, only K, M, P and the factor are alive; P is freed right after. The factor
  // equals the one of A with p to the last bit (the same matrix, entry by entry).
  void set_shift(double sigma) {
    if (L_ && sigma == factored_sigma_) return;  // factorized for this shift already
    factored_sigma_ = std::numeric_limits<double>::quiet_NaN();  // until the factorization below succeeds
    const auto t0 = Clock::now();
    if (!K_.isCompressed() || !M_.isCompressed()) throw SolverError("internal: uncompressed sparse matrices");
    const Eigen::Index n = K_.rows(), nnz = K_.nonZeros();
    const int *ko = K_.outerIndexPtr(), *ki = K_.innerIndexPtr(), *mo = M_.outerIndexPtr(), *mi = M_.innerIndexPtr();
    // fem::assemble's M is K's pattern less M's exact zeros: A then lives on K's index arrays, each M
    // column merged into K's by a forward walk (values equal those of a shared pattern to the last
    // bit: k - sigma * 0 = k). A model whose M has entries outside K's pattern gets A = K - sigma M.
    bool inside = M_.nonZeros() <= nnz;
    for (Eigen::Index j = 0; j < n && inside; ++j) {
      int q = ko[j];
      for (int p = mo[j]; p < mo[j + 1]; ++p) {
        while (q < ko[j + 1] && ki[q] < mi[p]) ++q;
        if (q == ko[j + 1] || ki[q] != mi[p]) {
          inside = false;
          break;
        }
      }
    }
    SpMat general;  // only when M has an entry outside K's pattern
    if (!inside) {
      general = K_ - sigma * M_;
      general.makeCompressed();
    }
    const int* ap = inside ? ko : general.outerIndexPtr();
    const int* ai = inside ? ki : general.innerIndexPtr();
    const Eigen::Index anz = ap[n];
    if (L_) cholmod_free_factor(&L_, &c_);
    double lnz = 0, fl = 0;
    if (reuse_) {  // the kept analysis of this pattern, if there is one
      SymbolicReuse::Impl& k = reuse_->impl();
      std::lock_guard<std::mutex> lock(k.mutex);
      if (k.L && k.ordering == ordering_ && k.p.size() == size_t(n + 1) && k.i.size() == size_t(anz) &&
          std::equal(ap, ap + n + 1, k.p.begin()) && std::equal(ai, ai + anz, k.i.begin())) {
        L_ = cholmod_copy_factor(k.L, &c_);
        if (L_) {
          reused_analysis = true;
          ++k.reuses;
          lnz = k.lnz;
          fl = k.fl;
          perm_ = k.perm;
        }
      }
    }
    if (!L_) {  // the fill-reducing permutation and the symbolic factor, from A's pattern
      cholmod_sparse S = lower_triangle_view(n, ap, ai);
      cholmod_factor* L0 = nullptr;
      if (ordering_ == Ordering::Metis) {
        // METIS on the graph of the supervariables (the DOFs of a node), expanded, then CHOLMOD's
        // postorder of the elimination tree on top (ordering CHOLMOD_GIVEN).
        std::vector<int> given = metis_on_supervariables(ap, ai, n, &c_);
        if (!given.empty()) {
          const int nmethods = c_.nmethods, ordering = c_.method[0].ordering;
          c_.nmethods = 1;
          c_.method[0].ordering = CHOLMOD_GIVEN;
          L0 = cholmod_analyze_p(&S, given.data(), nullptr, 0, &c_);
          c_.nmethods = nmethods;
          c_.method[0].ordering = ordering;
        }
      }
      if (!L0) L0 = cholmod_analyze(&S, &c_);
      if (!L0) throw SolverError("CHOLMOD analysis failed (out of memory?)");
      L_ = L0;
      lnz = c_.lnz;
      fl = c_.fl;
      const int* perm = static_cast<const int*>(L_->Perm);
      perm_.assign(perm, perm + n);
      // A's analysis with p is P's in its natural order: P is A(p, p) and its elimination tree is
      // postordered already, so etree, column counts and supernodes are the same (checked entry by
      // entry against cholmod_analyze of P with the natural ordering: supernodes, their row
      // patterns and every column count equal, on the solid strip and the shell strip). Only the
      // factor's permutation changes, to the identity, which cholmod_factorize then takes as it is.
      int* identity = static_cast<int*>(L_->Perm);
      std::iota(identity, identity + n, 0);
      if (L_->IPerm) std::iota(static_cast<int*>(L_->IPerm), static_cast<int*>(L_->IPerm) + n, 0);
      L_->ordering = CHOLMOD_NATURAL;
      if (reuse_) {
        SymbolicReuse::Impl& k = reuse_->impl();
        std::lock_guard<std::mutex> lock(k.mutex);
        ++k.analyses;
        if (k.L) cholmod_free_factor(&k.L, &k.c);
        k.L = cholmod_copy_factor(L_, &k.c);
        k.p.assign(ap, ap + n + 1);
        k.i.assign(ai, ai + anz);
        k.perm = perm_;
        k.ordering = ordering_;
        k.lnz = lnz;
        k.fl = fl;
      }
    }
    // P = A(p, p), lower triangle: A(r, c) goes to P(max(r', c'), min(r', c')) with r' = pinv[r].
    std::vector<int> Pp(static_cast<size_t>(n) + 1, 0);
    const std::unique_ptr<int[]> Pi(new int[size_t(anz)]);  // uninitialised: advised before the fill
    const std::unique_ptr<double[]> Px(new double[size_t(anz)]);
    fem::advise_huge_pages(Pi.get(), size_t(anz) * sizeof(int));
    fem::advise_huge_pages(Px.get(), size_t(anz) * sizeof(double));
    {
      std::vector<int> pinv(static_cast<size_t>(n));
      for (Eigen::Index i = 0; i < n; ++i) pinv[size_t(perm_[size_t(i)])] = int(i);
      for (Eigen::Index c = 0; c < n; ++c)
        for (int q = ap[c]; q < ap[c + 1]; ++q) ++Pp[size_t(std::min(pinv[size_t(ai[q])], pinv[size_t(c)])) + 1];
      for (Eigen::Index c = 0; c < n; ++c) Pp[size_t(c) + 1] += Pp[size_t(c)];
      std::vector<int> next(Pp.begin(), Pp.end() - 1);
      const double* kv = inside ? K_.valuePtr() : general.valuePtr();
      const double* mv = M_.valuePtr();
      for (Eigen::Index c = 0; c < n; ++c) {
        int p = inside ? mo[c] : 0;
        for (int q = ap[c]; q < ap[c + 1]; ++q) {
          double a = kv[q];
          if (inside && p < mo[c + 1] && mi[p] == ai[q]) a = a - sigma * mv[p++];
          const int r2 = pinv[size_t(ai[q])], c2 = pinv[size_t(c)];
          const int at = next[size_t(std::min(r2, c2))]++;
          Pi[size_t(at)] = std::max(r2, c2);
          Px[size_t(at)] = a;
        }
      }
    }
    // Columns sorted by row, as CHOLMOD's own permuted copy was.
#pragma omp parallel
    {
      std::vector<std::pair<int, double>> col;
#pragma omp for schedule(dynamic, 1024)
      for (Eigen::Index c = 0; c < n; ++c) {
        const int b = Pp[size_t(c)], e = Pp[size_t(c) + 1];
        col.clear();
        for (int q = b; q < e; ++q) col.emplace_back(Pi[size_t(q)], Px[size_t(q)]);
        std::sort(col.begin(), col.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
        for (int q = b; q < e; ++q) {
          Pi[size_t(q)] = col[size_t(q - b)].first;
          Px[size_t(q)] = col[size_t(q - b)].second;
        }
      }
    }
    SpMat().swap(general);
    cholmod_sparse P = lower_triangle_view(n, Pp.data(), Pi.get(), Px.get());
    const double t_analyze = seconds_since(t0);
    const int ok = cholmod_factorize(&P, L_, &c_);
    if (!ok || c_.status == CHOLMOD_NOT_POSDEF || c_.status < 0)
      throw SolverError(
          "the stiffness matrix is singular even with the mass shift (a part with neither supports nor "
          "mass, or a mechanism): check supports, ties and sections");
    factor_seconds = seconds_since(t0);
    ordering_seconds = t_analyze;
    factor_nonzeros = lnz;
    factor_flops = fl;
    factored_sigma_ = sigma;
  }
  // Y = A^{-1} X for a column-major block of k vectors (X and Y may not alias): A = P^T L L^T P with
  // the permutation applied here (the factor is of P = A(p, p) in natural order).
  // A large block is solved as two halves of its columns at once, one per thread, each through
  // its own cholmod_common and workspace with OpenBLAS on one thread: a supernodal solve streams
  // the whole factor through memory for a few flops per entry, and OpenBLAS's second thread gains
  // nothing on those thin right-hand sides, so two halves on two cores read the factor side by side
  // (the solid strip of issue #20: see docs/performance.md). The halves are fixed by k alone, so the
  // result is the same on any number of threads.
  void solve_block(const double* x, double* y, int k) const {
    const auto t0 = Clock::now();
    const Eigen::Index n = rows();
    permuted_.resize(size_t(n) * size_t(k));
    for (int c = 0; c < k; ++c)
      for (Eigen::Index i = 0; i < n; ++i) permuted_[size_t(c * n + i)] = x[size_t(c * n + perm_[size_t(i)])];
    const int parts = k >= 2 && n >= kSplitSolveRows ? 2 : 1;
    const int cut[3] = {0, parts == 2 ? (k + 1) / 2 : k, k};
    std::atomic<bool> failed{false};
    auto solve_part = [&](int part) {
      const int c0 = cut[part], c1 = cut[part + 1];
      cholmod_dense B{};
      B.nrow = size_t(n);
      B.ncol = size_t(c1 - c0);
      B.nzmax = B.nrow * B.ncol;
      B.d = B.nrow;
      B.x = permuted_.data() + size_t(c0) * size_t(n);
      B.xtype = CHOLMOD_REAL;
      B.dtype = CHOLMOD_DOUBLE;
      Workspace& w = work_[part];
      if (!cholmod_solve2(CHOLMOD_A, L_, &B, nullptr, &w.X, nullptr, &w.Y, &w.E, &w.c) || !w.X) {
        failed = true;
        return;
      }
      const double* z = static_cast<const double*>(w.X->x);
      for (int c = c0; c < c1; ++c)
        for (Eigen::Index i = 0; i < n; ++i) y[size_t(c * n + perm_[size_t(i)])] = z[size_t((c - c0) * n + i)];
      cholmod_free_dense(&w.X, &w.c);  // not kept: the block's size changes between calls
    };
    if (parts == 1) {
      solve_part(0);
    } else {
      const ScopedBlasThreads one_blas_thread(1);
#pragma omp parallel for num_threads(2) schedule(static, 1)
      for (int part = 0; part < 2; ++part) solve_part(part);
    }
    if (failed) throw SolverError("CHOLMOD solve failed");
    applications += k;
    ++block_solves;
    solve_seconds += seconds_since(t0);
  }
  // What Lanczos sees: scale (K - sigma M)^{-1}, with `scale` set so that its largest eigenvalue is
  // about 1 (see solve_lowest_modes); solve() below stays unscaled.
  void perform_op(const double* x_in, double* y_out) const {
    solve_block(x_in, y_out, 1);
    if (scale != 1.0)
      for (Eigen::Index i = 0; i < rows(); ++i) y_out[i] *= scale;
  }
  double scale = 1.0;
  Eigen::MatrixXd solve(const Eigen::MatrixXd& X) const {
    Eigen::MatrixXd Y = fresh_block(X.rows(), X.cols());
    solve_block(X.data(), Y.data(), int(X.cols()));
    return Y;
  }
  double factor_seconds = 0.0, ordering_seconds = 0.0, factor_nonzeros = 0.0, factor_flops = 0.0;
  mutable int applications = 0, block_solves = 0;
  mutable double solve_seconds = 0.0;  // inside cholmod_solve2
  bool reused_analysis = false;

 private:
  const SpMat& K_;
  const SpMat& M_;
  Ordering ordering_;
  SymbolicReuse* reuse_;
  double factored_sigma_ = 0.0;
  mutable cholmod_common c_;
  cholmod_factor* L_ = nullptr;  // of P = A(p, p), natural order
  std::vector<int> perm_;        // p: row i of P is row perm_[i] of A
  mutable std::vector<double> permuted_;  // right-hand sides in P's order
  // cholmod_solve2's common, workspace and result, one set for each half of a split block.
  struct Workspace {
    cholmod_common c;
    cholmod_dense *X = nullptr, *Y = nullptr, *E = nullptr;
    Workspace() { cholmod_start(&c); }
    ~Workspace() {
      if (X) cholmod_free_dense(&X, &c);
      if (Y) cholmod_free_dense(&Y, &c);
      if (E) cholmod_free_dense(&E, &c);
      cholmod_finish(&c);
    }
    Workspace(const Workspace&) = delete;
    Workspace& operator=(const Workspace&) = delete;
  };
  mutable Workspace work_[2];
};

// (K - sigma M)^{-1} restricted to the M-orthogonal complement of a block X of M-orthonormal
// eigenvectors: y = P op(P^T w), P = I - X X^T M, for Spectra's generalized shift-invert mode (which
// passes w = M x). Its dominant eigenvalue is 1/(lambda - sigma) of the lowest eigenpair not in X.
// Lanczos from one start vector spans one direction of each eigenspace (exactly so in exact
// arithmetic): the second member of a degenerate pair enters only through round-off and can be
// missing when the wanted Ritz values converge. Run on this operator, Lanczos finds such a member.
class DeflatedShiftInvert {
 public:
  using Scalar = double;
  DeflatedShiftInvert(const CholmodShiftInvert& op, const Eigen::MatrixXd& X, const Eigen::MatrixXd& MX)
      : op_(op), X_(X), MX_(MX), w_(X.rows()) {}
  Eigen::Index rows() const { return op_.rows(); }
  Eigen::Index cols() const { return op_.cols(); }
  void set_shift(double) {}  // the factorization of K - sigma M exists already
  void perform_op(const double* x_in, double* y_out) const {
    Eigen::Map<const Eigen::VectorXd> w(x_in, rows());
    Eigen::Map<Eigen::VectorXd> y(y_out, rows());
    w_ = w - MX_ * (X_.transpose() * w);
    op_.perform_op(w_.data(), y_out);
    y -= X_ * (MX_.transpose() * y);
  }

 private:
  const CholmodShiftInvert& op_;
  const Eigen::MatrixXd& X_;
  const Eigen::MatrixXd& MX_;
  mutable Eigen::VectorXd w_;
};

// --- Block Lanczos (EigenMethod::Block) ---------------------------------------------------------
// C = (K - sigma M)^{-1} M is self-adjoint in the M inner product; its largest eigenvalues
// nu = 1/(lambda - sigma) belong to the lowest lambda. The basis V (M-orthonormal) grows by blocks
// W = C V_last, each one CHOLMOD solve with b right-hand sides, M-orthogonalised in full against
// V (and against `locked` vectors: the completeness check's deflation). With the coefficients the
// relation C V_a = V H_a holds for all but the newest block (V_a), so the Ritz pairs of H's leading
// part and their residual norms ||C x - nu x||_M = ||H_(last, a) y|| come without further solves.
// Thick restart (Wu & Simon 2000, blocked): the k best Ritz vectors and the newest block are kept,
// with H = [Theta, B^T; B, .].

// Y = A X for a symmetric A stored as its lower triangle (CSC) and a block X of b columns. Eigen's
// selfadjointView product traverses A once per column of X; this one reads A once for the whole
// block, on row-major copies of X and Y (each nonzero updates b contiguous entries; b is a template
// constant up to 16, so that those updates are vector instructions).
// Threads take contiguous column ranges [j0, j1) of about equal nonzero counts. Row i of Y collects
// A(i, j) x_j from the columns j <= i (the stored lower part) and A(j, i) x_j from the columns j > i
// (the transposed part, accumulated in column i itself). A thread therefore writes rows >= j0 only:
// its own rows [j0, j1) in Y directly, and rows >= j1 (the entries of its columns below its diagonal
// block; few when the numbering is banded) into a small spill block sized from its largest row
// index, which the owning threads add after a barrier. No thread writes another's rows, and no
// n x b buffer per thread is allocated or zeroed.
template <int B>
void sym_lower_range(const int* outer, const int* inner, const double* val, Eigen::Index j0, Eigen::Index j1,
                     const double* xr, double* yr, double* spill, int b_runtime) {
  const int b = B > 0 ? B : b_runtime;
  double acc[B > 0 ? B : 1];
  std::vector<double> acc_dyn(B > 0 ? 0 : size_t(b));
  double* a = B > 0 ? acc : acc_dyn.data();
  for (Eigen::Index j = j0; j < j1; ++j) {
    const double* xj = xr + j * b;
    for (int q = 0; q < b; ++q) a[q] = 0.0;
    for (int p = outer[j]; p < outer[j + 1]; ++p) {
      const Eigen::Index i = inner[p];
      const double v = val[p];
      const double* xi = xr + i * b;
      for (int q = 0; q < b; ++q) a[q] += v * xi[q];
      if (i != j) {
        double* yi = i < j1 ? yr + i * b : spill + (i - j1) * b;
        for (int q = 0; q < b; ++q) yi[q] += v * xj[q];
      }
    }
    double* yj = yr + j * b;
    for (int q = 0; q < b; ++q) yj[q] += a[q];
  }
}

using RangeKernel = void (*)(const int*, const int*, const double*, Eigen::Index, Eigen::Index, const double*,
                             double*, double*, int);
template <int... Bs>
RangeKernel range_kernel(int b, std::integer_sequence<int, Bs...>) {
  RangeKernel k = &sym_lower_range<0>;
  ((b == Bs + 1 ? (k = &sym_lower_range<Bs + 1>, 0) : 0), ...);
  return k;
}

Mat sym_lower_times(const SpMat& A, const Mat& X) {
  using RowMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  const Eigen::Index n = A.cols();
  const int b = int(X.cols());
  if (b == 0 || n == 0) return Mat::Zero(n, b);
  const int* outer = A.outerIndexPtr();
  const int* inner = A.innerIndexPtr();
  const double* val = A.valuePtr();
  const RangeKernel kernel = range_kernel(b, std::make_integer_sequence<int, 16>{});
  const int threads = n * b > 200000 ? std::max(1, std::min<int>(omp_get_max_threads(), int(n))) : 1;
  // Column ranges of about equal nonzero counts: thread t owns [cut[t], cut[t + 1]).
  std::vector<Eigen::Index> cut(size_t(threads) + 1, n);
  cut[0] = 0;
  const long nnz = outer[n];
  for (int t = 1; t < threads; ++t)
    cut[size_t(t)] = std::upper_bound(outer, outer + n + 1, int(long(nnz) * t / threads)) - outer - 1;
  for (int t = 1; t <= threads; ++t) cut[size_t(t)] = std::max(cut[size_t(t)], cut[size_t(t) - 1]);
  RowMat Xr = fresh_block<RowMat>(n, b), Yr = fresh_block<RowMat>(n, b);
  std::vector<std::vector<double>> spill(static_cast<size_t>(threads));
  std::vector<Eigen::Index> spill_end(size_t(threads), 0);  // spill t covers rows [cut[t + 1], spill_end[t])
  Mat Y = fresh_block(n, b);
#pragma omp parallel num_threads(threads)
  {
    const int t = threads > 1 ? omp_get_thread_num() : 0;
    const Eigen::Index j0 = cut[size_t(t)], j1 = cut[size_t(t) + 1];
    for (Eigen::Index i = j0; i < j1; ++i)
      for (int q = 0; q < b; ++q) {
        Xr(i, q) = X(i, q);
        Yr(i, q) = 0.0;
      }
    Eigen::Index last = j1;  // one past the largest row index of this thread's entries
    for (int p = outer[j0]; p < outer[j1]; ++p) last = std::max<Eigen::Index>(last, inner[p] + 1);
    spill_end[size_t(t)] = last;
    spill[size_t(t)].assign(size_t(last - j1) * size_t(b), 0.0);
#pragma omp barrier
    kernel(outer, inner, val, j0, j1, Xr.data(), Yr.data(), spill[size_t(t)].data(), b);
#pragma omp barrier
    // Add the spills of the threads before this one (only they reach rows >= their own end) that
    // overlap this thread's rows, in thread order, then copy the rows out column-major.
    for (int u = 0; u < t; ++u) {
      const Eigen::Index e = cut[size_t(u) + 1];
      const Eigen::Index r0 = std::max(j0, e), r1 = std::min(j1, spill_end[size_t(u)]);
      const double* sp = spill[size_t(u)].data();
      for (Eigen::Index i = r0; i < r1; ++i)
        for (int q = 0; q < b; ++q) Yr(i, q) += sp[(i - e) * b + q];
    }
    for (int q = 0; q < b; ++q)
      for (Eigen::Index i = j0; i < j1; ++i) Y(i, q) = Yr(i, q);
  }
  return Y;
}

// Dense products of the tall blocks (n rows: Krylov basis, Ritz vectors) with small matrices, split
// over the OpenMP threads by fixed chunks of rows, each chunk one serial Eigen product inside the
// parallel region. Eigen's own parallel product, on these shapes, held about 115 MB more memory
// on the solid strip of issue #20 (291 600 rows). A^T B sums the chunks' partial products in chunk
// order, so both results are independent of the thread count.
// Products under about 2e6 multiply-adds (a few ms) stay one serial Eigen product.
constexpr Eigen::Index kRowChunk = 8192;

// A C for A n x m (m small) and C m x k.
Mat tall_times(const Eigen::Ref<const Mat>& A, const Eigen::Ref<const Mat>& C) {
  const Eigen::Index n = A.rows(), chunks = (n + kRowChunk - 1) / kRowChunk;
  Mat Y = fresh_block(n, C.cols());
  if (n * C.cols() * std::max<Eigen::Index>(1, A.cols()) < 2000000) {
    Y.noalias() = A * C;
    return Y;
  }
#pragma omp parallel for schedule(static)
  for (Eigen::Index c = 0; c < chunks; ++c) {
    const Eigen::Index r0 = c * kRowChunk, rows = std::min(kRowChunk, n - r0);
    Y.middleRows(r0, rows).noalias() = A.middleRows(r0, rows) * C;
  }
  return Y;
}

// A^T B for A n x m and B n x k (m, k small).
Mat tall_inner(const Eigen::Ref<const Mat>& A, const Eigen::Ref<const Mat>& B) {
  const Eigen::Index n = A.rows(), chunks = (n + kRowChunk - 1) / kRowChunk;
  if (n * A.cols() * B.cols() < 2000000) return A.transpose() * B;
  std::vector<Mat> part(static_cast<size_t>(chunks));
#pragma omp parallel for schedule(static)
  for (Eigen::Index c = 0; c < chunks; ++c) {
    const Eigen::Index r0 = c * kRowChunk, rows = std::min(kRowChunk, n - r0);
    part[size_t(c)].noalias() = A.middleRows(r0, rows).transpose() * B.middleRows(r0, rows);
  }
  Mat G = std::move(part[0]);
  for (size_t c = 1; c < part.size(); ++c) G += part[c];
  return G;
}

Mat mprod(const SpMat& M, const Mat& X) { return sym_lower_times(M, X); }

// Columns uniform in [-1/2, 1/2], from a fixed seed (reproducible).
Mat random_block(Eigen::Index n, int b, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  Mat X(n, b);
  for (Eigen::Index q = 0; q < X.size(); ++q) X.data()[q] = u(rng);
  return X;
}

// W -> [B, Q] coefficients: W = B Cb + Q R with Q M-orthonormal and M-orthogonal to B and to the
// locked vectors L (components along L are dropped). Two passes of classical Gram-Schmidt, each
// followed by an orthonormalisation of the block from the eigen decomposition of its Gram matrix. A
// direction that vanishes (dependent columns, or W inside span B: an invariant subspace) is replaced
// by a random direction, with a zero row in R. MQ = M Q on return.
void orthonormalize(const SpMat& M, const Eigen::Ref<const Mat>& B, const Mat& L, const Mat& ML, Mat& W, Mat& MQ,
                    Mat& Cb, Mat& R, std::mt19937& rng) {
  const int b = int(W.cols());
  const Eigen::Index m = B.cols();
  Cb = Mat::Zero(m, b);
  R = Mat::Identity(b, b);
  Mat MW = mprod(M, W);
  for (int pass = 0; pass < 2; ++pass) {
    if (L.cols() > 0) {
      const Mat c = tall_inner(L, MW);
      W -= tall_times(L, c);
    }
    if (m > 0) {
      const Mat c = tall_inner(B, MW);
      W -= tall_times(B, c);
      Cb.noalias() += c * R;
    }
    if (L.cols() > 0 || m > 0) MW = mprod(M, W);
    const Mat WtMW = tall_inner(W, MW);
    const Mat G = 0.5 * (WtMW + WtMW.transpose());
    Eigen::SelfAdjointEigenSolver<Mat> es(G);
    const Eigen::VectorXd sv = es.eigenvalues().cwiseMax(0.0);
    const double smax = sv.maxCoeff();
    Mat U = es.eigenvectors();
    Mat S = Mat::Zero(b, b), Sinv = Mat::Zero(b, b);
    std::vector<int> lost;
    for (int q = 0; q < b; ++q) {
      // A column that kept less than 1e-10 of the block's largest norm is round-off: replace it.
      if (smax > 0 && sv(q) > 1e-20 * smax) {
        S(q, q) = std::sqrt(sv(q));
        Sinv(q, q) = 1.0 / S(q, q);
      } else {
        lost.push_back(q);
      }
    }
    const Mat T = U * Sinv;
    W = tall_times(W, T);
    MW = tall_times(MW, T);
    R = (S * U.transpose()) * R;  // rows of lost directions are zero
    for (int q : lost) {
      Eigen::VectorXd z = random_block(W.rows(), 1, rng).col(0);
      for (int again = 0; again < 2; ++again) {  // against L, B and the block's other columns
        Eigen::VectorXd Mz = M.selfadjointView<Eigen::Lower>() * z;
        if (L.cols() > 0) z -= L * (L.transpose() * Mz);
        if (m > 0) z -= B * (B.transpose() * Mz);
        for (int o = 0; o < b; ++o)
          if (o != q && std::find(lost.begin(), lost.end(), o) == lost.end()) z -= W.col(o) * MW.col(o).dot(z);
        Mz = M.selfadjointView<Eigen::Lower>() * z;
        z /= std::sqrt(z.dot(Mz));
      }
      W.col(q) = z;
      MW.col(q) = M.selfadjointView<Eigen::Lower>() * z;
    }
    // Pass 2 cleans the round-off of pass 1: W is now M-orthonormal up to that round-off.
  }
  MQ = std::move(MW);
}

struct BlockLanczosResult {
  Eigen::VectorXd nu;  // descending (largest first): the lowest lambda first
  Mat X;               // Ritz vectors, M-orthonormal
  int steps = 0;       // block steps (one block solve each)
  int restarts = 0;
  bool converged = false;
};

// The `want` largest eigenvalues of C on the M-complement of `locked` (n x l, M-orthonormal; ML = M L).
// b = start.cols(); the basis holds at most `capacity` vectors; converged when each of the first
// `converge` (<= want) Ritz pairs has ||C x - nu x||_M <= tol * nu. The others come along: the guard
// modes, which only need to be near enough for the refinement pass.
BlockLanczosResult block_lanczos(const CholmodShiftInvert& op, const SpMat& M, const Mat& locked, const Mat& Mlocked,
                                 Mat start, int want, int converge, int capacity, double tol, int max_steps,
                                 std::mt19937& rng) {
  const Eigen::Index n = op.rows();
  const int b = int(start.cols());
  capacity = std::max(capacity, want + 2 * b);
  Mat V = fresh_block(n, capacity);
  Mat H = Mat::Zero(capacity, capacity);
  Mat MQ, Cb, R;
  orthonormalize(M, V.leftCols(0), locked, Mlocked, start, MQ, Cb, R, rng);
  V.leftCols(b) = start;
  int m = b;      // basis size
  int known = 0;  // columns of V whose images C v are expressed in H (all but the newest block)
  BlockLanczosResult out;
  Mat Vlast_M = MQ;  // M times the newest block
  while (true) {
    // Expand the newest block: W = C V_last = A^{-1} (M V_last).
    Mat W = op.solve(Vlast_M);
    ++out.steps;
    orthonormalize(M, V.leftCols(m), locked, Mlocked, W, MQ, Cb, R, rng);
    H.block(0, m - b, m, b) = Cb;
    H.block(m, m - b, b, b) = R;
    V.middleCols(m, b) = W;
    Vlast_M = std::move(MQ);
    known = m;
    m += b;
    // Rayleigh-Ritz on the known part (H symmetric in exact arithmetic: take its symmetric part).
    const Mat Ha = 0.5 * (H.topLeftCorner(known, known) + H.topLeftCorner(known, known).transpose());
    Eigen::SelfAdjointEigenSolver<Mat> es(Ha);
    if (es.info() != Eigen::Success) throw SolverError("block Lanczos: Rayleigh-Ritz failed");
    // Largest first.
    const int w = std::min(want, known);
    const Mat Y = es.eigenvectors().rightCols(w).rowwise().reverse();
    const Eigen::VectorXd theta = es.eigenvalues().tail(w).reverse();
    const Mat resid = H.block(known, 0, b, known) * Y;  // C x - nu x = V_new (this) for x = V_a y
    bool ok = w == want;
    for (int q = 0; q < std::min(w, converge) && ok; ++q) ok = resid.col(q).norm() <= tol * std::abs(theta(q));
    if (ok || out.steps >= max_steps) {
      out.converged = ok;
      out.nu = theta;
      out.X = tall_times(V.leftCols(known), Y);
      return out;
    }
    if (m + b > capacity) {  // thick restart: the k best Ritz vectors and the newest block
      const int k = std::min(known - b, std::max(want, capacity - 3 * b));
      const Mat Yk = es.eigenvectors().rightCols(k).rowwise().reverse();
      const Eigen::VectorXd tk = es.eigenvalues().tail(k).reverse();
      const Mat Bk = H.block(known, 0, b, known) * Yk;
      const Mat Xk = tall_times(V.leftCols(known), Yk);
      const Mat Vnew = V.middleCols(known, b);
      V.leftCols(k) = Xk;
      V.middleCols(k, b) = Vnew;
      H.setZero();
      H.topLeftCorner(k, k) = tk.asDiagonal();
      H.block(k, 0, b, k) = Bk;
      H.block(0, k, k, b) = Bk.transpose();  // (not read: only the lower part of known columns is)
      m = k + b;
      ++out.restarts;
    }
  }
}

// r = K x - lambda M x accumulated in extended precision from the stored lower triangles. In double,
// the rounding of K x alone is eps * ||K|| ||x||, which for thin shells (shear and membrane
// stiffness >> bending) swamps the residual of the low modes and says nothing about the pair.
// In the same pass over K, |x|^T |K| |x| per mode (in double; times eps it is the round-off level of
// x^T K x, EigenResult::roundoff_levels). The modes are split into one group per OpenMP thread; each
// group reads K and M once for all its modes. Every mode's sums run in the same order whatever the
// grouping, so neither result depends on the thread count.
Eigen::MatrixXd residuals_extended(const SpMat& K, const SpMat& M, const Eigen::MatrixXd& X,
                                   const Eigen::VectorXd& lambda, Eigen::VectorXd& abs_energy) {
  const Eigen::Index n = X.rows();
  const int m = int(X.cols());
  const int groups = std::max(1, std::min(m, omp_get_max_threads()));
  Eigen::MatrixXd R(n, m);
  abs_energy = Eigen::VectorXd::Zero(m);
#pragma omp parallel for schedule(static, 1) num_threads(groups)
  for (int g = 0; g < groups; ++g) {
    const int k0 = int(long(m) * g / groups), k1 = int(long(m) * (g + 1) / groups), mg = k1 - k0;
    std::vector<long double> acc(size_t(n) * mg, 0.0L);  // row-major: acc[i * mg + k]
    std::vector<long double> lam(lambda.data() + k0, lambda.data() + k1);
    std::vector<double> q(size_t(mg), 0.0);
    for (Eigen::Index j = 0; j < n; ++j) {
      long double* aj = &acc[size_t(j) * mg];
      for (SpMat::InnerIterator it(K, j); it; ++it) {
        const Eigen::Index i = it.row();
        const long double v = it.value();
        const double w = std::abs(it.value()) * (i == j ? 1.0 : 2.0);
        long double* ai = &acc[size_t(i) * mg];
        for (int k = 0; k < mg; ++k) {
          ai[k] += v * X(j, k0 + k);
          if (i != j) aj[k] += v * X(i, k0 + k);
          q[size_t(k)] += w * (std::abs(X(i, k0 + k)) * std::abs(X(j, k0 + k)));
        }
      }
      for (SpMat::InnerIterator it(M, j); it; ++it) {
        const Eigen::Index i = it.row();
        const long double v = it.value();
        long double* ai = &acc[size_t(i) * mg];
        for (int k = 0; k < mg; ++k) {
          ai[k] -= lam[k] * v * X(j, k0 + k);
          if (i != j) aj[k] -= lam[k] * v * X(i, k0 + k);
        }
      }
    }
    for (Eigen::Index i = 0; i < n; ++i)
      for (int k = 0; k < mg; ++k) R(i, k0 + k) = double(acc[size_t(i) * mg + k]);
    for (int k = 0; k < mg; ++k) abs_energy(k0 + k) = q[size_t(k)];
  }
  return R;
}

// apply_inverse(R) = (K - sigma M)^{-1} R for a block R, for the energy-norm residuals.
void finish(const SpMat& K, const SpMat& M, double sigma, EigenResult& r,
            const std::function<Eigen::MatrixXd(const Eigen::MatrixXd&)>& apply_inverse) {
  const int n = int(r.vectors.cols());
  // Sort ascending and mass-normalise.
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return r.eigenvalues(a) < r.eigenvalues(b); });
  Eigen::VectorXd lam(n);
  Eigen::MatrixXd X(r.vectors.rows(), n);
  for (int k = 0; k < n; ++k) {
    lam(k) = r.eigenvalues(order[k]);
    X.col(k) = r.vectors.col(order[k]);
  }
  Eigen::MatrixXd MX = sym_lower_times(M, X);
  for (int k = 0; k < n; ++k) {
    const double m = X.col(k).dot(MX.col(k));
    if (!(m > 0.0) || !std::isfinite(m)) throw SolverError("mode with non-positive generalized mass");
    X.col(k) /= std::sqrt(m);
    MX.col(k) /= std::sqrt(m);
  }
  // Sign convention: the largest component of each mode is positive (reproducible output).
  for (int k = 0; k < n; ++k) {
    Eigen::Index i;
    X.col(k).cwiseAbs().maxCoeff(&i);
    if (X(i, k) < 0) {
      X.col(k) = -X.col(k);
      MX.col(k) = -MX.col(k);
    }
  }
  Eigen::MatrixXd KX = sym_lower_times(K, X);
  r.residuals.resize(n);
  r.euclidean_residuals.resize(n);
  Eigen::VectorXd abs_energy;  // |x|^T |K| |x|
  Eigen::MatrixXd R = residuals_extended(K, M, X, lam, abs_energy);
  // The Rayleigh quotient from the extended-precision residual: lambda + x^T (K x - lambda M x) for a
  // mass-normalised x. The Rayleigh-Ritz eigenvalue before it carries the double rounding of x^T K x,
  // up to eps |x|^T |K| |x| (roundoff_levels): on a solid strip whose K entries dwarf lambda M, the
  // first mode's eigenvalue moved by 5e-7 of itself with nothing but the order of the factor's sums
  // (another fill-reducing ordering). This quotient is the pair's own, to the extended precision of
  // the residual, and its residual (R less the correction times M x) is the smaller one.
  for (int k = 0; k < n; ++k) {
    const double d = X.col(k).dot(R.col(k));
    lam(k) += d;
    R.col(k) -= d * MX.col(k);
  }
  const Eigen::MatrixXd Y = apply_inverse(R);
  for (int k = 0; k < n; ++k) {
    const double denom = std::max(KX.col(k).norm(), std::abs(sigma) * MX.col(k).norm());
    r.euclidean_residuals(k) = R.col(k).norm() / denom;
    // x^T (K - sigma M) x = lambda - sigma for a mass-normalised x.
    r.residuals(k) = std::sqrt(std::abs(R.col(k).dot(Y.col(k))) / std::abs(lam(k) - sigma));
  }
  // eps |x|^T |K| |x| (summed in residuals_extended's pass over K: no |K| copy next to the factor).
  r.roundoff_levels = std::numeric_limits<double>::epsilon() * abs_energy;
  r.orthogonality_error = (tall_inner(X, MX) - Eigen::MatrixXd::Identity(n, n)).cwiseAbs().maxCoeff();
  r.eigenvalues = lam;
  r.vectors = std::move(X);
  for (int k = 0; k < n; ++k)
    if (!std::isfinite(r.eigenvalues(k)) || !r.vectors.col(k).allFinite())
      throw SolverError("the eigensolver returned non-finite values");
}

}  // namespace

Eigen::MatrixXd symmetric_lower_product(const SpMat& A, const Eigen::MatrixXd& X) { return sym_lower_times(A, X); }

ResidentMemory resident_memory() {
  ResidentMemory r;
  if (std::FILE* f = std::fopen("/proc/self/status", "r")) {
    char line[256];
    while (std::fgets(line, sizeof line, f)) {
      long kb = 0;
      if (std::sscanf(line, "VmRSS: %ld kB", &kb) == 1) r.now_mb = kb / 1024.0;
      if (std::sscanf(line, "VmHWM: %ld kB", &kb) == 1) r.peak_mb = kb / 1024.0;
    }
    std::fclose(f);
  }
  return r;
}

EigenResult solve_dense(const SpMat& K, const SpMat& M, int modes) {
  const auto t0 = Clock::now();
  const SpMat Kfull = SpMat(K.selfadjointView<Eigen::Lower>());
  const SpMat Mfull = SpMat(M.selfadjointView<Eigen::Lower>());
  const Eigen::MatrixXd Kd = Eigen::MatrixXd(Kfull), Md = Eigen::MatrixXd(Mfull);
  // Dense shift-invert, like the sparse path: with A = K - sigma M = L L^T (sigma < 0), the
  // eigenvalues nu of C = L^{-1} M L^{-T} are 1/(lambda - sigma). DOFs without mass (a reference
  // point without rotary inertia) give nu = 0, i.e. lambda = infinity, and drop out; a DOF with
  // neither stiffness nor mass makes A singular, which is reported.
  const double shift = -1.0;
  const Eigen::LLT<Eigen::MatrixXd> llt(Kd - shift * Md);
  if (llt.info() != Eigen::Success)
    throw SolverError(
        "the stiffness matrix is singular even with the mass shift (a DOF with neither stiffness nor mass, or "
        "a massless mechanism): check supports, rigid links and sections");
  const auto L = llt.matrixL();
  Eigen::MatrixXd C = L.solve(Md);
  C = L.solve(C.transpose()).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(0.5 * (C + C.transpose()));
  if (es.info() != Eigen::Success) throw SolverError("dense eigensolve failed");
  const Eigen::Index n = Kd.rows();
  const double nu_max = es.eigenvalues().maxCoeff();
  EigenResult r;
  r.eigenvalues.resize(modes);
  r.vectors.resize(n, modes);
  for (int k = 0; k < modes; ++k) {
    const double nu = es.eigenvalues()(n - 1 - k);  // largest nu = lowest lambda
    if (!(nu > 1e-14 * nu_max))
      throw SolverError("fewer finite modes than requested: the model has too few DOFs with mass");
    r.eigenvalues(k) = shift + 1.0 / nu;
    r.vectors.col(k) = L.transpose().solve(es.eigenvectors().col(n - 1 - k));
  }
  r.eigensolve_seconds = seconds_since(t0);
  const double sigma = -1.0;  // any value below the lowest eigenvalue keeps K - sigma M definite
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(Kd - sigma * Md);
  finish(K, M, sigma, r, [&](const Eigen::MatrixXd& B) -> Eigen::MatrixXd { return ldlt.solve(B); });
  return r;
}

EigenResult solve_lowest_modes(const SpMat& K, const SpMat& M, const EigenSettings& s) {
  const int n = int(K.rows());
  if (s.modes < 1) throw SolverError("at least one mode must be requested");
  if (s.modes > n) throw SolverError("more modes requested than free DOFs");
  if (n < s.dense_below || s.modes >= n - 1) return solve_dense(K, M, s.modes);
  if (s.start_vector.size() != 0 && s.start_vector.size() != n)
    throw std::invalid_argument("EigenSettings::start_vector has " + std::to_string(s.start_vector.size()) +
                                " entries for " + std::to_string(n) + " DOFs");

  CholmodShiftInvert op(K, M, s.ordering, s.symbolic.get());
  Spectra::SparseSymMatProd<double, Eigen::Lower> bop(M);
  const int subspace = s.subspace;
  // Guard modes: Lanczos with nev equal to the request can return one partner of a repeated (or
  // very close) pair and the next mode instead of the other; asking for a few more and keeping the
  // lowest makes the requested set complete.
  const int nev = std::min(n - 2, s.modes + std::max(3, s.modes / 4));
  int ncv = std::min(n, std::max(subspace > 0 ? subspace : std::max(2 * nev + 1, 20), nev + 2));
  EigenResult r;
  op.set_shift(s.sigma);
  r.factorization_seconds = op.factor_seconds;
  const ResidentMemory rss_factor = resident_memory();
  const auto t0 = Clock::now();
  std::mt19937 rng(20261217);  // the block method's random vectors: fixed seed, reproducible
  bool krylov_done = false;
  std::string method_note = "Spectra";
  if (s.method == EigenMethod::Block) {
    // Block size: the wanted modes with their guards, so that every wanted mode converges with the
    // gap to mode i + b (a factor 3-10 in lambda for beams and plates) and degenerate eigenspaces up
    // to b members are in the start block's span. Basis: the block and `block_steps` more, at least
    // room for nev kept Ritz vectors plus two blocks (the restart). Converged when the requested
    // modes meet the tolerance; the guards then lag by one or two decades (the solid strip of issue
    // #20: mode 10 at 7e-11 and the guards at 5e-10 to 4e-9 after 7 block steps, where converging
    // the guards too took an 8th) and the refinement pass that follows improves them further.
    const int b = std::max(1, std::min(s.block_size > 0 ? s.block_size : nev, (n - 1) / 3));
    const int capacity = std::min(n, std::max(b * (s.block_steps + 1), nev + 2 * b));
    Mat start = random_block(n, b, rng);
    if (s.start_vector.size() == n) {
      for (Eigen::Index i = 0; i < n; ++i)
        if (s.start_vector(i) == 0.0) start.row(i).setZero();
      start.col(0) = s.start_vector;
    }
    ncv = capacity;
    if (capacity >= nev + 2 * b) {
      // Budget: 100 block steps (a converging model takes 4-12); then Spectra's path decides and
      // reports (the dominating-shift diagnosis, the restart limit), so the failures read as before.
      const BlockLanczosResult res =
          block_lanczos(op, M, Mat(), Mat(), start, nev, s.modes, capacity, s.tolerance,
                        std::min(s.max_iterations, 100), rng);
      r.iterations = res.steps;
      if (res.converged) {
        r.vectors = res.X;
        krylov_done = true;
        method_note = "block b " + std::to_string(b);
      } else {
        method_note = "block b " + std::to_string(b) + " did not converge in " + std::to_string(res.steps) +
                      " steps, then Spectra";
      }
    }
  }
  std::unique_ptr<Spectra::SymGEigsShiftSolver<CholmodShiftInvert, decltype(bop), Spectra::GEigsMode::ShiftInvert>>
      eigs;
  if (!krylov_done) {
    if (s.method == EigenMethod::Block)
      ncv = std::min(n, std::max(subspace > 0 ? subspace : std::max(2 * nev + 1, 20), nev + 2));
    // The constructor calls set_shift, which keeps the factorization made above.
    eigs = std::make_unique<
        Spectra::SymGEigsShiftSolver<CholmodShiftInvert, decltype(bop), Spectra::GEigsMode::ShiftInvert>>(op, bop, nev,
                                                                                                          ncv, s.sigma);
    // Spectra counts a Ritz value nu = 1/(lambda - sigma) converged when its residual is below
    // tolerance * max(|nu|, eps^(2/3)): an absolute floor of 3.7e-11 once |nu| is that small, i.e. for
    // eigenvalues above ~1e10 rad^2/s^2 (16 kHz with the 1 Hz default shift, or a model in other
    // time units), where the elastic modes then came out with residuals of 2e-5 to 3e-4. Lanczos runs
    // on the operator scaled so that its largest eigenvalue is about 1; two steps of inverse iteration
    // from a fixed vector estimate that eigenvalue (Rayleigh quotient, a lower bound).
    double nu = 0;
    {
      Eigen::VectorXd x = Eigen::VectorXd::Ones(n);
      for (int it = 0; it < 2; ++it) {
        const Eigen::VectorXd Mx = M.selfadjointView<Eigen::Lower>() * x;
        const Eigen::VectorXd y = op.solve(Mx);
        nu = Mx.dot(y) / x.dot(Mx);
        x = y / y.norm();
      }
      if (std::isfinite(nu) && nu > 0) op.scale = 1.0 / nu;
    }
    // A shift far below the lowest eigenvalues squeezes every wanted nu into 1/|sigma| (|sigma| nu -> 1)
    // and Lanczos cannot separate them: at shift_hz = 1e5 on a 20 x 2 strip they differ by ~3e-7 of
    // their size, and the default 1000 restarts took 60 s on the S bench wing and would take tens of
    // minutes on a large one. Models that converge need 1 to 5 restarts (every solve in the suite); so
    // after 100 without convergence, a shift that dominates (|sigma| nu > 0.5) is reported at once.
    // Free models also have |sigma| nu = 1 (rigid modes at lambda = 0) but converge in a few restarts.
    const int first_budget = std::min(s.max_iterations, 100);
    if (s.start_vector.size() == n)
      eigs->init(s.start_vector.data());
    else
      eigs->init();
    int nconv = int(eigs->compute(Spectra::SortRule::LargestMagn, first_budget, s.tolerance));
    const bool converged_first = eigs->info() == Spectra::CompInfo::Successful && nconv >= nev;
    if (!converged_first && std::abs(s.sigma) * nu > 0.5) {
      char buf[320];
      std::snprintf(buf, sizeof buf,
                    "Lanczos did not converge: %d of %d modes after %d restarts; the shift (sigma = %.3g, "
                    "shift_hz = %.3g) dominates the lowest eigenvalues: choose shift_hz near or below the "
                    "lowest frequency of interest",
                    nconv, nev, int(eigs->num_iterations()), s.sigma,
                    std::sqrt(std::abs(s.sigma)) / (2 * std::numbers::pi));
      throw SolverError(buf);
    }
    if (!converged_first && s.max_iterations > first_budget) {
      eigs->init();
      nconv = int(eigs->compute(Spectra::SortRule::LargestMagn, s.max_iterations, s.tolerance));
    }
    if (eigs->info() != Spectra::CompInfo::Successful || nconv < nev)
      throw SolverError("Lanczos did not converge: " + std::to_string(nconv) + " of " + std::to_string(nev) +
                        " modes after " + std::to_string(eigs->num_iterations()) + " restarts");
    r.vectors = eigs->eigenvectors();
    r.iterations = int(eigs->num_iterations());
  }
  // Lanczos converges the Ritz pairs of (K - sigma M)^{-1} M; in K x = lambda M x the residual of
  // such a vector is amplified by the stiffest modes (rotational DOFs of thin shells: ~1e-6). One
  // step of inverse iteration damps those components by (lambda - sigma)/(lambda_high - sigma),
  // then Rayleigh-Ritz on the refined block restores the eigenpairs (residuals ~1e-12).
  // Rayleigh-Ritz on the block after `passes` steps of inverse iteration; eigenvalues ascending.
  auto refine = [&](int passes) {
    for (int pass = 0; pass < passes; ++pass) {
      const Eigen::MatrixXd& X = r.vectors;
      const Eigen::MatrixXd MX = sym_lower_times(M, X);
      const Eigen::MatrixXd Y = op.solve(MX);
      const Eigen::MatrixXd Kp = tall_inner(Y, sym_lower_times(K, Y));
      const Eigen::MatrixXd Mp = tall_inner(Y, sym_lower_times(M, Y));
      Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> ritz(0.5 * (Kp + Kp.transpose()),
                                                                     0.5 * (Mp + Mp.transpose()));
      if (ritz.info() != Eigen::Success) throw SolverError("Rayleigh-Ritz refinement failed");
      r.eigenvalues = ritz.eigenvalues();
      r.vectors = tall_times(Y, ritz.eigenvectors());
    }
  };
  // Rayleigh-Ritz on the current block without a solve (ascending), for no refinement pass.
  auto rayleigh_ritz = [&] {
    const Eigen::MatrixXd& X = r.vectors;
    const Eigen::MatrixXd Kp = tall_inner(X, sym_lower_times(K, X));
    const Eigen::MatrixXd Mp = tall_inner(X, sym_lower_times(M, X));
    Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> ritz(0.5 * (Kp + Kp.transpose()),
                                                                   0.5 * (Mp + Mp.transpose()));
    if (ritz.info() != Eigen::Success) throw SolverError("Rayleigh-Ritz failed");
    r.eigenvalues = ritz.eigenvalues();
    r.vectors = tall_times(X, ritz.eigenvectors());
  };
  // Passes: as asked, or 1 after the block method (its Ritz pairs converge together to the tolerance;
  // a second pass moved no frequency by more than 6e-11 on the solid strip of issue #20 and 8e-12 on
  // the shell strip example, with residuals of the same size) and 2 after Spectra.
  const int passes = s.refinement_steps >= 0 ? s.refinement_steps : krylov_done ? 1 : 2;
  refine(passes);
  if (passes == 0) {
    if (eigs) {  // Spectra returns descending eigenvalues: sort
      // Spectra's lambda = sigma + 1/nu' of the scaled operator: lambda - sigma is scale times that.
      Eigen::VectorXd lam = (s.sigma + op.scale * (eigs->eigenvalues().array() - s.sigma)).matrix();
      std::vector<int> order(lam.size());
      std::iota(order.begin(), order.end(), 0);
      std::sort(order.begin(), order.end(), [&](int a, int b) { return lam(a) < lam(b); });
      Eigen::MatrixXd X(r.vectors.rows(), lam.size());
      r.eigenvalues.resize(lam.size());
      for (int k = 0; k < int(order.size()); ++k) {
        r.eigenvalues(k) = lam(order[k]);
        X.col(k) = r.vectors.col(order[k]);
      }
      r.vectors = std::move(X);
    } else {
      rayleigh_ritz();
    }
  }
  // Completeness: is an eigenvalue at or below the highest requested one missing from the block (the
  // second member of a degenerate pair, see DeflatedShiftInvert)? Lanczos on the deflated operator
  // finds the lowest eigenpairs outside the block; those inside the requested window join the block,
  // and one refinement pass restores the eigenpairs of the enlarged block. Repeated for triples.
  // The block method runs the same check with its own block Lanczos on the deflated operator (the
  // found modes locked, a fresh random start block of 4, the 2 largest wanted, tolerance 1e-4, and
  // 1e-8 again from the same start when one of them lies near the window).
  const auto t_check = Clock::now();
  const int applications_before_check = op.applications;
  if (s.completeness_check) {
    for (int round = 0; round < 4; ++round) {
      const int nb = int(r.vectors.cols());
      if (nb + 3 > n) break;
      const Eigen::MatrixXd X = r.vectors;
      const Eigen::MatrixXd MX = sym_lower_times(M, X);
      Eigen::VectorXd lam;
      Eigen::MatrixXd vec;
      if (eigs) {
        DeflatedShiftInvert dop(op, X, MX);
        const int k = 2, kcv = std::min(n - nb, 20);
        if (kcv <= k) break;
        Spectra::SymGEigsShiftSolver<DeflatedShiftInvert, decltype(bop), Spectra::GEigsMode::ShiftInvert> check(
            dop, bop, k, kcv, s.sigma);
        check.init();
        const int found = int(check.compute(Spectra::SortRule::LargestMagn, 100, 1e-8));
        if (found < 1) break;
        lam = (s.sigma + op.scale * (check.eigenvalues().array() - s.sigma)).matrix();
        vec = check.eigenvectors();
      } else {
        const int bc = 4, want = 2, cap = std::min(n - nb, 6 * bc);
        if (cap < want + 2 * bc) break;
        // First to 1e-2: the question is only whether an eigenvalue lies in the window. A Ritz pair
        // with ||C x - nu x|| <= tol nu has an eigenvalue of C within tol nu of its nu, so lambda - sigma
        // is placed to about tol of itself (closer still: Ritz values converge with the square of the
        // residual). Only if one lies within 10 tol of the window (or inside it) is the run repeated
        // from the same start to 1e-8, for the vectors that join the block. On the solid strip of
        // issue #20 the first eigenvalue outside the block lies at 2.9 times the window's: 4 block
        // steps instead of 6 at 1e-4 (and 9 at 1e-8).
        constexpr double kFirstTolerance = 1e-2;
        const Mat start_check = random_block(n, bc, rng);
        BlockLanczosResult c = block_lanczos(op, M, X, MX, start_check, want, want, cap, kFirstTolerance, 100, rng);
        if (!c.converged) break;
        {
          const double last = r.eigenvalues(s.modes - 1);
          bool near = false;
          for (int q = 0; q < int(c.nu.size()); ++q)
            near = near || s.sigma + 1.0 / c.nu(q) <= last + 10 * kFirstTolerance * std::abs(last - s.sigma);
          if (!near) break;
        }
        c = block_lanczos(op, M, X, MX, start_check, want, want, cap, 1e-8, 100, rng);
        if (!c.converged) break;
        lam = (s.sigma + 1.0 / c.nu.array()).matrix();
        vec = c.X;
      }
      const double last = r.eigenvalues(s.modes - 1);
      std::vector<int> inside;
      for (int q = 0; q < int(lam.size()); ++q)
        if (lam(q) <= last + 1e-8 * std::abs(last - s.sigma)) inside.push_back(q);
      if (inside.empty()) break;
      Eigen::MatrixXd Z(X.rows(), nb + int(inside.size()));
      Z.leftCols(nb) = X;
      for (size_t q = 0; q < inside.size(); ++q) Z.col(nb + q) = vec.col(inside[q]);
      r.vectors = std::move(Z);
      r.modes_recovered += int(inside.size());
      refine(1);
    }
  }
  const double check_seconds = seconds_since(t_check);
  const int check_applications = op.applications - applications_before_check;
  // Rayleigh-Ritz eigenvalues are ascending: keep the requested lowest modes, drop the guards.
  r.eigenvalues.conservativeResize(s.modes);
  r.vectors.conservativeResize(Eigen::NoChange, s.modes);
  r.operator_applications = op.applications;
  const double lanczos_seconds = seconds_since(t0);
  finish(K, M, s.sigma, r, [&](const Eigen::MatrixXd& B) { return op.solve(B); });
  r.block_solves = op.block_solves;
  r.eigensolve_seconds = seconds_since(t0);  // Lanczos, refinement and the residual check
  // Converged Ritz values are not necessarily eigenpairs of K x = lambda M x: with a shift far above
  // the spectrum every 1/(lambda - sigma) is close to -1/sigma and Lanczos "converges" on wrong
  // vectors (shift_hz = 1e6 on the strip: 170 kHz for 5.11 Hz, residuals 0.05-0.08). A correct solve
  // of a shell is at 1e-7 or below (the thin-shell floor, see above), but the first bending mode of a
  // one-element-thick hex20 strip (450 x 12.7 x 1.27 mm, 40 x 4 x 1) sits at a floor of 1.5e-6 to
  // 1.1e-5 that further refinement passes only reshuffle (1 to 4 passes: 7.5e-6, 1.1e-5, 3.4e-6,
  // 1.5e-6; it varies with the BLAS and with the assembly's summation order): the limit is 1e-4,
  // still 500 times below the wrong pairs, or sqrt(tolerance) when that is larger.
  // Rigid-body modes (is_zero_eigenvalue) are exempt: their residual is round-off of K x relative to
  // a small |lambda - sigma| (a free-free strip's rigid modes show up to 3e-5), not an error. The
  // wrong pairs of a huge shift are far from zero (2e10 at sigma -4e13). The check once exempted
  // modes below 0.01 Hz: the strip's rigid modes reached 0.0094 Hz and failed it now and then.
  const double limit = std::max(1e-4, std::sqrt(s.tolerance));
  for (int k = 0; k < int(r.residuals.size()); ++k)
    if (!is_zero_eigenvalue(r.eigenvalues(k), r.roundoff_levels(k), s.sigma) && !(r.residuals(k) <= limit)) {
      char buf[200];
      std::snprintf(buf, sizeof buf,
                    "mode %d is not an eigenpair of the model (relative residual %.2g > %.2g): the Lanczos "
                    "result is wrong; is the shift (sigma = %.3g) far from the lowest eigenvalues?",
                    k + 1, r.residuals(k), limit, s.sigma);
      throw SolverError(buf);
    }
  if (s.profile) {
    const ResidentMemory rss_end = resident_memory();
    std::fprintf(stderr,
                 "profile: n %d, nnz(K lower) %ld, nnz(L) %.0f, factor flops %.3g; ordering+symbolic %.3f s%s, "
                 "numeric %.3f s; Krylov %s, basis %d, %d %s, %d solves in all (%d block solves, %.3f s); "
                 "Lanczos+refinement %.3f s, eigensolve %.3f s; completeness check %.3f s, %d solves, %d modes "
                 "recovered; resident after the factorization %.0f MB (peak %.0f MB), after the eigensolve %.0f MB "
                 "(peak %.0f MB)\n",
                 n, long(K.nonZeros()), op.factor_nonzeros, op.factor_flops, op.ordering_seconds,
                 op.reused_analysis ? " (analysis reused)" : "", op.factor_seconds - op.ordering_seconds,
                 method_note.c_str(), ncv, r.iterations, eigs ? "restarts" : "block steps", op.applications,
                 op.block_solves, op.solve_seconds, lanczos_seconds, r.eigensolve_seconds, check_seconds,
                 check_applications, r.modes_recovered, rss_factor.now_mb, rss_factor.peak_mb, rss_end.now_mb,
                 rss_end.peak_mb);
  }
  return r;
}

}  // namespace halewing::modal
