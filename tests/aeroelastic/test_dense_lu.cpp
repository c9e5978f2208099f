// DenseLU (LAPACK dgetrf/dgetrs) against Eigen's PartialPivLU, which it replaced in the
// harmonic-balance continuation; and the scoped BLAS thread count around it.
#include <gtest/gtest.h>

#include <memory>

#include <Eigen/Dense>
#include <random>

#include "aeroelastic/dense_lu.hpp"
#include "modal/blas_threads.hpp"

using namespace halewing;

// A nonsymmetric 466 x 466 system (the size of the N = 5 continuation; uniform entries plus 30 on
// the diagonal: 2-norm condition number 3.5). Partial pivoting is backward stable, so the residual
// is round-off, n eps ||A|| ||x|| = 5e-14 of it at most here, and the two solutions differ by at
// most the condition number times that (2e-13): the bounds below are 1e-13 and 1e-12.
TEST(DenseLU, SolvesAsEigensPartialPivLU) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  const int n = 466;
  Eigen::MatrixXd A(n, n);
  for (Eigen::Index q = 0; q < A.size(); ++q) A.data()[q] = u(rng);
  A.diagonal().array() += 30.0;
  Eigen::VectorXd b(n);
  for (int i = 0; i < n; ++i) b(i) = u(rng);
  const aeroelastic::DenseLU lu(A);
  EXPECT_FALSE(lu.singular());
  const Eigen::VectorXd x = lu.solve(b);
  const Eigen::VectorXd y = A.partialPivLu().solve(b);
  EXPECT_LE((A * x - b).norm(), 1e-13 * (A.norm() * x.norm()));
  EXPECT_LE((x - y).norm(), 1e-12 * y.norm());
}

// An exactly singular matrix (a zero column) factorizes, says so, and its solve is not finite, as
// Eigen's was: the continuation then rejects the step (it checks dz.allFinite()).
TEST(DenseLU, ExactlySingularMatrixGivesANonFiniteSolve) {
  Eigen::MatrixXd A = Eigen::MatrixXd::Identity(4, 4);
  A(2, 2) = 0.0;
  const aeroelastic::DenseLU lu(A);
  EXPECT_TRUE(lu.singular());
  EXPECT_FALSE(lu.solve(Eigen::VectorXd::Ones(4)).allFinite());
}

TEST(DenseLU, ScopedBlasThreadsRestoresTheCount) {
  const int before = modal::blas_threads();
  if (before == 0) GTEST_SKIP() << "the BLAS in use is not OpenBLAS";
  {
    const modal::ScopedBlasThreads one(1);
    EXPECT_EQ(modal::blas_threads(), 1);
  }
  EXPECT_EQ(modal::blas_threads(), before);
}

// Two scopes that close in the order they opened (the sweep's concurrent solves, each splitting its
// block solves): the count found before the first comes back when the last closes, not the 1 the
// second scope found on opening.
TEST(DenseLU, OverlappingBlasScopesRestoreTheCountFoundFirst) {
  const int before = modal::blas_threads();
  if (before == 0) GTEST_SKIP() << "the BLAS in use is not OpenBLAS";
  modal::set_blas_threads(2);
  {
    auto a = std::make_unique<modal::ScopedBlasThreads>(1);
    auto b = std::make_unique<modal::ScopedBlasThreads>(1);
    EXPECT_EQ(modal::blas_threads(), 1);
    a.reset();
    EXPECT_EQ(modal::blas_threads(), 1) << "a scope is still open";
    b.reset();
  }
  EXPECT_EQ(modal::blas_threads(), 2);
  modal::set_blas_threads(before);
}
