#pragma once
#include <memory>

#include "io/scenario.hpp"
#include "sim/simulation.hpp"
#include "sim/time_step.hpp"

namespace micpdem {

struct BuiltScenario {
  std::unique_ptr<Simulation> simulation;
  CriticalTimeStep critical;
  double time_step = 0;
  bool time_step_from_user = false;
};

// Turns a validated scenario into engine objects: reads particle files, generates lattices, checks
// the time step against the critical estimate. Throws InputError.
BuiltScenario build_simulation(const Scenario& scenario);

// Reads "x y z r" lines (metres; '#' starts a comment). Throws InputError naming file and line.
struct SphereRecord {
  Vec3 center;
  double radius;
};
std::vector<SphereRecord> read_sphere_file(const std::filesystem::path& file);

}  // namespace micpdem
