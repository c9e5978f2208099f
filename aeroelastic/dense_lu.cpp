#include "aeroelastic/dense_lu.hpp"

#include <stdexcept>
#include <string>

extern "C" {
void dgetrf_(const int* m, const int* n, double* a, const int* lda, int* ipiv, int* info);
void dgetrs_(const char* trans, const int* n, const int* nrhs, const double* a, const int* lda, const int* ipiv,
             double* b, const int* ldb, int* info, std::size_t trans_len);
}

namespace halewing::aeroelastic {

void DenseLU::compute(const Eigen::MatrixXd& A) {
  if (A.rows() != A.cols()) throw std::invalid_argument("DenseLU: the matrix is not square");
  lu_ = A;
  const int n = int(A.rows());
  pivots_.assign(std::size_t(n), 0);
  info_ = 0;
  if (n > 0) dgetrf_(&n, &n, lu_.data(), &n, pivots_.data(), &info_);
  if (info_ < 0) throw std::invalid_argument("DenseLU: dgetrf rejected argument " + std::to_string(-info_));
}

Eigen::VectorXd DenseLU::solve(const Eigen::VectorXd& b) const {
  const int n = int(lu_.rows());
  if (b.size() != n) throw std::invalid_argument("DenseLU: right-hand side of the wrong size");
  Eigen::VectorXd x = b;
  if (n == 0) return x;
  const int one = 1;
  int info = 0;
  dgetrs_("N", &n, &one, lu_.data(), &n, pivots_.data(), x.data(), &n, &info, 1);
  return x;
}

}  // namespace halewing::aeroelastic
