#include "app/blas_threads.hpp"

#include <dlfcn.h>

namespace halewing::app {

void set_blas_threads(int threads) {
  using SetThreads = void (*)(int);
  if (auto f = reinterpret_cast<SetThreads>(::dlsym(RTLD_DEFAULT, "openblas_set_num_threads"))) f(threads);
}

}  // namespace halewing::app
