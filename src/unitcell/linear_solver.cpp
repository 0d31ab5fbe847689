#include "unitcell/linear_solver.hpp"

#include <dlfcn.h>
#include <malloc.h>
#include <omp.h>

#include <Eigen/CholmodSupport>
#include <Eigen/UmfPackSupport>
#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <mutex>

namespace micpdem::unitcell {

struct SparseSolver::Impl {
  Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>, Eigen::Lower> cholesky;
  Eigen::CholmodSimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower> ldlt;
  Eigen::UmfPackLU<Eigen::SparseMatrix<double>> lu;
  bool cholesky_analysed = false, ldlt_analysed = false, lu_analysed = false;
  enum class Used { kCholesky, kLdlt, kLu } used = Used::kCholesky;
};

namespace {

// OpenBLAS's kernels sum in an order that depends on the alignment of their operands (OpenBLAS
// issue 317). CHOLMOD hands BLAS its own allocations (the factor, the solve's work arrays), and
// glibc's malloc aligns those to 16 bytes at addresses that depend on the thread's arena and the
// allocation history: with two load cases on two threads the results differed in their last bits
// from the one-thread run in about one run in seven (CTest cli_unitcell_reproducible). Every
// SuiteSparse allocation is therefore 64-byte aligned, so the alignment of each operand is a
// fixed offset from it.
constexpr std::size_t kAlignment = 64;
void* aligned_malloc(std::size_t size) {
  if (size > SIZE_MAX - kAlignment) return nullptr;
  const std::size_t rounded =
      (std::max<std::size_t>(size, 1) + kAlignment - 1) / kAlignment * kAlignment;
  return std::aligned_alloc(kAlignment, rounded);
}
void* aligned_calloc(std::size_t count, std::size_t size) {
  if (size != 0 && count > SIZE_MAX / size) return nullptr;
  void* p = aligned_malloc(count * size);
  if (p) std::memset(p, 0, count * size);
  return p;
}
void* aligned_realloc(void* old, std::size_t size) {
  if (!old) return aligned_malloc(size);
  void* p = aligned_malloc(size);
  if (!p) return nullptr;  // the old block stays valid, as realloc's contract says
  std::memcpy(p, old, std::min(size, malloc_usable_size(old)));
  std::free(old);
  return p;
}
void use_aligned_suitesparse_allocations() {
  static std::once_flag once;
  std::call_once(once, [] {
    SuiteSparse_config.malloc_func = aligned_malloc;
    SuiteSparse_config.calloc_func = aligned_calloc;
    SuiteSparse_config.realloc_func = aligned_realloc;
    SuiteSparse_config.free_func = std::free;
  });
}

// CHOLMOD's supernodal factorisation calls the system BLAS. Debian's OpenBLAS (pthreads) runs its
// own threads in every call; they spin-wait (sched_yield) between calls and compete with the
// element loop's OpenMP threads (measured: 438 s of system time in a 12-minute run on 2 cores).
// One BLAS thread is faster here. OpenBLAS is looked up at run time, so another BLAS works
// unchanged.
void use_single_threaded_blas() {
  static std::once_flag once;
  std::call_once(once, [] {
    using SetThreads = void (*)(int);
    if (void* f = dlsym(RTLD_DEFAULT, "openblas_set_num_threads")) {
      // An OpenMP build of OpenBLAS also sets the OpenMP thread count: keep --threads.
      const int threads = omp_get_max_threads();
      reinterpret_cast<SetThreads>(f)(1);
      omp_set_num_threads(threads);
    }
  });
}

// CHOLMOD 3 opens OpenMP regions of a fixed 4 threads (CHOLMOD_OMP_NUM_THREADS, not settable at
// run time) around small loops of every supernode, whatever --threads says: on 2 cores their
// futex wake-ups took 30 % of a softening run (measured: 170 s with, 119 s without, 60 % shear,
// --threads 1). Inside a parallel region (cases run concurrently) nested regions are inactive
// (max-active-levels 1) and get one thread; outside one, a host teams region with a thread limit
// of one does the same.
template <typename Call>
void with_one_openmp_thread(Call&& call) {
  if (omp_in_parallel()) {
    call();
    return;
  }
#pragma omp teams num_teams(1) thread_limit(1)
  call();
}

}  // namespace

SparseSolver::SparseSolver() {
  // Before the first CHOLMOD object exists, so that its arrays are aligned too.
  use_aligned_suitesparse_allocations();
  impl_ = std::make_unique<Impl>();
  use_single_threaded_blas();
  // A softening tangent that is not positive definite is expected (LDL^T takes over): no
  // CHOLMOD warning on stderr for it.
  impl_->cholesky.cholmod().print = 0;
  impl_->ldlt.cholmod().print = 0;
}
SparseSolver::~SparseSolver() = default;

bool SparseSolver::factorize(const Eigen::SparseMatrix<double>& matrix) {
  bool ok = false;
  with_one_openmp_thread([&] { ok = factorize_here(matrix); });
  return ok;
}

bool SparseSolver::factorize_here(const Eigen::SparseMatrix<double>& matrix) {
  Impl& s = *impl_;
  if (!s.cholesky_analysed) {
    s.cholesky.analyzePattern(matrix);
    s.cholesky_analysed = true;
  }
  s.cholesky.factorize(matrix);
  if (s.cholesky.info() == Eigen::Success) {
    s.used = Impl::Used::kCholesky;
    return true;
  }
  // Indefinite (a consistent softening tangent): LDL^T of the same lower triangle without
  // pivoting, measured 1.4 s per Newton iteration against 1.7 s with UMFPACK on the 60 % shear
  // curve; LU only if a pivot vanishes.
  if (!s.ldlt_analysed) {
    s.ldlt.analyzePattern(matrix);
    s.ldlt_analysed = true;
  }
  s.ldlt.factorize(matrix);
  if (s.ldlt.info() == Eigen::Success) {
    s.used = Impl::Used::kLdlt;
    return true;
  }
  if (!s.lu_analysed) {
    s.lu.analyzePattern(matrix);
    s.lu_analysed = true;
  }
  s.lu.factorize(matrix);
  s.used = Impl::Used::kLu;
  return s.lu.info() == Eigen::Success;
}

Eigen::VectorXd SparseSolver::solve(const Eigen::VectorXd& rhs) const {
  Eigen::VectorXd x;
  with_one_openmp_thread([&] { x = solve_here(rhs); });
  return x;
}

Eigen::VectorXd SparseSolver::solve_here(const Eigen::VectorXd& rhs) const {
  switch (impl_->used) {
    case Impl::Used::kLdlt:
      return impl_->ldlt.solve(rhs);
    case Impl::Used::kLu:
      return impl_->lu.solve(rhs);
    case Impl::Used::kCholesky:
      break;
  }
  return impl_->cholesky.solve(rhs);
}

}  // namespace micpdem::unitcell
