#pragma once
// LU factorization with partial pivoting of a dense square matrix, P A = L U, by LAPACK's dgetrf
// (and dgetrs for the solves): the system's BLAS/LAPACK (OpenBLAS from scripts/deps) runs it with
// its run-time selected kernels, where Eigen's PartialPivLU is compiled for the build's baseline
// instruction set. On the 466 x 466 arclength systems of the harmonic-balance continuation
// (N = 5 harmonics) one factorization took 2.6 ms against Eigen's 5.8 ms here.
// Same semantics as Eigen::PartialPivLU for what the continuation uses: an exactly singular
// matrix factorizes (info > 0, singular() true) and its solves come out non-finite.
#include <Eigen/Dense>
#include <vector>

namespace halewing::aeroelastic {

class DenseLU {
 public:
  DenseLU() = default;
  explicit DenseLU(const Eigen::MatrixXd& A) { compute(A); }
  void compute(const Eigen::MatrixXd& A);
  Eigen::VectorXd solve(const Eigen::VectorXd& b) const;
  bool singular() const { return info_ > 0; }

 private:
  Eigen::MatrixXd lu_;
  std::vector<int> pivots_;
  int info_ = 0;
};

}  // namespace halewing::aeroelastic
