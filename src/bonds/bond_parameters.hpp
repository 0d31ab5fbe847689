#pragma once
#include <cstdint>
#include <limits>

#include "bonds/bond_law.hpp"
#include "bonds/cementation.hpp"
#include "core/types.hpp"

namespace micpdem {

// How a level table's row becomes a bond's parameters: the [bonds] keys that enter the bond law
// (docs/bonds.md). The scenario's BondConfig extends it.
struct BondLawOptions {
  bool moment_breakage = false;
  bool friction_from_angle = false;  // friction = "friction_angle" instead of "sliding_coefficient"
  double rolling_stiffness_coefficient = 0;  // k_r = coeff k_s R1 R2 on bonds
  double twist_stiffness_coefficient = 0;
  // Given in [bonds]: then they override a table's rolling/twist_stiffness_coeff columns.
  bool rolling_stiffness_given = false, twist_stiffness_given = false;
  // Weibull modulus m of the bond-to-bond spread of strengths (bonds/strength_spread.hpp): every
  // bond's strengths times a factor of mean 1 drawn per pair from [simulation] seed; 0: no spread.
  double strength_weibull_modulus = 0;
  // fragile = false: ductile bonds (BondParameters::fragile); they break once their plastic
  // separation exceeds this fraction of min(R1, R2) (+inf: never).
  bool fragile = true;
  double max_plastic_separation_ratio = std::numeric_limits<double>::infinity();
  // Plastic twist limit |M_tw| <= coeff min(R) |F_n| for every bond (both modes); +inf: elastic
  // (YADE etaTwist = -1). In table mode it overrides the table's twist_resistance_coeff column.
  double twist_friction_coefficient = std::numeric_limits<double>::infinity();
  bool twist_friction_given = false;
};

// Parameters of a bond of cementation level `level` between grains of radii r1, r2 from one table
// row (YADE CohFrictMat meaning: k_n = 2 E R1 R2 / (R1 + R2), k_s = ratio k_n,
// a_n = C_n min(R)^2, a_s = C_s min(R)^2, k_r = beta k_s R1 R2, plastic moment eta min(R) |F_n|).
BondParameters bond_parameters_from_row(const BondTableRow& row, double r1, double r2,
                                        const BondLawOptions& options);

// With strength_weibull_modulus > 0: every strength of the bond {a, b} times its factor (drawn
// from `seed` and the pair); the stiffnesses stay (bonds/strength_spread.hpp).
void spread_bond_strengths(BondParameters& p, const BondLawOptions& options, std::uint64_t seed,
                           ParticleId a, ParticleId b);

}  // namespace micpdem
