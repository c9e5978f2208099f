#pragma once
// OpenBLAS's thread pool, reached by name (dlsym): halewing links against whichever libblas the
// system's alternatives provide (reference BLAS, OpenBLAS pthreads or OpenMP), and each function
// does nothing when the BLAS in use is not OpenBLAS.
namespace halewing::app {

// OpenBLAS starts its pool while the library loads, before main() blocks the interrupt signals, so
// its threads would take SIGINT/SIGTERM by default (see main.cpp). Shutting the pool down makes
// OpenBLAS start it again on the next threaded call, from a thread with main's signal mask.
void restart_blas_thread_pool();

// Threads for each BLAS call. The sweep runs several solves at once: each gets its share of the
// cores, as its OpenMP assembly does, instead of every solve's factorization asking for all of them.
void set_blas_threads(int threads);

}  // namespace halewing::app
