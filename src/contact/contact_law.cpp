#include "contact/contact_law.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace micpdem {

namespace {
// Two springs 2*a and 2*b in series (YADE's per-particle stiffness combination); 0 if either is 0.
double series(double a, double b) {
  return (a > 0.0 && b > 0.0) ? 2.0 * a * b / (a + b) : 0.0;
}
}  // namespace

ContactParameters make_contact_parameters(const MaterialPair& pair, double radius_1,
                                          double radius_2, double effective_mass,
                                          bool against_wall) {
  ContactParameters p;
  if (pair.hertz_mindlin) {
    const double r_eff = against_wall ? radius_1 : radius_1 * radius_2 / (radius_1 + radius_2);
    const double root = std::sqrt(r_eff);
    p.normal_stiffness = 4.0 / 3.0 * pair.effective_young_modulus * root;
    p.shear_stiffness = 8.0 * pair.effective_shear_modulus * root;
    p.friction_coefficient = pair.friction_coefficient;
    p.normal_damping = 2.0 * std::sqrt(5.0 / 6.0) * std::abs(pair.hertz_damping_beta) *
                       std::sqrt(2.0 * pair.effective_young_modulus * root * effective_mass);
    p.rolling_limit_length = std::numeric_limits<double>::infinity();
    p.twist_limit_length = std::numeric_limits<double>::infinity();
    return p;
  }
  const double er1 = pair.modulus_a * radius_1;
  const double er2 = pair.modulus_b * radius_2;
  p.normal_stiffness = series(er1, er2);
  p.shear_stiffness = series(er1 * pair.ratio_a, er2 * pair.ratio_b);
  p.friction_coefficient = pair.friction_coefficient;
  p.rolling_stiffness = radius_1 * radius_2 * p.shear_stiffness * pair.rolling_coefficient;
  p.twist_stiffness = radius_1 * radius_2 * p.shear_stiffness * pair.twist_coefficient;
  p.rolling_limit_length =
      std::min(pair.rolling_friction_a * radius_1, pair.rolling_friction_b * radius_2);
  p.twist_limit_length =
      std::min(pair.twist_friction_a * radius_1, pair.twist_friction_b * radius_2);
  p.normal_damping = 2.0 * pair.damping_ratio * std::sqrt(p.normal_stiffness * effective_mass);
  return p;
}

}  // namespace micpdem
