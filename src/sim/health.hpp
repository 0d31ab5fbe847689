#pragma once
#include <optional>
#include <string>

#include "sim/simulation.hpp"

namespace micpdem {

// Cheap checks of a running simulation for states that no physics produces: a non-finite
// quantity, a grain that moves a large part of its radius in one step (the time step is too large,
// or it was shot out), an overlap that the contact law cannot have made. The run loop calls them
// every check interval and stops the run with the first problem (docs/reliability.md).
struct HealthLimits {
  double max_step_over_radius = 0.25;     // |v| dt <= this * r
  double max_overlap_over_radius = 1.0;   // u_n <= this * min(r1, r2): no centre inside
};

struct HealthProblem {
  std::string check;    // "non_finite", "speed" or "overlap"
  std::string message;  // one line: what, where (ids), how much
};

// The first problem of each kind, checked in the order non_finite, speed, overlap and in id order;
// checks named in `skip` are not made. nullopt: healthy.
std::optional<HealthProblem> check_health(const Simulation& sim, const HealthLimits& limits,
                                          const std::vector<std::string>& skip = {});

}  // namespace micpdem
