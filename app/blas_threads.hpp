#pragma once
// OpenBLAS's thread count, reached by name (dlsym): halewing links against whichever libblas the
// system's alternatives provide (reference BLAS, OpenBLAS pthreads or OpenMP), and the function
// does nothing when the BLAS in use is not OpenBLAS.
namespace halewing::app {

// Threads for each BLAS call. The sweep runs several solves at once: each gets its share of the
// cores, as its OpenMP assembly does, instead of every solve's factorization asking for all of them.
void set_blas_threads(int threads);

}  // namespace halewing::app
