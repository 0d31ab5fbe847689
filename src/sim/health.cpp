#include "sim/health.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "clumps/clump_store.hpp"

namespace micpdem {

namespace {
bool finite(const Vec3& v) {
  return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z());
}
bool skipped(const std::vector<std::string>& skip, const char* check) {
  return std::find(skip.begin(), skip.end(), check) != skip.end();
}

struct Energies {
  double kinetic = 0, elastic = 0, potential = 0;
};

// Kinetic and potential energy of what moves by forces (free spheres, clumps), elastic energy of
// contacts and bonds (linear springs: F^2 / 2k).
Energies mechanical_energies(const Simulation& sim) {
  Energies e;
  const ParticleStore& p = sim.particles();
  const Vec3& g = sim.settings().gravity;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.fixed[i] || p.clump[i] != kNoClump) continue;
    e.kinetic += 0.5 * p.mass[i] * p.velocity[i].squaredNorm() +
                 0.5 * p.inertia[i] * p.angular_velocity[i].squaredNorm();
    e.potential -= p.mass[i] * g.dot(p.position[i]);
  }
  const ClumpStore& c = sim.clumps();
  for (std::size_t k = 0; k < c.size(); ++k) {
    e.kinetic += clump_kinetic_energy(c, k);
    e.potential -= c.mass[k] * g.dot(c.position[k]);
  }
  e.elastic = sim.elastic_energy();
  auto spring = [](double force_sq, double stiffness) {
    return stiffness > 0 ? 0.5 * force_sq / stiffness : 0.0;
  };
  auto bond_energy = [&](const BondParameters& bp, const BondState& s) {
    return spring(s.normal_force * s.normal_force, bp.normal_stiffness) +
           spring(s.shear_force.squaredNorm(), bp.shear_stiffness) +
           spring(s.rolling_moment.squaredNorm(), bp.rolling_stiffness) +
           spring(s.twist_moment.squaredNorm(), bp.twist_stiffness);
  };
  const BondSlots& b = sim.bonds();
  for (std::size_t k = 0; k < b.size(); ++k) {
    if (b.intact[k] || b.sliding[k]) e.elastic += bond_energy(b.parameters[k], b.state[k]);
  }
  const WallBondSlots& wb = sim.wall_bonds();
  for (std::size_t k = 0; k < wb.size(); ++k) {
    if (wb.intact[k] || wb.sliding[k]) e.elastic += bond_energy(wb.parameters[k], wb.state[k]);
  }
  return e;
}

}  // namespace

std::optional<HealthProblem> EnergyMonitor::check(const Simulation& sim, double max_gain) {
  const Energies now = mechanical_energies(sim);
  const double work = sim.boundary_work();
  const std::uint64_t bonds = sim.bonds().size() + sim.wall_bonds().size();
  const bool comparable = baseline_ && bonds == bonds_ && sim.time_step() == time_step_ &&
                          sim.step_count() > step_;
  std::optional<HealthProblem> problem;
  if (comparable) {
    const double input = work - work_;
    const double gain = (now.kinetic + now.elastic + now.potential) -
                        (kinetic_ + elastic_ + potential_) - input;
    const double in_play = kinetic_ + elastic_ + now.kinetic + now.elastic +
                           std::abs(now.potential - potential_) + std::abs(input);
    if (gain > 0 && gain > max_gain * in_play) {
      problem = HealthProblem{
          "energy",
          fmt::format("step {}: the grains gained {:.4g} J since step {} with {:.4g} J of work "
                      "from outside (kinetic energy {:.4g} J -> {:.4g} J, elastic {:.4g} J -> "
                      "{:.4g} J): energy from nowhere, the time step {:.4g} s is too large for "
                      "the stiffest contact or bond",
                      sim.step_count(), gain, step_, input, kinetic_, now.kinetic, elastic_,
                      now.elastic, sim.time_step())};
    }
  }
  baseline_ = true;
  step_ = sim.step_count();
  kinetic_ = now.kinetic;
  elastic_ = now.elastic;
  potential_ = now.potential;
  work_ = work;
  time_step_ = sim.time_step();
  bonds_ = bonds;
  return problem;
}

std::optional<HealthProblem> check_health(const Simulation& sim, const HealthLimits& limits,
                                          const std::vector<std::string>& skip,
                                          EnergyMonitor* energy) {
  const ParticleStore& p = sim.particles();
  const std::size_t n = p.size();
  if (!skipped(skip, "non_finite")) {
    for (std::size_t pid = 0; pid < n; ++pid) {
      const std::uint32_t i = p.index_of(static_cast<ParticleId>(pid));
      const std::pair<const char*, const Vec3*> quantities[] = {
          {"position", &p.position[i]},
          {"velocity", &p.velocity[i]},
          {"angular velocity", &p.angular_velocity[i]},
          {"force", &p.force[i]},
          {"torque", &p.torque[i]}};
      for (const auto& [name, v] : quantities) {
        if (!finite(*v)) {
          return HealthProblem{
              "non_finite", fmt::format("step {}: particle {} has a non-finite {} ({}, {}, {})",
                                        sim.step_count(), pid, name, v->x(), v->y(), v->z())};
        }
      }
    }
  }
  if (!skipped(skip, "non_finite") && !std::isfinite(sim.kinetic_energy())) {
    return HealthProblem{"non_finite",
                         fmt::format("step {}: the kinetic energy is not finite ({}): masses or "
                                     "velocities out of range",
                                     sim.step_count(), sim.kinetic_energy())};
  }
  if (energy && !skipped(skip, "energy")) {
    if (std::optional<HealthProblem> problem = energy->check(sim, limits.max_energy_gain)) {
      return problem;
    }
  }
  const double dt = sim.time_step();
  if (!skipped(skip, "speed")) {
    for (std::size_t pid = 0; pid < n; ++pid) {
      const std::uint32_t i = p.index_of(static_cast<ParticleId>(pid));
      if (p.fixed[i]) continue;  // kinematically driven: its speed is the user's
      const double travel = p.velocity[i].norm() * dt;
      if (travel > limits.max_step_over_radius * p.radius[i]) {
        return HealthProblem{
            "speed",
            fmt::format("step {}: particle {} moves {:.3g} of its radius per step (|v| = {:.4g} m/s, "
                        "dt = {:.4g} s; at most {:g}): the time step is too large or the grain "
                        "was shot out",
                        sim.step_count(), pid, travel / p.radius[i], p.velocity[i].norm(), dt,
                        limits.max_step_over_radius)};
      }
    }
  }
  if (!skipped(skip, "overlap")) {
    const NeighborList& nl = sim.neighbors();
    const ContactSlots& pairs = sim.pair_contacts();
    const ContactSlots& walls = sim.wall_contacts();
    for (std::size_t i = 0; i < n && nl.build_count() > 0; ++i) {
      for (std::uint32_t e = nl.pair_start[i]; e < nl.pair_start[i + 1]; ++e) {
        if (!pairs.active[e]) continue;
        const std::uint32_t j = nl.pair_partner[e];
        const double r = std::min(p.radius[i], p.radius[j]);
        const double overlap = pairs.history[e].penetration;
        if (overlap > limits.max_overlap_over_radius * r) {
          return HealthProblem{
              "overlap", fmt::format("step {}: particles {} and {} overlap by {:.4g} m, {:.3g} of "
                                     "the smaller radius (at most {:g}): the contacts are too soft "
                                     "for the load, or the time step too large",
                                     sim.step_count(), p.id[i], p.id[j], overlap, overlap / r,
                                     limits.max_overlap_over_radius)};
        }
      }
      for (std::uint32_t e = nl.wall_start[i]; e < nl.wall_start[i + 1]; ++e) {
        if (!walls.active[e]) continue;
        const double overlap = walls.history[e].penetration;
        if (overlap > limits.max_overlap_over_radius * p.radius[i]) {
          return HealthProblem{
              "overlap",
              fmt::format("step {}: particle {} overlaps wall '{}' by {:.4g} m, {:.3g} of its "
                          "radius (at most {:g})",
                          sim.step_count(), p.id[i], sim.walls()[nl.wall_index[e]].name, overlap,
                          overlap / p.radius[i], limits.max_overlap_over_radius)};
        }
      }
    }
  }
  return std::nullopt;
}

}  // namespace micpdem
