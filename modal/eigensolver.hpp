#pragma once
// Lowest eigenpairs of K x = lambda M x for sparse symmetric K (semi-definite) and M (definite on the
// free DOFs), by Spectra's shift-invert Lanczos on a CHOLMOD supernodal Cholesky factorization of
// K - sigma M. A negative shift sigma keeps K - sigma M positive definite also for unconstrained
// (free-free) models, whose rigid-body modes then come out as eigenvalues near zero.
// Both matrices hold only their lower triangle (as fem::assemble produces them).
#include <Eigen/Sparse>
#include <algorithm>
#include <cmath>
#include <memory>

namespace halewing::modal {

enum class Ordering { Metis, Amd, Nesdis, Best };  // Best: CHOLMOD tries AMD, then METIS if AMD fills poorly

// Krylov method on (K - sigma M)^{-1} M.
//  - Block: thick-restart block Lanczos written here (full M-reorthogonalisation, a block of b vectors
//    per step, so every step is one CHOLMOD solve with b right-hand sides: level-3 BLAS on the
//    supernodes, about the memory traffic of one single-vector solve). A random start block of b
//    columns spans up to b directions of every eigenspace, and convergence of mode i is governed by
//    the gap to mode i + b rather than i + 1. The default.
//  - Spectra: Spectra's single-vector implicitly restarted Lanczos, one solve per step (the path
//    before issue #20; kept for comparison and as the reference of the block method's tests).
enum class EigenMethod { Block, Spectra };

// The fill-reducing ordering and symbolic factorization of K - sigma M for one sparsity pattern, kept
// between solves whose matrices differ only in values (a sweep over materials, thicknesses, point
// masses or the shift): cholmod_analyze runs once, cholmod_factorize for every solve. The numeric
// factor is the same as after a fresh analysis (same permutation, same supernodes). Thread-safe; a
// solve with another pattern or ordering analyses anew and replaces the kept one.
class SymbolicReuse {
 public:
  SymbolicReuse();
  ~SymbolicReuse();
  SymbolicReuse(const SymbolicReuse&) = delete;
  SymbolicReuse& operator=(const SymbolicReuse&) = delete;
  long analyses() const;  // cholmod_analyze calls made for solves given this object
  long reuses() const;    // solves that took the kept analysis instead
  struct Impl;
  Impl& impl() const { return *impl_; }

 private:
  std::unique_ptr<Impl> impl_;
};

struct EigenSettings {
  int modes = 10;
  double sigma = -39.47841760435743;  // -(2 pi * 1 Hz)^2
  // Spectra's relative tolerance on the Ritz values nu = 1/(lambda - sigma); lambda is then accurate to
  // about tolerance * (lambda - sigma), so sigma should not be far more negative than the lowest
  // elastic eigenvalue of interest.
  double tolerance = 1e-10;
  int max_iterations = 1000;
  int subspace = 0;          // Lanczos basis size; 0 = automatic (max(2 modes + 1, 20))
  // Inverse-iteration + Rayleigh-Ritz passes after Lanczos; -1 = automatic: 1 after the block method,
  // 2 after Spectra's Lanczos.
  int refinement_steps = -1;
  int dense_below = 150;     // dense solve for tiny systems (Spectra needs modes < n)
  // After Lanczos, a second short Lanczos run on the operator deflated by the modes found looks for
  // an eigenpair at or below the highest requested one that the first run missed (the second member
  // of a degenerate pair: a one-vector Krylov space holds one direction per eigenspace) and adds it.
  bool completeness_check = true;
  Ordering ordering = Ordering::Metis;  // fill-reducing ordering of K - sigma M (docs/performance.md)
  bool profile = false;                 // print the factorization / Lanczos breakdown on stderr
  EigenMethod method = EigenMethod::Block;
  int block_size = 0;                       // Block: vectors per block; 0 = automatic (modes + guards)
  int block_steps = 4;                      // Block: block steps between restarts (basis (steps + 1) blocks)
  std::shared_ptr<SymbolicReuse> symbolic;  // optional: analysis kept between solves (see SymbolicReuse)
  // Start vector of the first Lanczos run (length n), empty for Spectra's pseudo-random one. A warm
  // start from a neighbouring solve, or a test that makes an eigenvector invisible to Lanczos (a start
  // vector with no component along it, on a pencil whose solves keep that component exactly zero).
  // Block: the start block is this vector and random columns that are zero wherever it is zero
  // (so such a test hides the eigenvector from every start column, as from Spectra's one vector).
  Eigen::VectorXd start_vector;
};

struct EigenResult {
  Eigen::VectorXd eigenvalues;  // ascending, rad^2/s^2
  Eigen::MatrixXd vectors;      // columns mass-normalised: x^T M x = 1
  // Relative residual of each pair in the energy norm of A = K - sigma M:
  //   sqrt(r^T A^{-1} r / x^T A x),  r = K x - lambda M x.
  // This is the norm the shift-invert problem is solved in and it is free of the rounding floor of
  // the Euclidean residual, which for thin shells is eps * (membrane / bending stiffness) ~ 1e-6.
  Eigen::VectorXd residuals;
  Eigen::VectorXd euclidean_residuals;  // ||r|| / max(||K x||, |sigma| ||M x||), for reference
  // Round-off level of each eigenvalue: eps |x|^T |K| |x| for the mass-normalised x, the error with
  // which x^T K x is summed. A rigid-body mode's eigenvalue is that cancellation and nothing else,
  // so |lambda| below a few times this level means "zero" in any units and at any mesh size.
  Eigen::VectorXd roundoff_levels;
  double orthogonality_error = 0.0;  // max |X^T M X - I|
  int iterations = 0;
  int operator_applications = 0;  // solves with the factorization (right-hand sides), the check included
  int block_solves = 0;           // calls of the factorization's solve (a block of columns each)
  int modes_recovered = 0;        // eigenpairs the completeness check added (missed by Lanczos)
  double factorization_seconds = 0.0;
  double eigensolve_seconds = 0.0;
};

// A rigid-body (zero) eigenvalue: |lambda| within 10 times its round-off level, or within the Lanczos
// accuracy relative to the shift (1e-6 |sigma|). Scale-free: no unit or mesh size enters. On the
// free-free steel strip the six rigid modes sit at 0.03-0.23 of their level and the first elastic
// mode at 8.7e6 of it; on the clamped wing the first mode is at 6.5e4.
inline bool is_zero_eigenvalue(double lambda, double roundoff_level, double sigma) {
  return std::abs(lambda) < std::max(10 * roundoff_level, 1e-6 * std::abs(sigma));
}

// Throws SolverError when K - sigma M cannot be factorized (singular model: a mechanism with no
// mass, or a DOF with neither stiffness nor mass) or when Lanczos does not converge.
EigenResult solve_lowest_modes(const Eigen::SparseMatrix<double>& K, const Eigen::SparseMatrix<double>& M,
                               const EigenSettings& settings);

// A X for a symmetric A stored as its lower triangle and a block X: A is read once for all columns
// (Eigen's selfadjointView product reads it once per column), in OpenMP threads. What the block
// method, the refinement and the residual checks multiply with.
Eigen::MatrixXd symmetric_lower_product(const Eigen::SparseMatrix<double>& A, const Eigen::MatrixXd& X);

// Resident memory of this process now and its peak so far, in MB (VmRSS and VmHWM of
// /proc/self/status; 0 where it cannot be read): [solver] profile, and the PETSc backend's memory by phase.
struct ResidentMemory {
  double now_mb = 0.0, peak_mb = 0.0;
};
ResidentMemory resident_memory();

// Dense reference solve of the same problem (lower triangles), for tests and tiny systems.
EigenResult solve_dense(const Eigen::SparseMatrix<double>& K, const Eigen::SparseMatrix<double>& M, int modes);

}  // namespace halewing::modal
