#pragma once
#include <optional>
#include <string>

#include "sim/simulation.hpp"

namespace micpdem {

class StateArchive;

// Cheap checks of a running simulation for states that no physics produces: a non-finite
// quantity, a grain that moves a large part of its radius in one step (the time step is too large,
// or it was shot out), an overlap that the contact law cannot have made. The run loop calls them
// every check interval and stops the run with the first problem (docs/reliability.md).
struct HealthLimits {
  double max_step_over_radius = 0.25;     // |v| dt <= this * r
  double max_overlap_over_radius = 1.0;   // u_n <= this * min(r1, r2): no centre inside
  // Energy balance between two checks: the mechanical energy gained beyond the work from outside
  // may be at most this fraction of the energy in play (EnergyMonitor).
  double max_energy_gain = 0.5;
};

struct HealthProblem {
  std::string check;    // "non_finite", "energy", "speed" or "overlap"
  std::string message;  // one line: what, where (ids), how much
};

// Kinetic energy growing without a source. The mechanical energy of the grains, E = kinetic
// (free grains and clumps) + elastic (contact springs, bonds) + gravitational potential, can only
// grow by the work done on them from outside (moving walls, external forces such as a membrane,
// driven fixed spheres: Simulation::boundary_work); friction, damping and breaking bonds only take
// energy out. Between two checks the gain dE - W is compared with the energy in play, K + U at
// both checks + |dPotential| + |W|: a gain above max_energy_gain of it is energy from nowhere,
// which a time step above the critical one produces (it grows geometrically) long before a value
// overflows. Gravity-driven flow (potential into kinetic), prescribed motion (work) and bond
// breakage (elastic into kinetic) balance. The first check after the start, after bonds are made
// or after the time step changes only takes a new baseline.
class EnergyMonitor {
 public:
  std::optional<HealthProblem> check(const Simulation& sim, double max_gain);
  void checkpoint(StateArchive& archive);  // the baseline (io/checkpoint.cpp)

 private:
  bool baseline_ = false;
  std::uint64_t step_ = 0;
  double kinetic_ = 0, elastic_ = 0, potential_ = 0, work_ = 0, time_step_ = 0;
  std::uint64_t bonds_ = 0;
};

// The first problem of each kind, checked in the order non_finite, energy (with `energy` given),
// speed, overlap and in id order; checks named in `skip` are not made. nullopt: healthy.
std::optional<HealthProblem> check_health(const Simulation& sim, const HealthLimits& limits,
                                          const std::vector<std::string>& skip = {},
                                          EnergyMonitor* energy = nullptr);

}  // namespace micpdem
