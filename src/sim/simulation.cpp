#include "sim/simulation.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>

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

  if (settings_.sort_interval > 0 && (first || ++builds_since_sort_ >= static_cast<std::uint64_t>(
                                                                         settings_.sort_interval))) {
    double max_radius = 0;
    for (double r : particles_.radius) max_radius = std::max(max_radius, r);
    particles_.permute(NeighborList::spatial_order(particles_, 2.0 * max_radius + settings_.skin));
    builds_since_sort_ = 0;
  }
  neighbors_.build(particles_, walls_, settings_.skin);

  const std::size_t n = particles_.size();
  pair_contacts_.prepare(neighbors_.pair_count(), moments_);
  wall_contacts_.prepare(neighbors_.wall_entry_count(), moments_);
  if (first) return;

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
}

void Simulation::start_contact(ContactSlots& slots, std::size_t e, const ContactParameters& params) {
  slots.active[e] = 1;
  slots.history[e] = ContactHistory{};
  slots.parameters[e] = params;
  if (slots.has_moments()) {
    slots.moment_history[e] = MomentHistory{};
    slots.moment_parameters[e] = params;
  }
}

ContactForce Simulation::evaluate(ContactSlots& slots, std::size_t e, const ContactKinematics& k) {
  if (slots.has_moments()) {
    return evaluate_contact(slots.parameters[e], &slots.moment_parameters[e], k, slots.history[e],
                            &slots.moment_history[e], settings_.time_step);
  }
  return evaluate_contact(slots.parameters[e], nullptr, k, slots.history[e], nullptr,
                          settings_.time_step);
}

bool Simulation::evaluate_pair(std::size_t i, std::size_t e, Vec3& force, Vec3& torque_1,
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
  ContactHistory& history = slots.history[e];
  if (!slots.active[e]) {
    // Contact creation: parameters from the two materials and radii (YADE Ip2 semantics).
    const bool fixed_1 = p.fixed[i], fixed_2 = p.fixed[j];
    const double m1 = p.mass[i], m2 = p.mass[j];
    // A fixed body acts as an infinite mass (so a restitution coefficient holds against it too).
    const double effective_mass = fixed_1 ? (fixed_2 ? 0.0 : m2) : (fixed_2 ? m1 : m1 * m2 / (m1 + m2));
    start_contact(slots, e,
                  make_contact_parameters(materials_.pair(p.material[i], p.material[j]), r1, r2,
                                          effective_mass));
  }
  ContactKinematics k;
  const double inverse_distance = 1.0 / distance;
  k.normal = distance_sq > 0.0 ? Vec3(d * inverse_distance) : Vec3::UnitZ();
  k.penetration = sum - distance;
  // YADE's objective form (avoidGranularRatcheting): translational part scaled by (r1+r2)/l,
  // rotational part with the radii as lever arms.
  const double alpha = sum * inverse_distance;
  k.angular_velocity_1 = p.angular_velocity[i];
  k.angular_velocity_2 = p.angular_velocity[j];
  const Vec3 dv = p.velocity[j] - p.velocity[i];
  k.normal_velocity = dv.dot(k.normal);
  k.relative_velocity =
      alpha * dv - (r1 * k.angular_velocity_1 + r2 * k.angular_velocity_2).cross(k.normal);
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
  if (!wall.active || !wall.closest(p.position[i], r, normal, distance)) {
    wall_contacts_.active[e] = 0;
    return false;
  }
  ContactSlots& slots = wall_contacts_;
  if (!slots.active[e]) {
    // The wall takes the sphere's radius in the stiffness formulas (YADE Ig2_Wall_Sphere) and
    // an infinite mass.
    start_contact(slots, e,
                  make_contact_parameters(materials_.pair(wall.material, p.material[i]), r, r,
                                          p.fixed[i] ? 0.0 : p.mass[i]));
  }
  ContactKinematics k;
  k.normal = normal;
  k.penetration = r - distance;
  k.angular_velocity_1 = Vec3::Zero();
  k.angular_velocity_2 = p.angular_velocity[i];
  const Vec3 dv = p.velocity[i] - wall.velocity;
  k.normal_velocity = dv.dot(normal);
  k.relative_velocity = dv - r * k.angular_velocity_2.cross(normal);
  const ContactForce f = evaluate(slots, e, k);
  force = f.force;
  torque = -(r - 0.5 * k.penetration) * normal.cross(f.force) + f.moment;
  normal_force = slots.history[e].normal_force;
  return true;
}

void Simulation::compute_forces() {
  ParticleStore& p = particles_;
  const std::size_t n = p.size();
  const NeighborList& nl = neighbors_;
  for (Wall& w : walls_) {
    w.force.setZero();
    w.radial_force = 0;
  }

  if (omp_get_max_threads() == 1) {
    // Serial path: accumulate directly. For every particle the contributions arrive in increasing
    // entry order, pairs before walls: exactly the order of the parallel gather below, so both
    // paths give the same bits.
    for (std::size_t i = 0; i < n; ++i) {
      p.force[i].setZero();
      p.torque[i].setZero();
    }
    for (std::size_t i = 0; i < n; ++i) {
      for (std::uint32_t e = nl.pair_start[i]; e < nl.pair_start[i + 1]; ++e) {
        Vec3 f, t1, t2;
        if (!evaluate_pair(i, e, f, t1, t2)) continue;
        const std::uint32_t j = nl.pair_partner[e];
        p.force[i] += -f;
        p.torque[i] += t1;
        p.force[j] += f;
        p.torque[j] += t2;
      }
    }
    for (std::size_t i = 0; i < n; ++i) {
      for (std::uint32_t e = nl.wall_start[i]; e < nl.wall_start[i + 1]; ++e) {
        Vec3 f, t;
        double fn;
        if (!evaluate_wall(i, e, f, t, fn)) continue;
        p.force[i] += f;
        p.torque[i] += t;
        Wall& w = walls_[nl.wall_index[e]];
        w.force += -f;
        w.radial_force += fn;
      }
    }
    return;
  }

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
  if (range_start_.size() != static_cast<std::size_t>(threads) + 1 ||
      range_build_ != neighbors_.build_count()) {
    // Balance the ranges by work: pair entries plus a share for each particle's own update.
    range_start_.assign(static_cast<std::size_t>(threads) + 1, static_cast<std::uint32_t>(n));
    range_start_[0] = 0;
    const double total = static_cast<double>(nl.pair_count()) + 2.0 * static_cast<double>(n);
    std::size_t i = 0;
    for (int t = 1; t < threads; ++t) {
      const double target = total * t / threads;
      while (i < n && static_cast<double>(nl.pair_start[i]) + 2.0 * static_cast<double>(i) < target) ++i;
      range_start_[t] = static_cast<std::uint32_t>(i);
    }
    range_build_ = neighbors_.build_count();
  }
#pragma omp parallel num_threads(threads)
  {
    const int t = omp_get_thread_num();
    const std::uint32_t first = range_start_[t], last = range_start_[t + 1];
    const std::uint32_t block_first = nl.pair_start[first], block_last = nl.pair_start[last];
    auto internal = [&](std::uint32_t j) { return j >= first && j < last; };
    // Phase 1: cross entries of this block.
    for (std::uint32_t i = first; i < last; ++i) {
      for (std::uint32_t e = nl.pair_start[i]; e < nl.pair_start[i + 1]; ++e) {
        if (internal(nl.pair_partner[e])) continue;
        PairResult& r = pair_results_[e];
        evaluate_pair(i, e, r.force, r.torque_1, r.torque_2);
      }
    }
#pragma omp barrier
    // Phase 2a: contributions from earlier blocks (a prefix of each incoming list).
    for (std::uint32_t i = first; i < last; ++i) {
      Vec3 f = Vec3::Zero(), tq = Vec3::Zero();
      for (std::uint32_t k = nl.incoming_start[i]; k < nl.incoming_start[i + 1]; ++k) {
        const std::uint32_t e = nl.incoming_pair[k];
        if (e >= block_first) break;
        if (!pair_contacts_.active[e]) continue;
        f += pair_results_[e].force;
        tq += pair_results_[e].torque_2;
      }
      p.force[i] = f;
      p.torque[i] = tq;
    }
    // Phase 2b: this block in entry order.
    for (std::uint32_t i = first; i < last; ++i) {
      for (std::uint32_t e = nl.pair_start[i]; e < nl.pair_start[i + 1]; ++e) {
        const std::uint32_t j = nl.pair_partner[e];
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
    // Phase 2c: contributions from later blocks, then walls.
    for (std::uint32_t i = first; i < last; ++i) {
      for (std::uint32_t k = nl.incoming_start[i]; k < nl.incoming_start[i + 1]; ++k) {
        const std::uint32_t e = nl.incoming_pair[k];
        if (e < block_last || !pair_contacts_.active[e]) continue;
        p.force[i] += pair_results_[e].force;
        p.torque[i] += pair_results_[e].torque_2;
      }
      for (std::uint32_t e = nl.wall_start[i]; e < nl.wall_start[i + 1]; ++e) {
        WallResult& r = wall_results_[e];
        if (!evaluate_wall(i, e, r.force, r.torque, r.normal_force)) continue;
        p.force[i] += r.force;
        p.torque[i] += r.torque;
      }
    }
  }
  for (std::size_t e = 0; e < nl.wall_entry_count(); ++e) {
    if (!wall_contacts_.active[e]) continue;
    Wall& w = walls_[nl.wall_index[e]];
    w.force += -wall_results_[e].force;
    w.radial_force += wall_results_[e].normal_force;
  }
}

void Simulation::integrate() {
  integrate_leapfrog(particles_, settings_.time_step, settings_.gravity, settings_.local_damping);
}

void Simulation::advance_walls() {
  const double dt = settings_.time_step;
  for (Wall& w : walls_) {
    if (!w.active) continue;
    const Vec3 step = dt * w.velocity;
    w.origin += step;
    w.displacement += step;
  }
}

void Simulation::step() {
  for (Wall& w : walls_) {
    if (w.active && time_ >= w.removal_time) w.active = false;
  }
  if (neighbors_.build_count() == 0 || neighbors_.needs_rebuild(particles_, walls_)) {
    rebuild_neighbors();
  }
  compute_forces();
  integrate();
  advance_walls();
  ++step_count_;
  time_ = static_cast<double>(step_count_) * settings_.time_step;
}

double Simulation::kinetic_energy() const {
  double e = 0;
  for (std::size_t i = 0; i < particles_.size(); ++i) {
    e += 0.5 * particles_.mass[i] * particles_.velocity[i].squaredNorm() +
         0.5 * particles_.inertia[i] * particles_.angular_velocity[i].squaredNorm();
  }
  return e;
}

namespace {
double slot_elastic_energy(const ContactSlots& slots) {
  double e = 0;
  for (std::size_t k = 0; k < slots.active.size(); ++k) {
    if (!slots.active[k]) continue;
    const NormalShearParameters& p = slots.parameters[k];
    const ContactHistory& h = slots.history[k];
    e += 0.5 * p.normal_stiffness * h.penetration * h.penetration;
    if (p.shear_stiffness > 0) e += 0.5 * h.shear_force.squaredNorm() / p.shear_stiffness;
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
  return slot_elastic_energy(pair_contacts_) + slot_elastic_energy(wall_contacts_);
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
    if (particles_.fixed[i]) continue;
    sum += (particles_.force[i] + particles_.mass[i] * settings_.gravity).norm();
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
    for (const Vec3* v : {&particles_.position[i], &particles_.velocity[i],
                          &particles_.angular_velocity[i]}) {
      hash.add_double(v->x());
      hash.add_double(v->y());
      hash.add_double(v->z());
    }
  }
  return hash.hex();
}

}  // namespace micpdem
