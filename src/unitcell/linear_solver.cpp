#include "unitcell/linear_solver.hpp"

#include <Eigen/CholmodSupport>
#include <Eigen/UmfPackSupport>
#include <dlfcn.h>
#include <omp.h>

#include <mutex>

namespace micpdem::unitcell {

struct SparseSolver::Impl {
  Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>, Eigen::Lower> cholesky;
  Eigen::UmfPackLU<Eigen::SparseMatrix<double>> lu;
  bool cholesky_analysed = false, lu_analysed = false, use_lu = false;
};

namespace {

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

}  // namespace

SparseSolver::SparseSolver() : impl_(std::make_unique<Impl>()) {
  use_single_threaded_blas();
  // A softening tangent that is not positive definite is expected (UMFPACK takes over): no
  // CHOLMOD warning on stderr for it.
  impl_->cholesky.cholmod().print = 0;
}
SparseSolver::~SparseSolver() = default;

bool SparseSolver::factorize(const Eigen::SparseMatrix<double>& matrix) {
  Impl& s = *impl_;
  if (!s.cholesky_analysed) {
    s.cholesky.analyzePattern(matrix);
    s.cholesky_analysed = true;
  }
  s.cholesky.factorize(matrix);
  if (s.cholesky.info() == Eigen::Success) {
    s.use_lu = false;
    return true;
  }
  if (!s.lu_analysed) {
    s.lu.analyzePattern(matrix);
    s.lu_analysed = true;
  }
  s.lu.factorize(matrix);
  s.use_lu = true;
  return s.lu.info() == Eigen::Success;
}

Eigen::VectorXd SparseSolver::solve(const Eigen::VectorXd& rhs) const {
  return impl_->use_lu ? Eigen::VectorXd(impl_->lu.solve(rhs))
                       : Eigen::VectorXd(impl_->cholesky.solve(rhs));
}

}  // namespace micpdem::unitcell
