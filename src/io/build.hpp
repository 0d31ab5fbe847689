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
  // Bonding, when the scenario has [bonds]: the run loop calls simulation->create_bonds(
  // bond_creation, bond_factory) at bond_time.
  bool bonds = false;
  double bond_time = 0;
  BondCreation bond_creation;
  BondFactory bond_factory;
  std::pair<double, double> bond_table_range{0, 100};  // levels outside use the nearest row
};

// Parameters of a bond of cementation level `level` between grains of radii r1, r2 from one table
// row (YADE CohFrictMat meaning: k_n = 2 E R1 R2 / (R1 + R2), k_s = ratio k_n,
// a_n = C_n min(R)^2, a_s = C_s min(R)^2, k_r = beta k_s R1 R2, plastic moment eta min(R) |F_n|).
BondParameters bond_parameters_from_row(const BondTableRow& row, double r1, double r2,
                                        const BondConfig& config);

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
