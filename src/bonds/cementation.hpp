#pragma once
#include <cstdint>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

namespace micpdem {

// One row of a level -> bond-parameter table (format of shared/data/cementation_bond_params.csv).
struct BondTableRow {
  double level = 0;                   // % of the pore space filled with calcite
  double normal_cohesion = 0;         // C_n, Pa
  double shear_cohesion = 0;          // C_s, Pa
  double sliding_friction_coeff = 0;  // -
  double friction_angle_deg = 0;      // deg
  double elastic_modulus = 0;         // E_c of the bond, Pa: k_n = 2 E_c R1 R2 / (R1 + R2)
  double stiffness_ratio = 0;         // k_s / k_n, from the table's shear/normal stiffness columns
  double rolling_resistance = 0;      // eta: plastic bending moment |M_b| <= eta R |F_n|
  // eta_tw: plastic twisting moment |M_tw| <= eta_tw R |F_n| (optional column
  // twist_resistance_coeff; +inf, elastic, when the table has none: YADE's etaTwist = -1).
  double twist_resistance = std::numeric_limits<double>::infinity();
  // Optional columns of the unit cell's table (NaN when the table has none): bending and twisting
  // stiffness k_r = coeff k_s R1 R2, k_tw = coeff k_s R1 R2 (columns rolling_stiffness_coeff,
  // twist_stiffness_coeff), and the moment strengths per min(R1,R2)^3 (rolling_cohesion_pa,
  // twist_cohesion_pa) that replace 0.25 C_n r^3 and 0.5 C_s r^3 under moment breakage.
  double rolling_stiffness_coeff = std::numeric_limits<double>::quiet_NaN();
  double twist_stiffness_coeff = std::numeric_limits<double>::quiet_NaN();
  double rolling_cohesion = std::numeric_limits<double>::quiet_NaN();  // Pa (N m / m^3)
  double twist_cohesion = std::numeric_limits<double>::quiet_NaN();    // Pa
};

enum class LevelInterpolation { kLinear, kLogarithmic };

// A table of bond parameters by cementation level, interpolated between rows. Levels outside the
// table are clamped to its first or last row (and counted, so the run can say so).
class BondTable {
 public:
  // Reads and validates a CSV table; throws InputError naming file, line, column and value.
  static BondTable read_csv(const std::filesystem::path& file);
  BondTableRow at(double level, LevelInterpolation interpolation) const;
  const std::vector<BondTableRow>& rows() const { return rows_; }
  // The table with every value of the named columns multiplied (BondTable::kScalableColumns);
  // throws InputError for another name or a multiplier that is not finite and > 0. With
  // `level_exponents` (column -> p) each row's value is also multiplied by
  // (row level / kScaleReferenceLevel)^p, so one multiplier and one exponent change how a column
  // grows with the level; a table with a row at level <= 0 cannot take an exponent.
  BondTable scaled(const std::vector<std::pair<std::string, double>>& multipliers,
                   const std::vector<std::pair<std::string, double>>& level_exponents = {}) const;
  static constexpr double kScaleReferenceLevel = 50.0;  // %
  static const std::vector<std::string>& scalable_columns();
  double min_level() const { return rows_.front().level; }
  double max_level() const { return rows_.back().level; }

 private:
  std::vector<BondTableRow> rows_;
};

// A cementation group: a fraction of the grains at one level.
struct CementationGroup {
  double fraction = 0;  // of all grains, (0, 1]
  double level = 0;     // %
};

// Reads model `model_number` from a table in the format of
// shared/data/graded_cementation_models.csv: five groups of 20 % of the grains.
std::vector<CementationGroup> read_graded_model(const std::filesystem::path& file,
                                                int model_number);

// Assigns a level to each of `grain_count` grains (indexed by ParticleId): a seeded random
// permutation of the grains is cut into the groups in order; the group sizes are exact (largest
// remainder rounding of fraction * count), grains left over (fractions summing below 1) get level
// `rest_level`. Platform-independent for a given seed.
std::vector<double> assign_grain_levels(std::size_t grain_count,
                                        const std::vector<CementationGroup>& groups,
                                        double rest_level, std::uint64_t seed);

enum class LevelRule { kMin, kMean, kMax };
inline double bond_level(double level_1, double level_2, LevelRule rule) {
  switch (rule) {
    case LevelRule::kMin:
      return level_1 < level_2 ? level_1 : level_2;
    case LevelRule::kMean:
      return 0.5 * (level_1 + level_2);
    case LevelRule::kMax:
      return level_1 > level_2 ? level_1 : level_2;
  }
  return 0;
}

}  // namespace micpdem
