#include "unitcell/dof_map.hpp"

#include <algorithm>
#include <stdexcept>

namespace micpdem::unitcell {

DofMap::DofMap(const Mesh& mesh) : mesh_(mesh) {
  const std::size_t n = mesh.nodes.size();
  node_target_.assign(n, {0, 0, 0});
  node_prescribed_.assign(n, {false, false, false});
  node_body_.assign(n, -1);
}

int DofMap::add_rigid_body(const std::vector<int>& nodes, const Vec3& reference_point) {
  if (numbered_) throw std::logic_error("add_rigid_body after the first solve");
  const int b = static_cast<int>(body_nodes_.size());
  for (int node : nodes) {
    if (node_body_[node] >= 0) throw std::invalid_argument("node coupled to two rigid bodies");
    node_body_[node] = b;
  }
  body_nodes_.push_back(nodes);
  body_reference_.push_back(reference_point);
  body_control_.push_back({1, 1, 1, 1, 1, 1});
  body_target_.push_back({0, 0, 0, 0, 0, 0});
  return b;
}

void DofMap::set_rigid_dof_free(int body, int k) {
  if (numbered_) throw std::logic_error("the control pattern is fixed at the first solve");
  body_control_[body][k] = 0;
}

void DofMap::set_rigid_dof_target(int body, int k, double value) {
  if (!body_control_[body][k]) throw std::logic_error("target on a free rigid-body DOF");
  body_target_[body][k] = value;
}

void DofMap::set_node_target(int node, int component, double value) {
  if (node_body_[node] >= 0) throw std::invalid_argument("node is coupled to a rigid body");
  if (!node_prescribed_[node][component] && numbered_) {
    throw std::logic_error("the control pattern is fixed at the first solve");
  }
  node_prescribed_[node][component] = true;
  node_target_[node][component] = value;
}

void DofMap::number(const std::vector<char>& gradient_element) {
  const int n = static_cast<int>(mesh_.nodes.size());
  node_dof_.assign(n, {-1, -1, -1});
  body_dof_.assign(body_nodes_.size(), {-1, -1, -1, -1, -1, -1});
  // Nodes that carry the gradient field: the corners of its elements.
  node_kappa_dof_.assign(n, -1);
  std::vector<char> has_kappa(n, 0);
  for (std::size_t e = 0; e < mesh_.elements.size(); ++e) {
    if (!gradient_element[e]) continue;
    for (int a = 0; a < 4; ++a) has_kappa[mesh_.elements[e][a]] = 1;
  }
  // Free DOFs first, in node order, then the free rigid-body DOFs and the gradient field; then the
  // prescribed ones.
  int next = 0;
  for (int pass = 0; pass < 2; ++pass) {
    const bool want_prescribed = pass == 1;
    for (int i = 0; i < n; ++i) {
      if (node_body_[i] >= 0) continue;
      for (int c = 0; c < 3; ++c) {
        if (node_prescribed_[i][c] == want_prescribed) node_dof_[i][c] = next++;
      }
    }
    for (std::size_t b = 0; b < body_nodes_.size(); ++b) {
      for (int k = 0; k < 6; ++k) {
        if ((body_control_[b][k] == 1) == want_prescribed) body_dof_[b][k] = next++;
      }
    }
    if (pass == 0) {
      for (int i = 0; i < n; ++i) {
        if (has_kappa[i]) node_kappa_dof_[i] = next++;
      }
      free_count_ = next;
    }
  }
  dof_count_ = next;
  full_dof_map_.assign(3 * n, {});
  for (int i = 0; i < n; ++i) {
    const int b = node_body_[i];
    if (b < 0) {
      for (int c = 0; c < 3; ++c) full_dof_map_[3 * i + c] = {{node_dof_[i][c], 1.0}};
      continue;
    }
    const Vec3 d = mesh_.nodes[i] - body_reference_[b];
    const auto& bd = body_dof_[b];
    // u = U + theta x d
    full_dof_map_[3 * i + 0] = {{bd[0], 1.0}, {bd[4], d.z()}, {bd[5], -d.y()}};
    full_dof_map_[3 * i + 1] = {{bd[1], 1.0}, {bd[5], d.x()}, {bd[3], -d.z()}};
    full_dof_map_[3 * i + 2] = {{bd[2], 1.0}, {bd[3], d.y()}, {bd[4], -d.x()}};
  }
  // Each element's reduced DOFs and its 30 x m map from them to the element's nodal
  // displacements (identity rows for free nodes, U + theta x d for coupled ones): fixed once the
  // DOFs are numbered, so made once.
  const std::size_t ne = mesh_.elements.size();
  element_dofs_.assign(ne, {});
  element_displacement_dofs_.assign(ne, 0);
  element_map_.assign(ne, Eigen::MatrixXd());
  for (std::size_t e = 0; e < ne; ++e) {
    const Tet10& t = mesh_.elements[e];
    std::vector<int>& dofs = element_dofs_[e];
    Eigen::MatrixXd tr = Eigen::MatrixXd::Zero(30, 36);
    for (int a = 0; a < 10; ++a) {
      for (int c = 0; c < 3; ++c) {
        for (const DofEntry& entry : full_dof_map_[3 * t[a] + c]) {
          auto it = std::find(dofs.begin(), dofs.end(), entry.dof);
          const int col = static_cast<int>(it - dofs.begin());
          if (it == dofs.end()) {
            dofs.push_back(entry.dof);
            if (col >= tr.cols()) tr.conservativeResize(30, 2 * tr.cols());
            tr.col(col).setZero();
          }
          tr(3 * a + c, col) += entry.coefficient;
        }
      }
    }
    element_map_[e] = tr.leftCols(static_cast<int>(dofs.size()));
    element_displacement_dofs_[e] = static_cast<int>(dofs.size());
    if (gradient_element[e]) {
      for (int a = 0; a < 4; ++a) dofs.push_back(node_kappa_dof_[t[a]]);
    }
  }
  numbered_ = true;
}

Eigen::VectorXd DofMap::prescribed_targets() const {
  Eigen::VectorXd target(dof_count_ - free_count_);
  for (std::size_t i = 0; i < mesh_.nodes.size(); ++i) {
    for (int c = 0; c < 3; ++c) {
      if (node_prescribed_[i][c]) target[node_dof_[i][c] - free_count_] = node_target_[i][c];
    }
  }
  for (std::size_t b = 0; b < body_nodes_.size(); ++b) {
    for (int k = 0; k < 6; ++k) {
      if (body_control_[b][k]) target[body_dof_[b][k] - free_count_] = body_target_[b][k];
    }
  }
  return target;
}

Vec3 DofMap::node_displacement(int node, const Eigen::VectorXd& q) const {
  Vec3 u = Vec3::Zero();
  for (int c = 0; c < 3; ++c) {
    for (const DofEntry& e : full_dof_map_[3 * node + c]) u[c] += e.coefficient * q[e.dof];
  }
  return u;
}

}  // namespace micpdem::unitcell
