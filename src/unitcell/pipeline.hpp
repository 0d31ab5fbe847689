#pragma once
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "unitcell/config.hpp"
#include "unitcell/load_cases.hpp"

namespace micpdem::unitcell {

// Finite-element results at one cementation level, per contact of two grains of radius R.
struct LevelResult {
  double level = 0;                // %
  double bridge_radius_ratio = 0;  // a/R
  double cement_volume = 0;        // m^3, from the mesh
  std::size_t nodes = 0, elements = 0;
  double mesh_seconds = 0;
  std::vector<LoadCaseResult> cases;
  const LoadCaseResult* find(LoadCase c) const;
};

// The DEM bond parameters of one level (bond law of docs/bonds.md; equal radii R).
struct BondRow {
  double level = 0;
  double treatment_days = 0, sliding_friction_coeff = 0, friction_angle_deg = 0,
         rolling_resistance_coeff = 0;               // copied from the friction table (not FE)
  double normal_cohesion = 0;                        // F_t / R^2, Pa
  double shear_cohesion = 0;                         // F_s / R^2, Pa
  double elastic_modulus = 0;                        // k_n / R (k_n = 2 E R1 R2 / (R1 + R2)), Pa
  double normal_stiffness = 0, shear_stiffness = 0;  // N/m
  double rolling_stiffness_coeff = 0;                // k_r / (k_s R^2)
  double twist_stiffness_coeff = 0;                  // k_t / (k_s R^2)
  double plastic_moment = 0;                         // M_p, N m
  double rolling_cohesion = 0;                       // M_p / R^3, Pa
  double twist_strength = 0;                         // T_p, N m
  double twist_cohesion = 0;                         // T_p / R^3, Pa
  double compressive_elastic_limit = 0;              // N
  double bridge_radius_ratio = 0;
};

std::vector<LevelResult> run_levels(const UnitCellConfig& config,
                                    const std::function<void(const std::string&)>& progress);
std::vector<BondRow> bond_rows(const UnitCellConfig& config,
                               const std::vector<LevelResult>& results);

// Output files (all written atomically): curves.csv, fe_results.csv, bond_params.csv (the
// format of data/cementation_bond_params.csv plus moment and twist columns), plot.gp and
// curves_<case>.png (gnuplot, skipped with a warning when it is missing), summary.json.
void write_outputs(const UnitCellConfig& config, const std::vector<LevelResult>& results,
                   const std::filesystem::path& out, double total_seconds,
                   const std::function<void(const std::string&)>& warn);

std::string bond_table_csv(const std::vector<BondRow>& rows, const std::string& header_comment);

}  // namespace micpdem::unitcell
