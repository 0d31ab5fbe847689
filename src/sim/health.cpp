#include "sim/health.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace micpdem {

namespace {
bool finite(const Vec3& v) {
  return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z());
}
bool skipped(const std::vector<std::string>& skip, const char* check) {
  return std::find(skip.begin(), skip.end(), check) != skip.end();
}
}  // namespace

std::optional<HealthProblem> check_health(const Simulation& sim, const HealthLimits& limits,
                                          const std::vector<std::string>& skip) {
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
