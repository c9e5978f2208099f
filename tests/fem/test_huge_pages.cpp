// fem::copy_with_huge_pages: the copy K -> M of the assembly, made on arrays advised for huge pages
// before their first write, must be the source's pattern and values exactly; advising memory is
// advice only and leaves the contents alone.
#include <gtest/gtest.h>

#include <Eigen/SparseCore>
#include <cstring>
#include <random>
#include <vector>

#include "fem/huge_pages.hpp"

using halewing::fem::advise_huge_pages;
using halewing::fem::copy_with_huge_pages;

TEST(HugePages, CopyIsTheSourceBitForBit) {
  // 3 000 x 3 000 with ~1.2 M entries: the value array (9.6 MB) is above the advice threshold.
  const int n = 3000;
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> col(0, n - 1);
  std::uniform_real_distribution<double> val(-1.0, 1.0);
  std::vector<Eigen::Triplet<double>> t;
  for (int k = 0; k < 1200000; ++k) t.emplace_back(col(rng), col(rng), val(rng));
  Eigen::SparseMatrix<double> A(n, n), B;
  A.setFromTriplets(t.begin(), t.end());
  A.makeCompressed();
  ASSERT_GT(size_t(A.nonZeros()) * sizeof(double), halewing::fem::kHugePageAdviceBytes);
  copy_with_huge_pages(A, B);
  ASSERT_EQ(B.rows(), n);
  ASSERT_EQ(B.cols(), n);
  ASSERT_EQ(B.nonZeros(), A.nonZeros());
  EXPECT_TRUE(B.isCompressed());
  EXPECT_EQ(std::memcmp(A.outerIndexPtr(), B.outerIndexPtr(), sizeof(int) * (n + 1)), 0);
  EXPECT_EQ(std::memcmp(A.innerIndexPtr(), B.innerIndexPtr(), sizeof(int) * A.nonZeros()), 0);
  EXPECT_EQ(std::memcmp(A.valuePtr(), B.valuePtr(), sizeof(double) * A.nonZeros()), 0);
  // An uncompressed source is copied too (Eigen's own assignment).
  Eigen::SparseMatrix<double> U = A, V;
  U.uncompress();
  U.coeffRef(1, 2) = 3.5;
  ASSERT_FALSE(U.isCompressed());
  copy_with_huge_pages(U, V);
  EXPECT_EQ((U - V).norm(), 0.0);
  EXPECT_EQ(V.coeff(1, 2), 3.5);
}

TEST(HugePages, AdviceLeavesTheContentsAlone) {
  std::vector<double> v(size_t(4) << 20);  // 32 MB, written before the advice
  for (size_t i = 0; i < v.size(); ++i) v[i] = double(i);
  advise_huge_pages(v.data(), v.size() * sizeof(double));
  advise_huge_pages(nullptr, 1 << 30);  // nothing to advise
  for (size_t i = 0; i < v.size(); i += 4093) ASSERT_EQ(v[i], double(i));
}
