#include "unitcell/reduced_tangent.hpp"

#include <algorithm>

namespace micpdem::unitcell {

void ReducedTangent::build_pattern(const DofMap& dofs, std::size_t elements) {
  const int nf = dofs.free_count();
  std::vector<Eigen::Triplet<double>> ff, fp;
  for (std::size_t e = 0; e < elements; ++e) {
    const std::vector<int>& element = dofs.element_dofs(e);
    for (int row : element) {
      if (row >= nf) continue;
      for (int col : element) {
        if (col < nf) {
          ff.emplace_back(row, col, 0.0);
        } else {
          fp.emplace_back(row, col - nf, 0.0);
        }
      }
    }
  }
  free_.resize(nf, nf);
  free_.setFromTriplets(ff.begin(), ff.end());
  free_.makeCompressed();
  coupling_.resize(nf, dofs.dof_count() - nf);
  coupling_.setFromTriplets(fp.begin(), fp.end());
  coupling_.makeCompressed();
  slots_.clear();
  for (std::size_t e = 0; e < elements; ++e) {
    const std::vector<int>& element = dofs.element_dofs(e);
    for (int col : element) {
      for (int row : element) {
        if (row >= nf) continue;
        if (col < nf) {
          slots_.push_back(static_cast<std::int64_t>(&free_.coeffRef(row, col) - free_.valuePtr()));
        } else {
          slots_.push_back(-1 - static_cast<std::int64_t>(&coupling_.coeffRef(row, col - nf) -
                                                          coupling_.valuePtr()));
        }
      }
    }
  }
  ready_ = true;
}

void ReducedTangent::assemble(const DofMap& dofs,
                              const std::vector<Eigen::MatrixXd>& element_matrices) {
  if (!ready_) build_pattern(dofs, element_matrices.size());
  const int nf = dofs.free_count();
  double* ff_values = free_.valuePtr();
  double* fp_values = coupling_.valuePtr();
  std::fill(ff_values, ff_values + free_.nonZeros(), 0.0);
  std::fill(fp_values, fp_values + coupling_.nonZeros(), 0.0);
  std::size_t slot = 0;
  for (std::size_t e = 0; e < element_matrices.size(); ++e) {
    const std::vector<int>& element = dofs.element_dofs(e);
    const Eigen::MatrixXd& ke = element_matrices[e];
    const int m = static_cast<int>(element.size());
    for (int j = 0; j < m; ++j) {
      for (int i = 0; i < m; ++i) {
        if (element[i] >= nf) continue;
        const std::int64_t at = slots_[slot++];
        if (at >= 0) {
          ff_values[at] += ke(i, j);
        } else {
          fp_values[-1 - at] += ke(i, j);
        }
      }
    }
  }
}

}  // namespace micpdem::unitcell
