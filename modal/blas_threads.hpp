#pragma once
#include <string>

// OpenBLAS's thread count, reached by name (dlsym): halewing links against whichever libblas the
// system's alternatives provide (reference BLAS, OpenBLAS pthreads or OpenMP), and the function
// does nothing when the BLAS in use is not OpenBLAS.
namespace halewing::modal {

// Threads for each BLAS call. The sweep runs several solves at once: each gets its share of the
// cores, as its OpenMP assembly does, instead of every solve's factorization asking for all of them.
void set_blas_threads(int threads);

// OpenBLAS's thread count now; 0 when the BLAS in use is not OpenBLAS.
int blas_threads();

// Sets the BLAS thread count for the scope and restores the one found when the last scope open at
// the time closes (nothing without OpenBLAS).
// Process-wide: for a serial stretch whose BLAS calls are small. The harmonic-balance continuation
// factorizes its ~466 x 466 systems by dgetrf: OpenBLAS's second thread gains nothing at that size,
// and its spin-waiting between calls took the core from the OpenMP samples that follow (the
// example's diagram 5.2 s against 3.2 s on one BLAS thread, 2 cores).
class ScopedBlasThreads {
 public:
  explicit ScopedBlasThreads(int threads);
  ~ScopedBlasThreads();
  ScopedBlasThreads(const ScopedBlasThreads&) = delete;
  ScopedBlasThreads& operator=(const ScopedBlasThreads&) = delete;
};

// The file of the library whose dgemm_ the process's global symbol lookup finds: the one CHOLMOD's
// and MUMPS's BLAS calls bind to (both look their BLAS symbols up in the global scope). "none" when
// no dgemm_ is loaded. `halewing --version` prints it; a build that put ATLAS's libf77blas ahead of
// libblas.so.3 once ran every factorization on it (see the top-level CMakeLists.txt).
std::string blas_library();

}  // namespace halewing::modal
