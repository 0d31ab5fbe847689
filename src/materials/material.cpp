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

double clipped_dashpot_restitution(double zeta) {
  if (zeta <= 0.0) return 1.0;
  if (zeta < 1.0) {
    const double s = std::sqrt(1.0 - zeta * zeta);
    return std::exp(-zeta * (std::numbers::pi - 2.0 * std::asin(zeta)) / s);
  }
  if (zeta == 1.0) return std::exp(-2.0);
  // Over-damped: the same expression continued analytically (asin -> acosh).
  const double s = std::sqrt(zeta * zeta - 1.0);
  return std::exp(-2.0 * zeta * std::acosh(zeta) / s);
}

double damping_ratio_from_restitution(double restitution) {
  if (restitution >= 1.0) return 0.0;
  // The restitution falls monotonically from 1 (zeta = 0) towards 0 (zeta -> infinity): bisect.
  // 200 halvings of [0, 1e12] reach the double resolution of zeta.
  double low = 0.0, high = 1e12;
  for (int i = 0; i < 200 && high - low > 1e-15 * high; ++i) {
    const double mid = 0.5 * (low + high);
    (clipped_dashpot_restitution(mid) > restitution ? low : high) = mid;
  }
  return 0.5 * (low + high);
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
      p.hertz_mindlin = ma.contact_model == Material::ContactModel::kHertzMindlin &&
                        mb.contact_model == Material::ContactModel::kHertzMindlin;
      if (p.hertz_mindlin) {
        const double na = ma.poisson_ratio, nb = mb.poisson_ratio;
        p.effective_young_modulus =
            1.0 / ((1.0 - na * na) / ma.contact_modulus + (1.0 - nb * nb) / mb.contact_modulus);
        p.effective_shear_modulus = 1.0 / (2.0 * (2.0 - na) * (1.0 + na) / ma.contact_modulus +
                                           2.0 * (2.0 - nb) * (1.0 + nb) / mb.contact_modulus);
        const double e = std::min(ma.normal_restitution, mb.normal_restitution);
        const double log_e = std::log(e);
        p.hertz_damping_beta =
            e >= 1.0 ? 0.0 : log_e / std::sqrt(log_e * log_e + std::numbers::pi * std::numbers::pi);
      }
    }
  }
}

}  // namespace micpdem
