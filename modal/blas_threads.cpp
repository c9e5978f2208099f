#include "modal/blas_threads.hpp"

#include <dlfcn.h>

#include <mutex>

namespace halewing::modal {

void set_blas_threads(int threads) {
  using SetThreads = void (*)(int);
  if (auto f = reinterpret_cast<SetThreads>(::dlsym(RTLD_DEFAULT, "openblas_set_num_threads"))) f(threads);
}

int blas_threads() {
  using GetThreads = int (*)();
  if (auto f = reinterpret_cast<GetThreads>(::dlsym(RTLD_DEFAULT, "openblas_get_num_threads"))) return f();
  return 0;
}

// Scopes alive at once (nested, or in the sweep's concurrent solves) share one saved count: the
// first to open saves it, the last to close restores it. Each scope saving and restoring on its own
// could interleave (A saves 8 and sets 1, B saves 1, A restores 8, B restores 1) and leave the rest
// of a sweep on one BLAS thread.
namespace {
std::mutex scope_mutex;
int open_scopes = 0;
int saved_threads = 0;
}  // namespace

ScopedBlasThreads::ScopedBlasThreads(int threads) {
  const std::lock_guard<std::mutex> lock(scope_mutex);
  if (open_scopes++ == 0) saved_threads = blas_threads();
  if (saved_threads > 0 && blas_threads() != threads) set_blas_threads(threads);
}

ScopedBlasThreads::~ScopedBlasThreads() {
  const std::lock_guard<std::mutex> lock(scope_mutex);
  if (--open_scopes == 0 && saved_threads > 0 && blas_threads() != saved_threads) set_blas_threads(saved_threads);
}

std::string blas_library() {
  void* f = ::dlsym(RTLD_DEFAULT, "dgemm_");
  Dl_info info{};
  if (!f || !::dladdr(f, &info) || !info.dli_fname) return "none";
  return info.dli_fname;
}

}  // namespace halewing::modal
