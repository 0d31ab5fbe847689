#include "sim/simulation.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>
#include <stdexcept>

#include "clumps/mass_properties.hpp"
#include "contact/geometry.hpp"
#include "core/state_hash.hpp"
#include "integrate/leapfrog.hpp"

namespace micpdem {

Simulation::Simulation(MaterialTable materials, ParticleStore particles, std::vector<Wall> walls,
                       SimulationSettings settings)
    : materials_(std::move(materials)),
      particles_(std::move(particles)),
      walls_(std::move(walls)),
      settings_(settings) {
  if (settings_.skin <= 0.0) {
    double mean_radius = 0;
    for (double r : particles_.radius) mean_radius += r;
    mean_radius = particles_.size() ? mean_radius / static_cast<double>(particles_.size()) : 1e-3;
    settings_.skin = 0.3 * mean_radius;
  }
  for (const Material& m : materials_.materials()) {
    if (m.rolling_stiffness_coefficient > 0 || m.twist_stiffness_coefficient > 0) moments_ = true;
  }
  // One contact model per scene (the scenario loader checks it): Hertz-Mindlin when the materials
  // say so; moments and bonds are not combined with it.
  contact_model_ = &scene_contact_model(materials_);
  hertz_mindlin_ = contact_model_->model == Material::ContactModel::kHertzMindlin;
  if (moments_ && !contact_model_->moments) {
    throw std::invalid_argument(fmt::format(
        "Simulation: {} contacts carry no rolling or twisting moment", contact_model_->name));
  }
  for (std::size_t i = 0; i < particles_.size(); ++i) {
    if (particles_.fixed[i]) fixed_ids_.push_back(particles_.id[i]);
  }
  std::sort(fixed_ids_.begin(), fixed_ids_.end());
}

namespace {

// Merges the history of entries that survive a rebuild. Old and new rows of one sphere are both
// sorted by key (partner id, or wall index), so one linear pass finds every match.
template <typename OldKey, typename NewKey>
void carry_row(const ContactSlots& old_slots, std::uint32_t old_begin, std::uint32_t old_end,
               OldKey old_key, ContactSlots& new_slots, std::uint32_t new_begin,
               std::uint32_t new_end, NewKey new_key) {
  std::uint32_t o = old_begin;
  for (std::uint32_t e = new_begin; e < new_end; ++e) {
    new_slots.active[e] = 0;
    const auto key = new_key(e);
    while (o < old_end && old_key(o) < key) ++o;
    if (o < old_end && old_key(o) == key && old_slots.active[o]) {
      new_slots.active[e] = 1;
      new_slots.history[e] = old_slots.history[o];
      new_slots.parameters[e] = old_slots.parameters[o];
      if (new_slots.has_moments()) {
        new_slots.moment_history[e] = old_slots.moment_history[o];
        new_slots.moment_parameters[e] = old_slots.moment_parameters[o];
      }
    }
  }
}

}  // namespace

void Simulation::rebuild_neighbors() {
  const bool first = neighbors_.build_count() == 0;
  // Keep what the contacts need from the old lists; the rest is rebuilt.
  std::vector<std::uint32_t> old_pair_start = std::move(neighbors_.pair_start);
  std::vector<ParticleId> old_partner_id = std::move(neighbors_.pair_partner_id);
  std::vector<std::uint32_t> old_wall_start = std::move(neighbors_.wall_start);
  std::vector<std::uint16_t> old_wall_index = std::move(neighbors_.wall_index);
  std::vector<std::uint32_t> old_row_of_id = std::move(neighbors_.row_of_id);
  ContactSlots old_pairs = std::move(pair_contacts_);
  ContactSlots old_walls = std::move(wall_contacts_);

  if (settings_.sort_interval > 0 &&
      (first || ++builds_since_sort_ >= static_cast<std::uint64_t>(settings_.sort_interval))) {
    double max_radius = 0;
    for (double r : particles_.radius) max_radius = std::max(max_radius, r);
    particles_.permute(NeighborList::spatial_order(particles_, 2.0 * max_radius + settings_.skin));
    builds_since_sort_ = 0;
  }
  neighbors_.build(particles_, walls_, settings_.skin);
  radius_growth_since_build_ = 0;

  const std::size_t n = particles_.size();
  pair_contacts_.prepare(neighbors_.pair_count(), moments_);
  wall_contacts_.prepare(neighbors_.wall_entry_count(), moments_);
  if (first) {
    bond_network_.link(bond_scene());
    return;
  }

#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t old_row = old_row_of_id[particles_.id[i]];
    carry_row(
        old_pairs, old_pair_start[old_row], old_pair_start[old_row + 1],
        [&](std::uint32_t o) { return old_partner_id[o]; }, pair_contacts_,
        neighbors_.pair_start[i], neighbors_.pair_start[i + 1],
        [&](std::uint32_t e) { return neighbors_.pair_partner_id[e]; });
    carry_row(
        old_walls, old_wall_start[old_row], old_wall_start[old_row + 1],
        [&](std::uint32_t o) { return old_wall_index[o]; }, wall_contacts_,
        neighbors_.wall_start[i], neighbors_.wall_start[i + 1],
        [&](std::uint32_t e) { return neighbors_.wall_index[e]; });
  }
  bond_network_.link(bond_scene());
}

[[gnu::always_inline]] inline ContactForce Simulation::evaluate(ContactSlots& slots, std::size_t e,
                                                                const ContactKinematics& k) {
  if (slots.has_moments()) {
    return evaluate_contact(slots.parameters[e], &slots.moment_parameters[e], k, slots.history[e],
                            &slots.moment_history[e], settings_.time_step);
  }
  if (hertz_mindlin_) {
    return evaluate_hertz_mindlin_contact(slots.parameters[e], k, slots.history[e],
                                          settings_.time_step);
  }
  return evaluate_contact(slots.parameters[e], nullptr, k, slots.history[e], nullptr,
                          settings_.time_step);
}

[[gnu::always_inline]] inline bool Simulation::evaluate_pair(std::size_t i, std::size_t e,
                                                             Vec3& force, Vec3& torque_1,
                                                             Vec3& torque_2) {
  const std::uint32_t j = neighbors_.pair_partner[e];
  const ParticleStore& p = particles_;
  const Vec3 d = p.position[j] - p.position[i];
  const double r1 = p.radius[i], r2 = p.radius[j];
  const double sum = r1 + r2;
  const double distance_sq = d.squaredNorm();
  if (distance_sq >= sum * sum) {
    pair_contacts_.active[e] = 0;
    return false;
  }
  // Coincident centres (a duplicated input line) have no normal; push them apart along z rather
  // than produce NaN.
  const double distance = std::max(std::sqrt(distance_sq), 1e-12 * sum);
  ContactSlots& slots = pair_contacts_;
  if (!slots.active[e]) {
    // Contact creation: parameters from the two materials and radii (YADE Ip2 semantics).
    start_contact(slots, e, sphere_pair_contact_parameters(materials_, particles_, i, j));
  }
  const ContactKinematics k = sphere_sphere_kinematics(particles_, i, j, d, distance);
  const ContactForce f = evaluate(slots, e, k);
  // Torques about the centres, with lever arms to the middle of the overlap (r - u_n/2).
  const Vec3 n_cross_f = k.normal.cross(f.force);
  force = f.force;
  torque_1 = -(r1 - 0.5 * k.penetration) * n_cross_f - f.moment;
  torque_2 = -(r2 - 0.5 * k.penetration) * n_cross_f + f.moment;
  return true;
}

bool Simulation::evaluate_wall(std::size_t i, std::size_t e, Vec3& force, Vec3& torque,
                               double& normal_force) {
  const Wall& wall = walls_[neighbors_.wall_index[e]];
  const ParticleStore& p = particles_;
  const double r = p.radius[i];
  Vec3 normal;
  double distance;
  if (bond_network_.wall_entry_bonded(e) || !wall.active ||
      !wall.closest(p.position[i], r, normal, distance)) {
    wall_contacts_.active[e] = 0;
    return false;
  }
  ContactSlots& slots = wall_contacts_;
  if (!slots.active[e]) {
    // The wall takes the sphere's radius in the stiffness formulas (YADE Ig2_Wall_Sphere) and
    // an infinite mass.
    start_contact(slots, e, sphere_wall_contact_parameters(materials_, particles_, i, wall));
  }
  const ContactKinematics k = sphere_wall_kinematics(particles_, i, wall, normal, distance, time_);
  const ContactForce f = evaluate(slots, e, k);
  force = f.force;
  torque = -(r - 0.5 * k.penetration) * normal.cross(f.force) + f.moment;
  normal_force = slots.history[e].normal_force;
  return true;
}

void Simulation::compute_forces() {
  for (Wall& w : walls_) {
    w.force.setZero();
    w.torque.setZero();
    w.radial_force = 0;
  }
  if (omp_get_max_threads() == 1) {
    accumulate_forces_serial();
  } else {
    accumulate_forces_parallel();
  }
  bond_network_.finish_step(bond_scene());
  apply_external_forces();
}

// Serial path: accumulate directly. For every particle the contributions arrive in increasing
// entry order, pairs before walls: exactly the order of the parallel gather, so both paths give
// the same bits.
void Simulation::accumulate_forces_serial() {
  ParticleStore& p = particles_;
  const std::size_t n = p.size();
  const NeighborList& nl = neighbors_;
  const bool bonded = bond_network_.has_pair_bonds();
  for (std::size_t i = 0; i < n; ++i) {
    p.force[i].setZero();
    p.torque[i].setZero();
  }
  for (std::size_t i = 0; i < n; ++i) {
    for (std::uint32_t e = nl.pair_start[i]; e < nl.pair_start[i + 1]; ++e) {
      if (bonded && bond_network_.pair_entry_bonded(e)) continue;
      Vec3 f, t1, t2;
      if (!evaluate_pair(i, e, f, t1, t2)) continue;
      const std::uint32_t j = nl.pair_partner[e];
      p.force[i] += -f;
      p.torque[i] += t1;
      p.force[j] += f;
      p.torque[j] += t2;
    }
  }
  if (bonded) bond_network_.evaluate_and_apply_serial(p, settings_.time_step);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::uint32_t e = nl.wall_start[i]; e < nl.wall_start[i + 1]; ++e) {
      Vec3 f, t;
      double fn;
      if (!evaluate_wall(i, e, f, t, fn)) continue;
      p.force[i] += f;
      p.torque[i] += t;
      Wall& w = walls_[nl.wall_index[e]];
      w.force += -f;
      w.torque += -((p.position[i] - w.origin).cross(f) + t);
      w.radial_force += fn;
    }
  }
}

// Balances the threads' row ranges by work, estimated from the contacts carried over by the
// neighbour build.
void Simulation::plan_thread_ranges(int threads) {
  const std::size_t n = particles_.size();
  const NeighborList& nl = neighbors_;
  // A contact in touch costs about eight times a Verlet entry that only tests the distance
  // (instruction counts of the settle benchmark, docs/performance.md), walls alike, plus a
  // little per particle. The split only moves work between threads: the bits stay the same.
  constexpr double kEntry = 1.0, kContact = 7.0, kRow = 0.5;
  range_cost_.resize(n + 1);
  range_cost_[0] = 0;
  for (std::size_t i = 0; i < n; ++i) {
    double c = kRow;
    for (std::uint32_t e = nl.pair_start[i]; e < nl.pair_start[i + 1]; ++e) {
      c += kEntry + kContact * pair_contacts_.active[e];
    }
    for (std::uint32_t e = nl.wall_start[i]; e < nl.wall_start[i + 1]; ++e) {
      c += kEntry + kContact * wall_contacts_.active[e];
    }
    range_cost_[i + 1] = range_cost_[i] + c;
  }
  range_start_.assign(static_cast<std::size_t>(threads) + 1, static_cast<std::uint32_t>(n));
  range_start_[0] = 0;
  std::size_t i = 0;
  for (int t = 1; t < threads; ++t) {
    const double target = range_cost_[n] * t / threads;
    while (i < n && range_cost_[i] < target) ++i;
    range_start_[t] = static_cast<std::uint32_t>(i);
  }
  range_build_ = neighbors_.build_count();
  plans_.resize(static_cast<std::size_t>(threads));
  wall_row_.resize(nl.wall_entry_count());
}

// The cross entries of the rows [first, last), and the stored contributions they receive from
// earlier and later blocks (each list in (row, entry) order); fixed until the next neighbour build.
void Simulation::build_thread_plan(ThreadPlan& plan, std::uint32_t first, std::uint32_t last) {
  const NeighborList& nl = neighbors_;
  const std::uint32_t block_first = nl.pair_start[first], block_last = nl.pair_start[last];
  auto internal = [&](std::uint32_t j) { return j >= first && j < last; };
  for (auto* v : {&plan.cross_row, &plan.cross_entry, &plan.before_row, &plan.before_entry,
                  &plan.after_row, &plan.after_entry})
    v->clear();
  for (std::uint32_t i = first; i < last; ++i) {
    for (std::uint32_t e = nl.pair_start[i]; e < nl.pair_start[i + 1]; ++e) {
      if (internal(nl.pair_partner[e])) continue;
      plan.cross_row.push_back(i);
      plan.cross_entry.push_back(e);
    }
    for (std::uint32_t k = nl.incoming_start[i]; k < nl.incoming_start[i + 1]; ++k) {
      const std::uint32_t e = nl.incoming_pair[k];
      if (e < block_first) {
        plan.before_row.push_back(i);
        plan.before_entry.push_back(e);
      } else if (e >= block_last) {
        plan.after_row.push_back(i);
        plan.after_entry.push_back(e);
      }
    }
    for (std::uint32_t e = nl.wall_start[i]; e < nl.wall_start[i + 1]; ++e) wall_row_[e] = i;
  }
}

void Simulation::accumulate_forces_parallel() {
  ParticleStore& p = particles_;
  const NeighborList& nl = neighbors_;
  const bool bonded = bond_network_.has_pair_bonds();
  // Parallel path. Each thread owns a contiguous range of rows (particles) and so a contiguous
  // block of pair entries. An entry whose two spheres are both in the thread's range ("internal")
  // is evaluated and accumulated directly, as in the serial path. An entry whose partner is in
  // another range ("cross") is evaluated first and stored. Each particle then receives, in this
  // order: stored cross contributions from earlier blocks, the contributions of its own block in
  // entry order, stored cross contributions from later blocks, its walls. That is increasing
  // entry order, the serial path's order, so the bits do not depend on the thread count.
  pair_results_.resize(nl.pair_count());
  wall_results_.resize(nl.wall_entry_count());
  const int threads = omp_get_max_threads();
  const bool replan = range_start_.size() != static_cast<std::size_t>(threads) + 1 ||
                      range_build_ != neighbors_.build_count();
  if (replan) plan_thread_ranges(threads);
#pragma omp parallel num_threads(threads)
  {
    const int t = omp_get_thread_num();
    const std::uint32_t first = range_start_[t], last = range_start_[t + 1];
    auto internal = [&](std::uint32_t j) { return j >= first && j < last; };
    ThreadPlan& plan = plans_[static_cast<std::size_t>(t)];
    if (replan) build_thread_plan(plan, first, last);
    // Phase 1: cross entries of this block, and all bonds (gathered below in bond order).
    for (std::size_t k = 0; k < plan.cross_entry.size(); ++k) {
      const std::uint32_t e = plan.cross_entry[k];
      if (bonded && bond_network_.pair_entry_bonded(e)) continue;
      PairResult& r = pair_results_[e];
      evaluate_pair(plan.cross_row[k], e, r.force, r.torque_1, r.torque_2);
    }
    bond_network_.evaluate_in_team(p, settings_.time_step);
#pragma omp barrier
    // Phase 2a: contributions from earlier blocks (a prefix of each incoming list).
    for (std::uint32_t i = first; i < last; ++i) {
      p.force[i] = Vec3::Zero();
      p.torque[i] = Vec3::Zero();
    }
    for (std::size_t k = 0; k < plan.before_entry.size(); ++k) {
      const std::uint32_t e = plan.before_entry[k];
      if (!pair_contacts_.active[e]) continue;
      const std::uint32_t i = plan.before_row[k];
      p.force[i] += pair_results_[e].force;
      p.torque[i] += pair_results_[e].torque_2;
    }
    // Phase 2b: this block in entry order.
    for (std::uint32_t i = first; i < last; ++i) {
      for (std::uint32_t e = nl.pair_start[i]; e < nl.pair_start[i + 1]; ++e) {
        const std::uint32_t j = nl.pair_partner[e];
        if (bonded && bond_network_.pair_entry_bonded(e)) continue;
        if (internal(j)) {
          Vec3 f, t1, t2;
          if (!evaluate_pair(i, e, f, t1, t2)) continue;
          p.force[i] += -f;
          p.torque[i] += t1;
          p.force[j] += f;
          p.torque[j] += t2;
        } else {
          if (!pair_contacts_.active[e]) continue;
          p.force[i] += -pair_results_[e].force;
          p.torque[i] += pair_results_[e].torque_1;
        }
      }
    }
    // Phase 2c: contributions from later blocks (a suffix of each incoming list), then bonds
    // and walls.
    std::size_t after = 0;
    const std::size_t after_end = plan.after_entry.size();
    for (std::uint32_t i = first; i < last; ++i) {
      for (; after < after_end && plan.after_row[after] == i; ++after) {
        const std::uint32_t e = plan.after_entry[after];
        if (!pair_contacts_.active[e]) continue;
        p.force[i] += pair_results_[e].force;
        p.torque[i] += pair_results_[e].torque_2;
      }
      if (bonded) bond_network_.gather_into(i, p.force[i], p.torque[i]);
      for (std::uint32_t e = nl.wall_start[i]; e < nl.wall_start[i + 1]; ++e) {
        WallResult& r = wall_results_[e];
        if (!evaluate_wall(i, e, r.force, r.torque, r.normal_force)) continue;
        p.force[i] += r.force;
        p.torque[i] += r.torque;
      }
    }
  }
  // Wall totals in entry order (rows ascending, each row's walls ascending), as the serial path.
  for (std::uint32_t e = 0; e < nl.wall_entry_count(); ++e) {
    if (!wall_contacts_.active[e]) continue;
    Wall& w = walls_[nl.wall_index[e]];
    const WallResult& r = wall_results_[e];
    w.force += -r.force;
    w.torque += -((p.position[wall_row_[e]] - w.origin).cross(r.force) + r.torque);
    w.radial_force += r.normal_force;
  }
}

void Simulation::apply_external_forces() {
  for (const ExternalForce& e : external_forces_) {
    particles_.force[particles_.index_of(e.id)] += e.force;
  }
}

void Simulation::set_prescribed_motion(ParticleId id, VectorPath velocity,
                                       VectorPath angular_velocity) {
  if (id >= particles_.size() || !particles_.fixed[particles_.index_of(id)]) {
    throw std::invalid_argument(
        fmt::format("a prescribed motion needs a fixed sphere: particle {} is not one", id));
  }
  const std::uint32_t i = particles_.index_of(id);
  if (!velocity.empty()) particles_.velocity[i] = velocity.at(time_);
  if (!angular_velocity.empty()) particles_.angular_velocity[i] = angular_velocity.at(time_);
  prescribed_motions_.push_back({id, std::move(velocity), std::move(angular_velocity)});
}

void Simulation::integrate() {
  const double middle = time_ + 0.5 * settings_.time_step;
  for (const PrescribedMotion& m : prescribed_motions_) {
    const std::uint32_t i = particles_.index_of(m.id);
    if (!m.velocity.empty()) particles_.velocity[i] = m.velocity.at(middle);
    if (!m.angular_velocity.empty()) particles_.angular_velocity[i] = m.angular_velocity.at(middle);
  }
  integrate_leapfrog(particles_, settings_.time_step, settings_.gravity, settings_.local_damping);
  if (clumps_.size() > 0) {
    integrate_clumps(clumps_, particles_, settings_.time_step, settings_.gravity,
                     settings_.local_damping);
  }
  // Work from outside in this step, for the energy check: external forces on the grains they
  // moved, and driven spheres on the grains (minus the work of the contact forces on them). Both
  // lists are short (membrane grains, fixed spheres); the sum does not feed back into the motion.
  const double dt = settings_.time_step;
  for (const ExternalForce& e : external_forces_) {
    boundary_work_ += dt * e.force.dot(particles_.velocity[particles_.index_of(e.id)]);
  }
  for (const ParticleId id : fixed_ids_) {
    const std::uint32_t i = particles_.index_of(id);
    boundary_work_ -= dt * (particles_.force[i].dot(particles_.velocity[i]) +
                            particles_.torque[i].dot(particles_.angular_velocity[i]));
  }
}

std::size_t Simulation::add_clump(const std::vector<ParticleId>& members) {
  if (members.size() < 2) throw std::invalid_argument("a clump needs at least two spheres");
  if (bond_network_.made()) {
    throw std::invalid_argument("clumps must be made before bonds");
  }
  std::vector<ParticleId> sorted = members;
  std::sort(sorted.begin(), sorted.end());
  if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end()) {
    throw std::invalid_argument("a particle is listed twice in a clump");
  }
  std::vector<ClumpMember> spheres;
  const std::int32_t index = static_cast<std::int32_t>(clumps_.size());
  for (const ParticleId id : members) {
    if (id >= particles_.size()) {
      throw std::invalid_argument(fmt::format("clump member {} is not a particle id", id));
    }
    const std::uint32_t i = particles_.index_of(id);
    if (particles_.clump[i] != kNoClump) {
      throw std::invalid_argument(fmt::format("particle {} is already in a clump", id));
    }
    if (particles_.fixed[i]) {
      throw std::invalid_argument(fmt::format("particle {} is fixed and cannot be clumped", id));
    }
    const double r = particles_.radius[i];
    spheres.push_back({particles_.position[i], r,
                       particles_.mass[i] / (4.0 / 3.0 * std::numbers::pi * r * r * r)});
  }
  const ClumpMassProperties props = clump_mass_properties(spheres);
  for (const ParticleId id : members) {
    particles_.clump[particles_.index_of(id)] = index;
  }
  clumps_.position.push_back(props.center_of_mass);
  clumps_.orientation.push_back(props.orientation);
  clumps_.velocity.push_back(Vec3::Zero());
  clumps_.angular_momentum.push_back(Vec3::Zero());
  clumps_.angular_velocity.push_back(Vec3::Zero());
  clumps_.mass.push_back(props.mass);
  clumps_.volume.push_back(props.volume);
  clumps_.principal_inertia.push_back(props.principal_inertia);
  if (clumps_.member_start.empty()) clumps_.member_start.push_back(0);
  for (std::size_t k = 0; k < members.size(); ++k) {
    clumps_.member_id.push_back(members[k]);
    clumps_.member_offset.push_back(props.body_offsets[k]);
  }
  clumps_.member_start.push_back(static_cast<std::uint32_t>(clumps_.member_id.size()));
  place_clump_members(clumps_, static_cast<std::size_t>(index), particles_);
  // Members must not see each other: a fresh neighbour build drops their pair entries.
  if (neighbors_.build_count() > 0) rebuild_neighbors();
  return static_cast<std::size_t>(index);
}

void Simulation::scale_sizes(double factor) {
  ParticleStore& p = particles_;
  double max_growth = 0;
  const double f3 = factor * factor * factor, f5 = f3 * factor * factor;
  for (std::size_t i = 0; i < p.size(); ++i) {
    max_growth = std::max(max_growth, (factor - 1.0) * p.radius[i]);
    p.radius[i] *= factor;
    p.mass[i] *= f3;
    p.inertia[i] *= f5;
    p.inverse_mass[i] = 1.0 / p.mass[i];
    p.inverse_inertia[i] = 1.0 / p.inertia[i];
  }
  for (std::size_t c = 0; c < clumps_.size(); ++c) {
    for (std::uint32_t k = clumps_.member_start[c]; k < clumps_.member_start[c + 1]; ++k) {
      clumps_.member_offset[k] *= factor;
      // A member's centre moves away from the clump centre as well as growing.
      max_growth = std::max(max_growth,
                            (factor - 1.0) * (clumps_.member_offset[k].norm() / factor +
                                              p.radius[p.index_of(clumps_.member_id[k])] / factor));
    }
    clumps_.mass[c] *= f3;
    clumps_.volume[c] *= f3;
    clumps_.principal_inertia[c] *= f5;
    clumps_.angular_momentum[c] *= f5;  // same angular velocity
    place_clump_members(clumps_, c, p);
  }
  radius_growth_since_build_ += std::max(0.0, max_growth);
}

void Simulation::set_clump_velocity(std::size_t c, const Vec3& velocity,
                                    const Vec3& angular_velocity) {
  clumps_.velocity.at(c) = velocity;
  const Eigen::Matrix3d rotation = clumps_.orientation[c].toRotationMatrix();
  clumps_.angular_momentum[c] = rotation * (clumps_.principal_inertia[c].asDiagonal() *
                                            (rotation.transpose() * angular_velocity));
  clumps_.angular_velocity[c] = angular_velocity;
  place_clump_members(clumps_, c, particles_);
}

void Simulation::advance_walls() {
  const double dt = settings_.time_step;
  for (Wall& w : walls_) {
    if (!w.active || time_ < w.motion_start_time) continue;
    if (!w.velocity_path.empty()) w.velocity = w.velocity_path.at(time_ + 0.5 * dt);
    const Vec3 step = dt * w.velocity;
    w.origin += step;
    w.displacement += step;
    boundary_work_ -= w.force.dot(step);  // w.force: what the grains exert on the wall
  }
}

void Simulation::step() {
  for (Wall& w : walls_) w.active = time_ >= w.activation_time && time_ < w.removal_time;
  if (neighbors_.build_count() == 0 ||
      neighbors_.needs_rebuild(particles_, walls_, radius_growth_since_build_)) {
    rebuild_neighbors();
  }
  compute_forces();
  integrate();
  advance_walls();
  ++step_count_;
  time_ = time_origin_ + static_cast<double>(step_count_ - step_origin_) * settings_.time_step;
}

void Simulation::set_time_step(double time_step) {
  if (!(time_step > 0)) throw std::invalid_argument("Simulation::set_time_step: must be > 0");
  time_origin_ = time_;
  step_origin_ = step_count_;
  settings_.time_step = time_step;
}

std::size_t Simulation::create_bonds(const BondCreation& rule, const BondFactory& make) {
  if (neighbors_.build_count() == 0) rebuild_neighbors();
  return bond_network_.create(rule, make, bond_scene(), settings_.skin);
}

double Simulation::kinetic_energy() const {
  double e = 0;
  for (std::size_t c = 0; c < clumps_.size(); ++c) e += clump_kinetic_energy(clumps_, c);
  for (std::size_t i = 0; i < particles_.size(); ++i) {
    if (particles_.clump[i] != kNoClump) continue;  // counted with its clump
    e += 0.5 * particles_.mass[i] * particles_.velocity[i].squaredNorm() +
         0.5 * particles_.inertia[i] * particles_.angular_velocity[i].squaredNorm();
  }
  return e;
}

namespace {
// The model's normal and shear springs (ContactModelRow::elastic_energy), and the rolling and
// twisting springs, M^2 / 2 k.
double slot_elastic_energy(const ContactSlots& slots, const ContactModelRow& model) {
  double e = 0;
  for (std::size_t k = 0; k < slots.active.size(); ++k) {
    if (!slots.active[k]) continue;
    e += model.elastic_energy(slots.parameters[k], slots.history[k]);
    if (!slots.has_moments()) continue;
    const MomentParameters& m = slots.moment_parameters[k];
    const MomentHistory& mh = slots.moment_history[k];
    if (m.rolling_stiffness > 0) e += 0.5 * mh.rolling_moment.squaredNorm() / m.rolling_stiffness;
    if (m.twist_stiffness > 0) e += 0.5 * mh.twist_moment.squaredNorm() / m.twist_stiffness;
  }
  return e;
}
}  // namespace

double Simulation::elastic_energy() const {
  return slot_elastic_energy(pair_contacts_, *contact_model_) +
         slot_elastic_energy(wall_contacts_, *contact_model_);
}

ContactStatistics Simulation::contact_statistics() const {
  ContactStatistics s;
  double total = 0;
  auto visit = [&](const ContactSlots& slots, std::size_t& count) {
    for (std::size_t k = 0; k < slots.active.size(); ++k) {
      if (!slots.active[k]) continue;
      ++count;
      const ContactHistory& h = slots.history[k];
      total += (h.normal_force * h.normal + h.shear_force).norm();
    }
  };
  std::size_t pair_count = 0;
  visit(pair_contacts_, pair_count);
  visit(wall_contacts_, s.wall_contact_count);
  s.contact_count = pair_count + s.wall_contact_count;
  s.mean_contact_force = s.contact_count ? total / static_cast<double>(s.contact_count) : 0.0;
  return s;
}

double Simulation::unbalanced_force_ratio() const {
  const ContactStatistics s = contact_statistics();
  if (s.contact_count == 0 || s.mean_contact_force == 0.0) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  double sum = 0;
  std::size_t count = 0;
  for (std::size_t i = 0; i < particles_.size(); ++i) {
    if (particles_.fixed[i] || particles_.clump[i] != kNoClump) continue;
    sum += (particles_.force[i] + particles_.mass[i] * settings_.gravity).norm();
    ++count;
  }
  for (std::size_t c = 0; c < clumps_.size(); ++c) {
    Vec3 f = clumps_.mass[c] * settings_.gravity;
    for (std::uint32_t k = clumps_.member_start[c]; k < clumps_.member_start[c + 1]; ++k) {
      f += particles_.force[particles_.index_of(clumps_.member_id[k])];
    }
    sum += f.norm();
    ++count;
  }
  if (count == 0) return std::numeric_limits<double>::quiet_NaN();
  return (sum / static_cast<double>(count)) / s.mean_contact_force;
}

std::string Simulation::state_hash() const {
  StateHash hash;
  const std::size_t n = particles_.size();
  for (std::size_t pid = 0; pid < n; ++pid) {
    const std::uint32_t i = particles_.index_of(static_cast<ParticleId>(pid));
    for (const Vec3* v :
         {&particles_.position[i], &particles_.velocity[i], &particles_.angular_velocity[i]}) {
      hash.add_double(v->x());
      hash.add_double(v->y());
      hash.add_double(v->z());
    }
  }
  return hash.hex();
}

}  // namespace micpdem
