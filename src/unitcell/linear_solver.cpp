#include "unitcell/linear_solver.hpp"

#include <Eigen/CholmodSupport>
#include <Eigen/UmfPackSupport>

namespace micpdem::unitcell {

struct SparseSolver::Impl {
  Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>, Eigen::Lower> cholesky;
  Eigen::UmfPackLU<Eigen::SparseMatrix<double>> lu;
  bool cholesky_analysed = false, lu_analysed = false, use_lu = false;
};

SparseSolver::SparseSolver() : impl_(std::make_unique<Impl>()) {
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
