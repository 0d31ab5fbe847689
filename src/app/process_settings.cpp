#include "app/process_settings.hpp"

#include <dlfcn.h>
#include <omp.h>

#include <unistd.h>

#include <cstdlib>
#include <limits>
#ifdef __GLIBC__
#include <malloc.h>
#endif

namespace micpdem {

namespace {

// Debian's OpenBLAS (pthreads) runs its own threads in every call; they spin-wait between calls
// and compete with the load cases' OpenMP threads. OpenBLAS is looked up at run time, so another
// BLAS works unchanged.
void use_single_threaded_blas() {
  using SetThreads = void (*)(int);
  if (void* f = dlsym(RTLD_DEFAULT, "openblas_set_num_threads")) {
    // An OpenMP build of OpenBLAS also sets the OpenMP thread count: keep ours.
    const int threads = omp_get_max_threads();
    reinterpret_cast<SetThreads>(f)(1);
    omp_set_num_threads(threads);
  }
}

// Every LU factorisation allocates its factor afresh (tens to hundreds of MB); glibc serves such
// blocks by mmap and trims its arenas, so the kernel zero-fills every page of every factor again.
// One arena, no mmap, no trimming: freed memory stays in the heap and is reused. Not for CHOLMOD
// alone, which reuses its factor (it was slower there).
void keep_freed_memory() {
#ifdef __GLIBC__
  mallopt(M_ARENA_MAX, 1);
  mallopt(M_MMAP_MAX, 0);
  mallopt(M_TRIM_THRESHOLD, std::numeric_limits<int>::max());
#endif
}

}  // namespace

void prepare_process_for_unit_cell(int threads, bool implicit_gradient) {
  omp_set_num_threads(threads);
  omp_set_max_active_levels(1);
  use_single_threaded_blas();
  if (implicit_gradient) keep_freed_memory();
}

// libgomp spins this many times (a pause instruction each) at a barrier before it sleeps.
constexpr const char* kOpenMpSpinCount = "1000";

void use_short_openmp_spin(char** argv) {
  if (std::getenv("OMP_WAIT_POLICY") != nullptr || std::getenv("GOMP_SPINCOUNT") != nullptr) return;
  // kOpenMpSpinCount spins of a pause instruction: some tens of microseconds, then the waiting
  // thread sleeps (libgomp's default spins 300 times longer). docs/performance.md, "Busy machines".
  if (setenv("GOMP_SPINCOUNT", kOpenMpSpinCount, 1) != 0) return;
  execv("/proc/self/exe", argv);
  // Could not re-execute (no /proc): go on as started, without the variable in the environment
  // of the children either, so that they try the same.
  unsetenv("GOMP_SPINCOUNT");
}

}  // namespace micpdem
