// The block Lanczos path of the eigensolver (EigenMethod::Block, issue #20) against Spectra's
// single-vector Lanczos (EigenMethod::Spectra, the path before it) and closed forms; the block
// sparse product; the symbolic-factorization reuse between solves of one pattern.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <numbers>
#include <random>
#include <vector>

#include "fem/assembly.hpp"
#include "modal/eigensolver.hpp"
#include "tests/modal/plate_models.hpp"

using namespace halewing;
using namespace halewing::modal;
using SpMat = Eigen::SparseMatrix<double>;

namespace {
fem::Material steel() {
  fem::Material m;
  m.name = "steel";
  m.E = 200e9;
  m.nu = 0.3;
  m.rho = 7850.0;
  return m;
}

// Clamped 0.4 x 0.1 m steel plate, 5 mm, 24 x 6 quad8: 2 964 free DOFs (the sparse path).
fem::AssembledSystem plate_system() {
  return fem::assemble(test::plate_model(test::plate_mesh(24, 6, 0.4, 0.1), steel(), 0.005, true, 12));
}

EigenResult solve(const fem::AssembledSystem& sys, EigenMethod method, int modes,
                  std::shared_ptr<SymbolicReuse> symbolic = nullptr) {
  EigenSettings s;
  s.modes = modes;
  s.method = method;
  s.symbolic = std::move(symbolic);
  return solve_lowest_modes(sys.K, sys.M, s);
}
}  // namespace

// The two Krylov methods solve the same pencil: after Rayleigh-Ritz refinement both eigenvalue sets
// are exact up to the round-off with which x^T K x is summed (EigenResult::roundoff_levels, eps
// |x|^T |K| |x|), so they must agree to 1e-10 relative or, where that level is larger (the plate's
// bending modes: rotational DOFs), within twice that level. Residuals as strict as Spectra's path.
TEST(EigenBlock, PlateFrequenciesEqualSpectras) {
  const fem::AssembledSystem sys = plate_system();
  ASSERT_GT(sys.K.rows(), 2000);
  const EigenResult spectra = solve(sys, EigenMethod::Spectra, 12);
  const EigenResult block = solve(sys, EigenMethod::Block, 12);
  ASSERT_EQ(block.eigenvalues.size(), 12);
  for (int k = 0; k < 12; ++k) {
    const double a = block.eigenvalues(k), b = spectra.eigenvalues(k);
    const double allowed = std::max(1e-10 * std::abs(b), 2 * (block.roundoff_levels(k) + spectra.roundoff_levels(k)));
    EXPECT_LE(std::abs(a - b), allowed) << "mode " << k + 1 << ": block " << a << ", Spectra " << b << ", relative "
                                        << std::abs(a - b) / b;
    EXPECT_LT(block.residuals(k), 1e-7) << "mode " << k + 1;
  }
  EXPECT_LT(block.orthogonality_error, 1e-10);
  EXPECT_LT(block.block_solves, spectra.block_solves) << "the block method exists to need fewer solves";
}

// Fixed-free chain of 2000 masses (closed form, as Eigensolver.FixedFreeChainMatchesClosedForm) with
// the block method and a block smaller than the request: restarts are needed and taken.
TEST(EigenBlock, ChainWithSmallBlockMatchesClosedForm) {
  const int n = 2000;
  const double k = 1e4, m = 0.01;
  std::vector<Eigen::Triplet<double>> tk, tm;
  for (int i = 0; i < n; ++i) {
    tm.emplace_back(i, i, m);
    tk.emplace_back(i, i, i < n - 1 ? 2 * k : k);
    if (i > 0) tk.emplace_back(i, i - 1, -k);
  }
  SpMat K(n, n), M(n, n);
  K.setFromTriplets(tk.begin(), tk.end());
  M.setFromTriplets(tm.begin(), tm.end());
  EigenSettings s;
  s.modes = 8;
  s.block_size = 3;
  s.block_steps = 5;
  const EigenResult r = solve_lowest_modes(K, M, s);
  ASSERT_EQ(r.eigenvalues.size(), 8);
  for (int j = 1; j <= 8; ++j) {
    const double exact = 4 * k / m * std::pow(std::sin((2 * j - 1) * std::numbers::pi / (2.0 * (2 * n + 1))), 2);
    EXPECT_NEAR(r.eigenvalues(j - 1) / exact, 1.0, 1e-9) << "mode " << j;
  }
  EXPECT_LT(r.orthogonality_error, 1e-10);
}

// symmetric_lower_product (one pass over the lower triangle for a block) equals Eigen's
// selfadjointView product column by column, on the plate's K (entries of both signs, 2 964 rows).
TEST(EigenBlock, BlockProductEqualsColumnByColumn) {
  const fem::AssembledSystem sys = plate_system();
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  Eigen::MatrixXd X(sys.K.rows(), 13);
  for (Eigen::Index q = 0; q < X.size(); ++q) X.data()[q] = u(rng);
  const Eigen::MatrixXd Y = symmetric_lower_product(sys.K, X);
  for (int c = 0; c < X.cols(); ++c) {
    const Eigen::VectorXd y = sys.K.selfadjointView<Eigen::Lower>() * X.col(c);
    EXPECT_LE((Y.col(c) - y).norm(), 1e-13 * y.norm()) << "column " << c;
  }
}

// The same on a large matrix with a scattered pattern (40 000 rows; each column's diagonal, two
// neighbours and six rows drawn anywhere below it), so that the product runs on the OpenMP threads
// and a thread's entries reach rows of every later thread (the spill blocks); block widths on both
// sides of the template range (1-16) and the one-column case.
TEST(EigenBlock, BlockProductOnThreadsEqualsColumnByColumnForAScatteredPattern) {
  const int n = 40000;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Eigen::Triplet<double>> t;
  for (int j = 0; j < n; ++j) {
    t.emplace_back(j, j, 4.0 + u(rng));
    for (int d = 1; d <= 2 && j + d < n; ++d) t.emplace_back(j + d, j, u(rng));
    if (j + 3 < n) {
      std::uniform_int_distribution<int> row(j + 3, n - 1);
      for (int r = 0; r < 6; ++r) t.emplace_back(row(rng), j, u(rng));
    }
  }
  SpMat A(n, n);
  A.setFromTriplets(t.begin(), t.end());  // duplicates summed: still lower, sorted
  for (const int b : {1, 5, 13, 16, 19}) {
    Eigen::MatrixXd X(n, b);
    for (Eigen::Index q = 0; q < X.size(); ++q) X.data()[q] = u(rng);
    const Eigen::MatrixXd Y = symmetric_lower_product(A, X);
    for (int c = 0; c < b; ++c) {
      const Eigen::VectorXd y = A.selfadjointView<Eigen::Lower>() * X.col(c);
      EXPECT_LE((Y.col(c) - y).norm(), 1e-13 * y.norm()) << "b " << b << ", column " << c;
    }
  }
}

// One pattern, other values: the second solve takes the first one's analysis (analyses 1, reuses 1)
// and its eigenpairs are bit-identical to a solve that analyses afresh (the same ordering and
// supernodes give the same numeric factor). Scaling K by 2 scales the eigenvalues by 2 (to their
// round-off levels). Another pattern is analysed anew.
TEST(EigenBlock, SymbolicAnalysisIsReusedForOnePattern) {
  fem::AssembledSystem sys = plate_system();
  auto reuse = std::make_shared<SymbolicReuse>();
  const EigenResult first = solve(sys, EigenMethod::Block, 6, reuse);
  EXPECT_EQ(reuse->analyses(), 1);
  EXPECT_EQ(reuse->reuses(), 0);
  fem::AssembledSystem stiffer = sys;
  stiffer.K *= 2.0;
  const EigenResult reused = solve(stiffer, EigenMethod::Block, 6, reuse);
  EXPECT_EQ(reuse->analyses(), 1);
  EXPECT_EQ(reuse->reuses(), 1);
  const EigenResult fresh = solve(stiffer, EigenMethod::Block, 6);
  for (int k = 0; k < 6; ++k) {
    EXPECT_EQ(reused.eigenvalues(k), fresh.eigenvalues(k)) << "mode " << k + 1;
    // 2 K: lambda doubles exactly, up to the round-off level of each solve's x^T K x.
    EXPECT_LE(std::abs(reused.eigenvalues(k) - 2 * first.eigenvalues(k)),
              2 * (reused.roundoff_levels(k) + 2 * first.roundoff_levels(k)))
        << "mode " << k + 1;
  }
  EXPECT_EQ((reused.vectors - fresh.vectors).cwiseAbs().maxCoeff(), 0.0);
  // Another mesh: another pattern.
  const fem::AssembledSystem other =
      fem::assemble(test::plate_model(test::plate_mesh(20, 6, 0.4, 0.1), steel(), 0.005, true, 6));
  const EigenResult o = solve(other, EigenMethod::Block, 6, reuse);
  EXPECT_EQ(reuse->analyses(), 2);
  EXPECT_EQ(reuse->reuses(), 1);
  EXPECT_GT(o.eigenvalues(0), 0.0);
}
