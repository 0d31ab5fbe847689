#pragma once
#include <memory>

#include "bonds/cementation.hpp"
#include "io/scenario.hpp"
#include "sample/sample_builder.hpp"
#include "sim/simulation.hpp"
#include "sim/time_step.hpp"

namespace micpdem {

// What [sample] generated, for the summary and the output folder.
struct BuiltScenario {
  std::unique_ptr<Simulation> simulation;
  CriticalTimeStep critical;
  double time_step = 0;
  bool time_step_from_user = false;
  // Bonding, when the scenario has [bonds]: the run loop calls simulation->create_bonds(
  // bond_creation, bond_factory) at bond_time.
  bool bonds = false;
  double bond_time = 0;
  double bond_time_step = 0;  // s: [bonds] time_step, set when the bonds are created; 0: keep
  // [bonds] time_step = "auto": the step from bond creation on is bond_time_step_safety x the
  // smaller of the grains' critical step and the bonds' (estimated once the bonds exist).
  bool bond_time_step_auto = false;
  double bond_time_step_safety = 0.3;
  BondCreation bond_creation;
  BondFactory bond_factory;
  std::pair<double, double> bond_table_range{0, 100};  // levels outside use the nearest row
  SampleReport sample;
  // Particles whose force and torque history.csv records (ascending ids, no repeats): the fixed
  // spheres of [[particles]] type = "sphere" and [output] track_particles.
  std::vector<ParticleId> tracked_particles;
  // One line each, for the caller to print (e.g. overlapping spheres in a particle file).
  std::vector<std::string> warnings;
};


// Turns a validated scenario into engine objects: reads particle files, generates lattices, checks
// the time step against the critical estimate. Throws InputError. `packed`: as generate_sample.
BuiltScenario build_simulation(const Scenario& scenario, const PackedSample* packed = nullptr);

// [bonds] table read and scaled by [bonds.table_scale] and [bonds.table_scale_exponent], as the
// run uses it. Throws InputError naming the table and the key (micpdem check calls it where the
// build waits for a [sample] packing).
BondTable scaled_bond_table(const BondConfig& config);

// Reads "x y z r [clump]" lines (metres; '#' starts a comment). Throws InputError naming file
// and line.
struct SphereRecord {
  Vec3 center;
  double radius;
  std::uint64_t clump = 0;  // optional 5th column: spheres with the same number > 0 form a clump
  std::size_t line = 0;     // in the file, for messages
};
std::vector<SphereRecord> read_sphere_file(const std::filesystem::path& file);

// The most-overlapping pair of spheres that are not members of one clump: overlap
// r_a + r_b - distance relative to the smaller radius (0 when none overlap; 2 for two equal
// spheres at one place). A cell grid of 2 r_max, so not O(N^2) unless the sizes differ wildly.
struct SphereOverlap {
  double relative = 0;
  std::size_t a = 0, b = 0;  // indices into the records, a < b
  bool duplicate = false;    // the same centre
};
SphereOverlap worst_overlap(const std::vector<SphereRecord>& spheres);

}  // namespace micpdem
