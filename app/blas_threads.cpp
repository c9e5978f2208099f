#include "app/blas_threads.hpp"

#include <dlfcn.h>

namespace halewing::app {

void restart_blas_thread_pool() {
  using Shutdown = int (*)();
  if (auto f = reinterpret_cast<Shutdown>(::dlsym(RTLD_DEFAULT, "blas_thread_shutdown_"))) f();
}

void set_blas_threads(int threads) {
  using SetThreads = void (*)(int);
  if (auto f = reinterpret_cast<SetThreads>(::dlsym(RTLD_DEFAULT, "openblas_set_num_threads"))) f(threads);
}

}  // namespace halewing::app
