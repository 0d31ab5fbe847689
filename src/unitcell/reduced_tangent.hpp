#pragma once
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <cstdint>
#include <vector>

#include "unitcell/dof_map.hpp"

namespace micpdem::unitcell {

// The tangent of the reduced system in two blocks, free-free (K_FF, factorised by the solver) and
// free-prescribed (K_FP, which moves the free DOFs with the prescribed ones). Rows of prescribed
// DOFs are not kept: the reactions come from the residual. The sparsity pattern is fixed: built
// once from triplets, after which every assembly adds each element entry into its recorded slot,
// in the same order every time (so the sums do not depend on anything but the element matrices).
class ReducedTangent {
 public:
  // K_FF and K_FP from the reduced element matrices (element_matrices[e] over dofs.element_dofs(e)).
  void assemble(const DofMap& dofs, const std::vector<Eigen::MatrixXd>& element_matrices);
  // Forgets the pattern (the DOFs were renumbered).
  void reset() { ready_ = false; }
  const Eigen::SparseMatrix<double>& free_block() const { return free_; }
  const Eigen::SparseMatrix<double>& coupling_block() const { return coupling_; }

 private:
  void build_pattern(const DofMap& dofs, std::size_t elements);
  bool ready_ = false;
  // Slot of each (element, i, j) entry of a free row: >= 0 in K_FF, < 0 as -(slot + 1) in K_FP.
  std::vector<std::int64_t> slots_;
  Eigen::SparseMatrix<double> free_, coupling_;
};

}  // namespace micpdem::unitcell
