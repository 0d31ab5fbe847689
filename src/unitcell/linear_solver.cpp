#include "unitcell/linear_solver.hpp"

#include <omp.h>

#include <Eigen/CholmodSupport>
#include <Eigen/UmfPackSupport>
#include <mutex>

namespace micpdem::unitcell {

struct SparseSolver::Impl {
  Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>, Eigen::Lower> cholesky;
  Eigen::CholmodSimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower> ldlt;
  Eigen::UmfPackLU<Eigen::SparseMatrix<double>> lu;
  bool cholesky_analysed = false, ldlt_analysed = false, lu_analysed = false;
  bool unsymmetric = false;
  enum class Used { kCholesky, kLdlt, kLu } used = Used::kCholesky;
};

namespace {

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

// CHOLMOD's analysis orders the matrix with METIS here (it tries AMD, then METIS when AMD's
// factor is costly, as on these 3D meshes, and keeps the better). METIS 5 draws from one
// random-number state for the whole process (GKlib's), seeded at the start of every call: two load
// cases analysed at the same time on two threads interleave their draws and get different
// orderings, hence factors that differ in the last bits (measured: 4 of 6 runs of two cases on two
// threads gave peaks differing from the one-thread run from the 14th digit on; the tangent and
// right-hand side of the first solve were bit-identical, its solution was not). Every ordering
// (CHOLMOD's and UMFPACK's) is therefore computed under one lock; it runs once per load case and
// factorisation kind.
template <typename Call>
void with_ordering_lock(Call&& call) {
  static std::mutex ordering_mutex;
  const std::lock_guard<std::mutex> lock(ordering_mutex);
  call();
}

}  // namespace

SparseSolver::SparseSolver() {
  impl_ = std::make_unique<Impl>();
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

void SparseSolver::set_unsymmetric(bool unsymmetric) {
  impl_->unsymmetric = unsymmetric;
  // UMFPACK's defaults are made for general unsymmetric matrices; this one is structurally
  // symmetric with a strong diagonal and differs from its transpose by 1-3 % (the coupling of
  // kappa_bar). Measured on the gradient model's 60 % shear curve (11 841 unknowns, 206
  // factorisations, the same curve to every printed digit): 103 s of factorisations and solves
  // with the defaults and METIS, 64 s with
  // - METIS instead of AMD (53.6 s against 66.5 s on the 20 % curve),
  // - the symmetric strategy (diagonal pivots preferred, the ordering of A + A^T), no row scaling
  //   (the kappa_bar rows are scaled by E / l already) and
  // - no iterative refinement in the solve (0.01 s instead of 0.06 s a solve; the relative
  //   residual of a solve stays below 1e-12, the Newton tolerance is 1e-9).
  // The orderings run under the ordering lock like CHOLMOD's.
  if (!unsymmetric) return;
  auto& control = impl_->lu.umfpackControl();
  control(UMFPACK_ORDERING) = UMFPACK_ORDERING_METIS;
  control(UMFPACK_STRATEGY) = UMFPACK_STRATEGY_SYMMETRIC;
  control(UMFPACK_SCALE) = UMFPACK_SCALE_NONE;
  control(UMFPACK_IRSTEP) = 0;
}

bool SparseSolver::factorize_here(const Eigen::SparseMatrix<double>& matrix) {
  Impl& s = *impl_;
  if (s.unsymmetric) return factorize_lu(matrix);
  if (!s.cholesky_analysed) {
    with_ordering_lock([&] { s.cholesky.analyzePattern(matrix); });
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
    with_ordering_lock([&] { s.ldlt.analyzePattern(matrix); });
    s.ldlt_analysed = true;
  }
  s.ldlt.factorize(matrix);
  if (s.ldlt.info() == Eigen::Success) {
    s.used = Impl::Used::kLdlt;
    return true;
  }
  return factorize_lu(matrix);
}

bool SparseSolver::factorize_lu(const Eigen::SparseMatrix<double>& matrix) {
  Impl& s = *impl_;
  if (!s.lu_analysed) {
    with_ordering_lock([&] { s.lu.analyzePattern(matrix); });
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
