#include "modal/blas_threads.hpp"

#include <dlfcn.h>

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

ScopedBlasThreads::ScopedBlasThreads(int threads) : before_(blas_threads()) {
  if (before_ > 0 && before_ != threads) set_blas_threads(threads);
}

ScopedBlasThreads::~ScopedBlasThreads() {
  if (before_ > 0 && blas_threads() != before_) set_blas_threads(before_);
}

std::string blas_library() {
  void* f = ::dlsym(RTLD_DEFAULT, "dgemm_");
  Dl_info info{};
  if (!f || !::dladdr(f, &info) || !info.dli_fname) return "none";
  return info.dli_fname;
}

}  // namespace halewing::modal
