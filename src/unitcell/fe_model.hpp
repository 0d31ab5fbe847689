#pragma once
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "unitcell/dof_map.hpp"
#include "unitcell/material.hpp"
#include "unitcell/mesh.hpp"
#include "unitcell/reduced_tangent.hpp"

namespace micpdem::unitcell {

class SparseSolver;  // CHOLMOD, LDL^T or UMFPACK when the tangent is indefinite (linear_solver.cpp)

// Small-strain finite-element model on a tet10 mesh with rigid bodies (kinematic coupling:
// u = U + theta x (x - x_ref) for the coupled nodes, 6 DOF at a reference point) and nodal
// constraints. Every DOF of the reduced system is either prescribed (displacement control) or
// free with zero external force, so mixed control (e.g. normal force held at zero while a shear
// displacement is driven) is a matter of declaring which is which.
class FeModel {
 public:
  // One material per region index of the mesh.
  FeModel(const Mesh& mesh, std::vector<MaterialParameters> region_materials);
  ~FeModel();

  // Couples the nodes to a rigid body with reference point x_ref; its DOFs (Ux, Uy, Uz, theta_x,
  // theta_y, theta_z) start prescribed at zero. Returns the body index. Call before solving.
  int add_rigid_body(const std::vector<int>& nodes, const Vec3& reference_point) {
    return dofs_.add_rigid_body(nodes, reference_point);
  }
  // DOF k of body b: free (force zero) or prescribed at `value` (m or rad).
  void set_rigid_dof_free(int body, int k) { dofs_.set_rigid_dof_free(body, k); }
  void set_rigid_dof_target(int body, int k, double value) {
    dofs_.set_rigid_dof_target(body, k, value);
  }
  // Prescribes one displacement component of a node that is not in a rigid body.
  void set_node_target(int node, int component, double value) {
    dofs_.set_node_target(node, component, value);
  }

  // Newton iterations from the committed state to the current targets; on success the state is
  // committed and true returned; on failure the committed state is kept. stagnation_tangents > 0:
  // gives up once the unbalance has not halved within that many tangents (0: only at
  // max_iterations tangents).
  bool solve(int max_iterations = 25, int stagnation_tangents = 0);
  // Dissipation control gives up when its merit has not halved within this many tangents (and
  // run_load_case passes it to solve with softening).
  static constexpr int kStagnationTangents = 6;
  // Dissipation control (the energy-release path following of Gutierrez 2004 and Verhoosel et
  // al. 2009, with the dissipation summed over the Gauss points): prescribed DOF k of body b
  // becomes the load factor, found together with the displacements so that the plastic work of
  // the increment, sum over points of w sigma : (eps_p - eps_p,committed), equals
  // `dissipation_increment` (J). Dissipation only grows, so this follows a snap-back (the driven
  // displacement then decreases) where displacement control has no solution. The first iterate
  // is the committed state plus `predictor_scale` x the last committed increment. On success the
  // state, the DOF's target and the dissipated energy are committed and true returned; on failure
  // nothing changes. With the held-strength tangent, Newton switches to the consistent one where
  // it stays slow, gives up where its merit stagnates, and starts again with the consistent one
  // where it breaks down (fe_model.cpp).
  bool solve_dissipation_controlled(int body, int k, double dissipation_increment,
                                    double predictor_scale, int max_iterations = 25);
  // The committed state, to take back an accepted increment (e.g. one that changed the force too
  // much to resolve the curve).
  struct Snapshot {
    Eigen::VectorXd q, last_increment;
    std::vector<PointState> points;
    std::vector<std::array<double, 6>> body_target;
    double dissipated_energy = 0, last_step_dissipation = 0, peak_reaction = 0;
  };
  Snapshot snapshot() const;
  void restore(const Snapshot& s);

  // Switches every softening material between the consistent and the held-strength tangent
  // (MaterialParameters::consistent_softening_tangent); the stress update is the same.
  void set_consistent_softening_tangent(bool consistent) {
    for (auto& m : materials_) m.consistent_softening_tangent = consistent;
  }

  // Plastic work dissipated up to the committed state, and in its last increment (J).
  double dissipated_energy() const { return dissipated_energy_; }
  double last_step_dissipation() const { return last_step_dissipation_; }

  // Largest unbalanced force on a free DOF, relative to the largest reaction (default 1e-9).
  void set_tolerance(double relative) { tolerance_ = relative; }

  // Reaction (F, M about the reference point) that holds body b at its current displacement.
  Eigen::Matrix<double, 6, 1> rigid_body_reaction(int body) const;
  Eigen::Matrix<double, 6, 1> rigid_body_displacement(int body) const;
  // Reaction force on prescribed nodal components summed over the given nodes (component c).
  double nodal_reaction_sum(const std::vector<int>& nodes, int component) const;
  Vec3 node_displacement(int node) const;

  int free_dof_count() const { return dofs_.free_count(); }
  int last_iterations() const { return last_iterations_; }
  // Tangents made and factorised so far (Newton iterations reuse them: solve).
  int factorizations() const { return factorizations_; }
  int last_tangents() const { return last_tangents_; }  // in the last solve
  int plastic_points() const;
  double assembly_seconds() const { return assembly_seconds_; }
  double solve_seconds() const {
    return solve_seconds_;
  }  // Gauss points that yielded in the last committed step

 private:
  // Numbers the DOFs (dofs_) and makes what depends on them: Gauss-point geometry, elastic
  // element matrices, crack-band sizes, state vectors, the solver. At the first solve.
  void build();
  void assemble(const Eigen::VectorXd& q, bool with_matrix);
  void assemble_gradient_element(int e, const MaterialParameters& material,
                                 const Matrix6& compliance, const Eigen::VectorXd& qe,
                                 bool with_matrix, bool& assembly_failed);
  bool converged(double unbalance, double reaction) const;
  // The unbalance in units of the tolerance that converged() applies (the Newton merit).
  double unbalance_merit(double unbalance, double reaction) const;
  void commit(const Eigen::VectorXd& q, double reaction);
  // Factorises K_FF of the last full assembly; solves with that factorisation.
  bool factorize_tangent();
  // One Newton solve of solve_dissipation_controlled; `breakdown` is set where it failed on a
  // singular or non-finite step or a failed assembly (not merely slow).
  bool dissipation_newton(int body, int k, double dissipation_increment, double predictor_scale,
                          int max_iterations, bool& breakdown);
  Eigen::VectorXd solve_tangent(const Eigen::VectorXd& rhs);
  // Modified Newton (fe_model.cpp, solve): the tangent is kept while the unbalance falls to at
  // most this fraction in an iteration (measured on the 40 % shear curve with softening: 0.8
  // took 147 tangents and 19 s, 0.5 took 295 and 35 s, 0.97 took 138 and 21 s, a new tangent in
  // every iteration 351 and 34 s); at most this many iterations per tangent on average.
  static constexpr double kRefreshRatio = 0.8;
  static constexpr int kModifiedIterationsPerTangent = 4;
  // Dissipation control also gives up at once when its merit, having fallen below its first value,
  // rises above this multiple of the lowest it reached (it is diverging; fe_model.cpp,
  // docs/unitcell.md Solver).
  static constexpr double kDivergenceRatio = 1000.0;
  double refresh_ratio() const;  // kRefreshRatio, or 0 (a new tangent every iteration)

  const Mesh& mesh_;
  std::vector<MaterialParameters> materials_;
  DofMap dofs_;
  bool built_ = false;
  // Implicit gradient (MaterialParameters::nonlocal_length): one unknown kappa_bar per corner node
  // of the elements whose material has it, interpolated linearly (tet4 inside the tet10), free,
  // numbered after the free displacement and rigid-body DOFs (DofMap). Its equation is scaled by
  // E / l so that its residual is a force-like quantity of the size of the others.
  bool gradient_ = false;
  std::vector<std::vector<Eigen::Matrix<double, 10, 3>>> gradients_;  // per element, Gauss point
  std::vector<std::array<double, 4>> det_j_;
  std::vector<Eigen::MatrixXd> element_k_;      // reduced element matrices (elastic: made once)
  std::vector<Eigen::VectorXd> element_r_;      // reduced element internal forces
  std::vector<PointState> committed_, trial_;
  std::vector<double> element_size_;         // (6 sqrt 2 V)^(1/3), for the crack band
  std::vector<Matrix6> compliance_;          // per region
  std::vector<double> element_dissipation_;  // of the increment, per element
  std::vector<Eigen::VectorXd> element_dissipation_gradient_;
  double step_dissipation_ = 0;           // of the iterate, from the committed state
  Eigen::VectorXd dissipation_gradient_;  // d(step dissipation)/dq, reduced DOFs
  double dissipated_energy_ = 0, last_step_dissipation_ = 0;

  Eigen::VectorXd q_;               // committed reduced displacements
  Eigen::VectorXd last_increment_;  // q_ minus the state committed before it
  Eigen::VectorXd residual_;        // internal force in reduced DOFs at the last assembly
  ReducedTangent tangent_;  // K_FF, K_FP of the last full assembly
  std::unique_ptr<SparseSolver> solver_;
  double force_scale_ = 0;
  int last_iterations_ = 0, factorizations_ = 0, last_tangents_ = 0;
  bool assembly_failed_ = false;
  double tolerance_ = 1e-9;
  double peak_reaction_ = 0;
  double assembly_seconds_ = 0, solve_seconds_ = 0;
};

}  // namespace micpdem::unitcell
