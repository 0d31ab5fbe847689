#pragma once
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <memory>

namespace micpdem::unitcell {

// Sparse direct solver: CHOLMOD supernodal Cholesky (SuiteSparse, with the system BLAS) while the
// matrix is positive definite; CHOLMOD simplicial LDL^T once a softening tangent makes it
// indefinite, UMFPACK LU if that meets a zero pivot. The symbolic analysis is done once per
// sparsity pattern. The caller sets the process up (app/process_settings.hpp: one BLAS thread,
// glibc keeping freed memory); the results do not depend on it, the speed does.
class SparseSolver {
 public:
  SparseSolver();
  ~SparseSolver();
  // A matrix that is not symmetric (the gradient model's coupled tangent): UMFPACK LU of the whole
  // matrix only (the others read the lower triangle).
  void set_unsymmetric(bool unsymmetric);
  // Factorises; returns false if neither factorisation succeeded.
  bool factorize(const Eigen::SparseMatrix<double>& matrix);
  Eigen::VectorXd solve(const Eigen::VectorXd& rhs) const;

 private:
  bool factorize_here(const Eigen::SparseMatrix<double>& matrix);
  bool factorize_lu(const Eigen::SparseMatrix<double>& matrix);
  Eigen::VectorXd solve_here(const Eigen::VectorXd& rhs) const;
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace micpdem::unitcell
