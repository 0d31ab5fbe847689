#include "materials/material.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace micpdem {

namespace {
double harmonic_mean_or_zero(double a, double b) {
  return (a > 0.0 && b > 0.0) ? 2.0 * a * b / (a + b) : 0.0;
}
}  // namespace

double damping_ratio_from_restitution(double restitution) {
  if (restitution >= 1.0) return 0.0;
  if (restitution <= 0.0) return 1.0;  // critically damped: the limit e -> 0
  const double log_e = std::log(restitution);
  return -log_e / std::sqrt(std::numbers::pi * std::numbers::pi + log_e * log_e);
}

MaterialTable::MaterialTable(std::vector<Material> materials) : materials_(std::move(materials)) {
  const std::size_t n = materials_.size();
  pairs_.resize(n * n);
  for (std::size_t a = 0; a < n; ++a) {
    for (std::size_t b = 0; b < n; ++b) {
      const Material& ma = materials_[a];
      const Material& mb = materials_[b];
      MaterialPair& p = pairs_[a * n + b];
      p.modulus_a = ma.contact_modulus;
      p.modulus_b = mb.contact_modulus;
      p.ratio_a = ma.stiffness_ratio;
      p.ratio_b = mb.stiffness_ratio;
      p.rolling_coefficient =
          harmonic_mean_or_zero(ma.rolling_stiffness_coefficient, mb.rolling_stiffness_coefficient);
      p.twist_coefficient =
          harmonic_mean_or_zero(ma.twist_stiffness_coefficient, mb.twist_stiffness_coefficient);
      p.friction_coefficient = std::tan(std::min(ma.friction_angle, mb.friction_angle));
      p.rolling_friction_a = ma.rolling_friction_coefficient;
      p.rolling_friction_b = mb.rolling_friction_coefficient;
      p.twist_friction_a = ma.twist_friction_coefficient;
      p.twist_friction_b = mb.twist_friction_coefficient;
      p.damping_ratio =
          damping_ratio_from_restitution(std::min(ma.normal_restitution, mb.normal_restitution));
    }
  }
}

}  // namespace micpdem
