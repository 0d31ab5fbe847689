#include "unitcell/geometry.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace micpdem::unitcell {

double bridge_volume(double grain_radius, double gap, double bridge_radius) {
  const double r = grain_radius, a = bridge_radius;
  // The cylinder of radius a between the centres (height 2R + g) minus, per sphere, the part of
  // its inner hemisphere inside the cylinder: integral of 2 pi r sqrt(R^2 - r^2) over r < a.
  const double integral_of_sqrt = (2.0 / 3.0) * (r * r * r - std::pow(r * r - a * a, 1.5));
  return M_PI * a * a * (gap + 2.0 * r) - 2.0 * M_PI * integral_of_sqrt;
}

double bridge_radius_ratio(double level_percent, const LevelMappingConfig& config,
                           double gap_ratio) {
  if (!(level_percent >= 0.0 && level_percent <= 100.0)) {
    throw std::invalid_argument("cementation level must be in [0, 100] %");
  }
  const double filled = level_percent / 100.0 * config.bridging_fraction;
  double alpha = 0.0;
  switch (config.mapping) {
    case LevelMapping::kRadiusFraction:
      alpha = level_percent / 100.0;
      break;
    case LevelMapping::kPoreVolume: {
      // V(alpha) is increasing: invert by bisection (it has no closed-form inverse with g > 0).
      const double full = bridge_volume(1.0, gap_ratio, 1.0);
      double lo = 0.0, hi = 1.0;
      for (int i = 0; i < 200; ++i) {
        const double mid = 0.5 * (lo + hi);
        (bridge_volume(1.0, gap_ratio, mid) < filled * full ? lo : hi) = mid;
      }
      alpha = 0.5 * (lo + hi);
      break;
    }
    case LevelMapping::kDvorkinContact: {
      // Dvorkin, Nur & Yin (1994) scheme 1: alpha = 2 [S / (3 n (1 - phi0))]^(1/4), S the cement
      // volume per unit bulk volume (here level * bridging fraction * phi0).
      const double cement_fraction = filled * config.porosity;
      alpha = 2.0 * std::pow(cement_fraction /
                                 (3.0 * config.coordination_number * (1.0 - config.porosity)),
                             0.25);
      break;
    }
  }
  return std::min(alpha, config.max_bridge_radius_ratio);
}

std::string to_string(LevelMapping mapping) {
  switch (mapping) {
    case LevelMapping::kRadiusFraction:
      return "radius_fraction";
    case LevelMapping::kPoreVolume:
      return "pore_volume";
    case LevelMapping::kDvorkinContact:
      return "dvorkin_contact";
  }
  return "?";
}

}  // namespace micpdem::unitcell
