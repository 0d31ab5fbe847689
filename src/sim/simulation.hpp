#pragma once
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "bonds/bond_network.hpp"
#include "core/vector_path.hpp"
#include "clumps/clump_store.hpp"
#include "contact/contact_law.hpp"
#include "contact/contact_models.hpp"
#include "contact/contact_slots.hpp"
#include "core/types.hpp"
#include "materials/material.hpp"
#include "neighbor/neighbor_list.hpp"
#include "particles/particle_store.hpp"
#include "walls/wall.hpp"

namespace micpdem {

class StateArchive;

struct SimulationSettings {
  double time_step = 1e-6;           // s
  Vec3 gravity = Vec3(0, 0, -9.81);  // m/s^2
  double local_damping = 0.0;        // Cundall non-viscous coefficient lambda, [0, 1)
  double skin = 0.0;                 // Verlet skin, m (0: 0.1 * mean radius... set by builder)
  int sort_interval = 20;            // neighbour-list builds between spatial re-sorts; 0 never
};

// Summary of the contact network after a step.
struct ContactStatistics {
  std::size_t contact_count = 0;  // sphere-sphere + sphere-wall contacts in touch
  std::size_t wall_contact_count = 0;
  double mean_contact_force = 0;  // N, mean |F_n n + F_s| over contacts
};

// One DEM scene: particles, walls, materials and the stepping loop. No global state: several
// simulations can live in one process. Order of operations in step(): see docs/time-step.md.
class Simulation {
 public:
  Simulation(MaterialTable materials, ParticleStore particles, std::vector<Wall> walls,
             SimulationSettings settings);

  void step();
  void run_steps(std::uint64_t steps) {
    for (std::uint64_t s = 0; s < steps; ++s) step();
  }

  double time() const { return time_; }
  std::uint64_t step_count() const { return step_count_; }
  double time_step() const { return settings_.time_step; }
  // Changes the time step from now on; time stays continuous (it runs on from the current time
  // at the new step). The half-step velocities are kept as they are: leapfrog then takes one
  // step whose velocity update is first-order in the change, harmless when it is made, as it is
  // meant to be, in a state near rest (e.g. when stiff bonds are created in a settled packing).
  void set_time_step(double time_step);
  const SimulationSettings& settings() const { return settings_; }
  const MaterialTable& materials() const { return materials_; }
  ParticleStore& particles() { return particles_; }
  const ParticleStore& particles() const { return particles_; }
  std::vector<Wall>& walls() { return walls_; }
  const std::vector<Wall>& walls() const { return walls_; }
  const NeighborList& neighbors() const { return neighbors_; }
  const ContactSlots& pair_contacts() const { return pair_contacts_; }
  const ContactSlots& wall_contacts() const { return wall_contacts_; }

  // Diagnostics of the state after the last step (half-step velocities for kinetic energy).
  double kinetic_energy() const;
  // Elastic energy stored in the contact springs (normal, shear, rolling, twist).
  double elastic_energy() const;
  // YADE's unbalanced-force ratio: mean |F_contact + m g| over free particles divided by the mean
  // contact force. NaN without contacts.
  double unbalanced_force_ratio() const;
  ContactStatistics contact_statistics() const;
  // Hash of positions, velocities and angular velocities in id order (see summary.json).
  std::string state_hash() const;

  // Bonds every pair that satisfies `rule` and for which `make` returns parameters, and every grain
  // near a wall in rule.walls for which make(id, id) does. Returns the number of new bonds (both
  // kinds). May be called once per simulation (bonds are made, then only break).
  std::size_t create_bonds(const BondCreation& rule, const BondFactory& make);
  const BondNetwork& bond_network() const { return bond_network_; }
  const BondSlots& bonds() const { return bond_network_.bonds(); }
  const WallBondSlots& wall_bonds() const { return bond_network_.wall_bonds(); }
  std::size_t intact_bond_count() const { return bond_network_.intact_count(); }
  const std::vector<CrackRecord>& cracks() const { return bond_network_.cracks(); }
  // Glues existing spheres (ids, at least two, none fixed or already in a clump) into one rigid
  // clump: mass, centre and inertia of the union of the spheres (overlaps counted once, see
  // clumps/mass_properties.hpp), at rest. Contacts and bonds between its members are dropped.
  // Returns the clump's index. Throws std::invalid_argument on bad ids.
  std::size_t add_clump(const std::vector<ParticleId>& members);
  const ClumpStore& clumps() const { return clumps_; }
  // Multiplies every grain's size by `factor` about its own centre (a clump about its centre of
  // mass: member radii and offsets), with mass ~ factor^3 and inertia ~ factor^5; velocities are
  // kept. For packing by radius growth; the neighbour lists account for the growth.
  void scale_sizes(double factor);
  // Sets a clump's velocity and angular velocity (global); its angular momentum follows.
  void set_clump_velocity(std::size_t c, const Vec3& velocity, const Vec3& angular_velocity);

  // Forces applied to given grains (by id) on top of the contact forces, every step until
  // replaced; for boundary tractions such as a confining pressure (lab/membrane.hpp). Applied
  // serially in list order after all contact forces, so the bits do not depend on the threads.
  struct ExternalForce {
    ParticleId id = 0;
    Vec3 force = Vec3::Zero();  // N
  };
  void set_external_forces(std::vector<ExternalForce> forces) {
    external_forces_ = std::move(forces);
  }
  const std::vector<ExternalForce>& external_forces() const { return external_forces_; }

  // Prescribes the velocity and/or the angular velocity of a fixed sphere (by id) as functions of
  // time; an empty path leaves that quantity as it is. Sampled at the middle of each step (the
  // leapfrog's velocity), so a piecewise-linear path moves the sphere by its exact integral.
  // Throws std::invalid_argument for an unknown or free sphere.
  void set_prescribed_motion(ParticleId id, VectorPath velocity, VectorPath angular_velocity);

  // Work done on the grains since the start by moving walls, external forces and kinematically
  // driven (fixed) spheres, J: the energy the grains may gain from outside (health check "energy").
  double boundary_work() const { return boundary_work_; }

  // Reads (restoring) or writes every member that stepping changes, storage order included, so
  // that a restored simulation continues bit for bit (io/checkpoint.cpp, docs/reliability.md).
  void checkpoint(StateArchive& archive);

  // Cementation level of each grain (by id), for output; empty without a cementation model.
  void set_grain_levels(std::vector<double> levels) { grain_level_ = std::move(levels); }
  const std::vector<double>& grain_levels() const { return grain_level_; }
  // The frictional contacts follow Hertz-Mindlin (Material::contact_model) instead of the linear
  // law: their parameters hold that model's constants (make_contact_parameters).
  bool hertz_mindlin() const { return hertz_mindlin_; }
  // The scene's contact model (contact/contact_models.hpp).
  const ContactModelRow& contact_model() const { return *contact_model_; }

 private:
  void rebuild_neighbors();
  void compute_forces();
  void accumulate_forces_serial();
  void accumulate_forces_parallel();
  void plan_thread_ranges(int threads);
  void integrate();
  void advance_walls();
  BondScene bond_scene() {
    return {particles_,      walls_, materials_,  neighbors_, pair_contacts_,
            wall_contacts_, time_,  step_count_, settings_.time_step};
  }
  ContactForce evaluate(ContactSlots& slots, std::size_t e, const ContactKinematics& k);
  // Evaluates pair entry e (row of sphere i); false if the bodies do not touch.
  bool evaluate_pair(std::size_t i, std::size_t e, Vec3& force, Vec3& torque_1, Vec3& torque_2);
  bool evaluate_wall(std::size_t i, std::size_t e, Vec3& force, Vec3& torque, double& normal_force);

  MaterialTable materials_;
  ParticleStore particles_;
  std::vector<Wall> walls_;
  SimulationSettings settings_;
  NeighborList neighbors_;
  ContactSlots pair_contacts_;
  ContactSlots wall_contacts_;
  // Multi-thread path: results of entries that cross thread ranges, and of wall entries.
  struct PairResult {
    Vec3 force, torque_1, torque_2;
  };
  struct WallResult {
    Vec3 force, torque;
    double normal_force;
  };
  std::vector<PairResult> pair_results_;  // cross-range entries only
  std::vector<WallResult> wall_results_;
  std::vector<std::uint32_t> range_start_;  // particle range of each thread (size threads + 1)
  // Per thread, made with the ranges at each neighbour build: the block's cross entries (phase 1)
  // and the stored contributions its rows receive from earlier and later blocks, each in (row,
  // entry) order, so that no step scans the whole block or the incoming lists to find them.
  struct ThreadPlan {
    std::vector<std::uint32_t> cross_row, cross_entry;
    std::vector<std::uint32_t> before_row, before_entry;
    std::vector<std::uint32_t> after_row, after_entry;
  };
  std::vector<ThreadPlan> plans_;
  void build_thread_plan(ThreadPlan& plan, std::uint32_t first, std::uint32_t last);
  std::vector<std::uint32_t> wall_row_;  // row (particle) of each wall entry
  std::vector<double> range_cost_;       // estimated work of rows [0, i), for the split
  std::uint64_t range_build_ = 0;           // neighbour-list build the ranges were made for
  double time_ = 0;
  std::uint64_t step_count_ = 0;
  // time = time_origin_ + (step_count_ - step_origin_) * dt: a product, not a running sum, so it
  // does not drift; the origin moves only when the time step changes.
  double time_origin_ = 0;
  std::uint64_t step_origin_ = 0;
  std::uint64_t builds_since_sort_ = 0;
  BondNetwork bond_network_;
  std::vector<ExternalForce> external_forces_;
  struct PrescribedMotion {
    ParticleId id;
    VectorPath velocity, angular_velocity;
  };
  std::vector<PrescribedMotion> prescribed_motions_;
  void apply_external_forces();
  std::vector<double> grain_level_;
  ClumpStore clumps_;
  double radius_growth_since_build_ = 0;  // m, largest radius increase since the last build
  double boundary_work_ = 0;              // J, see boundary_work()
  std::vector<ParticleId> fixed_ids_;     // fixed spheres (they may be driven), ascending ids
  bool moments_ = false;                  // some material pair has rolling or twisting stiffness
  bool hertz_mindlin_ = false;            // every material takes Hertz-Mindlin contacts
  const ContactModelRow* contact_model_ = nullptr;
};

}  // namespace micpdem
