#pragma once
#include <Eigen/Core>
#include <array>
#include <vector>

#include "unitcell/mesh.hpp"

namespace micpdem::unitcell {

// One reduced DOF's share in a nodal displacement component.
struct DofEntry {
  int dof;
  double coefficient;
};

// The reduced degrees of freedom of an FE model on a tet10 mesh: rigid bodies coupled to node sets
// (kinematic coupling u = U + theta x (x - x_ref), 6 DOFs at a reference point), prescribed nodal
// components, the numbering (free DOFs first: nodes, rigid bodies, then the gradient unknowns;
// then the prescribed ones), and each element's map from its reduced DOFs to its 30 nodal
// displacements. The control pattern (which DOF is free) is fixed by number(); targets may change
// afterwards.
class DofMap {
 public:
  explicit DofMap(const Mesh& mesh);

  // Couples the nodes to a rigid body; its 6 DOFs start prescribed at zero. Returns its index.
  int add_rigid_body(const std::vector<int>& nodes, const Vec3& reference_point);
  void set_rigid_dof_free(int body, int k);
  void set_rigid_dof_target(int body, int k, double value);
  bool rigid_dof_prescribed(int body, int k) const { return body_control_[body][k] == 1; }
  // Prescribes one displacement component of a node that is not in a rigid body.
  void set_node_target(int node, int component, double value);

  // Numbers the DOFs and makes the element maps. `gradient_element[e]`: element e carries the
  // implicit gradient field (one unknown per corner node, after its displacement DOFs).
  void number(const std::vector<char>& gradient_element);
  bool numbered() const { return numbered_; }

  int free_count() const { return free_count_; }
  int dof_count() const { return dof_count_; }
  int node_dof(int node, int component) const { return node_dof_[node][component]; }
  int body_dof(int body, int k) const { return body_dof_[body][k]; }
  // Reduced DOFs of element e: its displacement DOFs, then (a gradient element) its four corners'
  // gradient unknowns; the map from the displacement DOFs to the nodal displacements (30 x m).
  const std::vector<int>& element_dofs(std::size_t e) const { return element_dofs_[e]; }
  int element_displacement_dofs(std::size_t e) const { return element_displacement_dofs_[e]; }
  const Eigen::MatrixXd& element_map(std::size_t e) const { return element_map_[e]; }

  // The prescribed DOFs' targets, in their order after the free ones.
  Eigen::VectorXd prescribed_targets() const;
  Vec3 node_displacement(int node, const Eigen::VectorXd& q) const;
  // The rigid bodies' targets, for a snapshot of the model's state.
  const std::vector<std::array<double, 6>>& body_targets() const { return body_target_; }
  void set_body_targets(const std::vector<std::array<double, 6>>& targets) {
    body_target_ = targets;
  }

 private:
  const Mesh& mesh_;
  std::vector<std::vector<int>> body_nodes_;
  std::vector<Vec3> body_reference_;
  std::vector<std::array<int, 6>> body_control_;  // 1 prescribed, 0 free
  std::vector<std::array<double, 6>> body_target_;
  std::vector<std::array<double, 3>> node_target_;
  std::vector<std::array<bool, 3>> node_prescribed_;
  std::vector<int> node_body_;  // -1: not coupled

  bool numbered_ = false;
  int free_count_ = 0, dof_count_ = 0;
  std::vector<std::array<int, 3>> node_dof_;  // -1 for coupled nodes
  std::vector<std::array<int, 6>> body_dof_;
  std::vector<int> node_kappa_dof_;                   // -1: none
  std::vector<std::vector<DofEntry>> full_dof_map_;  // (node, component) -> reduced DOFs
  std::vector<std::vector<int>> element_dofs_;
  std::vector<int> element_displacement_dofs_;
  std::vector<Eigen::MatrixXd> element_map_;
};

}  // namespace micpdem::unitcell
