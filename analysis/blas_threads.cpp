#include "analysis/linear_solver.hpp"

#include <cstdlib>

#include <dlfcn.h>

namespace mortise {

void let_idle_blas_threads_sleep() {
  if (std::getenv("OPENBLAS_THREAD_TIMEOUT") != nullptr)
    return;
  // OpenBLAS reads its environment when it loads, before main: read again, then stop its
  // threads, which its next call starts anew with the new timeout. Looked up at run time, so
  // that another BLAS needs neither function.
  auto* read_environment = reinterpret_cast<void (*)()>(dlsym(RTLD_DEFAULT, "openblas_read_env"));
  auto* stop_threads = reinterpret_cast<int (*)()>(dlsym(RTLD_DEFAULT, "blas_thread_shutdown_"));
  if (read_environment == nullptr || stop_threads == nullptr ||
      setenv("OPENBLAS_THREAD_TIMEOUT", "16", 1) != 0)
    return;
  read_environment();
  stop_threads();
}

} // namespace mortise
