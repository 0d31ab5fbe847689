#include "bonds/bond_parameters.hpp"

#include <algorithm>
#include <cmath>

#include "bonds/strength_spread.hpp"

namespace micpdem {

BondParameters bond_parameters_from_row(const BondTableRow& row, double r1, double r2,
                                        const BondLawOptions& config) {
  BondParameters p;
  const double r_min = std::min(r1, r2);
  p.normal_stiffness = 2.0 * row.elastic_modulus * r1 * r2 / (r1 + r2);
  p.shear_stiffness = row.stiffness_ratio * p.normal_stiffness;
  // The table's own stiffness columns (unit cell) act unless [bonds] gives the coefficient.
  const double rolling_coeff =
      !config.rolling_stiffness_given && std::isfinite(row.rolling_stiffness_coeff)
          ? row.rolling_stiffness_coeff
          : config.rolling_stiffness_coefficient;
  const double twist_coeff =
      !config.twist_stiffness_given && std::isfinite(row.twist_stiffness_coeff)
          ? row.twist_stiffness_coeff
          : config.twist_stiffness_coefficient;
  p.rolling_stiffness = rolling_coeff * p.shear_stiffness * r1 * r2;
  p.twist_stiffness = twist_coeff * p.shear_stiffness * r1 * r2;
  p.normal_adhesion = row.normal_cohesion * r_min * r_min;
  p.shear_adhesion = row.shear_cohesion * r_min * r_min;
  p.friction_coefficient = config.friction_from_angle
                               ? std::tan(row.friction_angle_deg * M_PI / 180.0)
                               : row.sliding_friction_coeff;
  p.rolling_limit_length = row.rolling_resistance * r_min;
  // Twist has its own limit (YADE etaTwist), elastic unless the table or [bonds] gives one.
  p.twist_limit_length =
      (config.twist_friction_given ? config.twist_friction_coefficient : row.twist_resistance) *
      r_min;
  p.moment_breakage = config.moment_breakage;
  p.fragile = config.fragile;
  p.max_plastic_separation = config.max_plastic_separation_ratio * r_min;
  // Later YADE's cohesive moment strengths, 0.25 C_n r^3 (bending) and 0.5 C_s r^3 (twist),
  // unless the table (unit cell) gives its own per r^3.
  const double r3 = r_min * r_min * r_min;
  p.rolling_adhesion = std::isfinite(row.rolling_cohesion) ? row.rolling_cohesion * r3
                                                           : 0.25 * row.normal_cohesion * r3;
  p.twist_adhesion = std::isfinite(row.twist_cohesion) ? row.twist_cohesion * r3
                                                       : 0.5 * row.shear_cohesion * r3;
  p.level = row.level;
  return p;
}

void spread_bond_strengths(BondParameters& p, const BondLawOptions& config, std::uint64_t seed,
                           ParticleId a, ParticleId b) {
  if (config.strength_weibull_modulus <= 0.0) return;
  const double factor = bond_strength_factor(seed, a, b, config.strength_weibull_modulus);
  p.normal_adhesion *= factor;
  p.shear_adhesion *= factor;
  p.rolling_adhesion *= factor;
  p.twist_adhesion *= factor;
}

}  // namespace micpdem
