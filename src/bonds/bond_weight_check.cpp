#include "bonds/bond_weight_check.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace micpdem {

BondWeightCheck check_bonds_against_weight(const ParticleStore& particles,
                                           const std::vector<ParticleId>& id_1,
                                           const std::vector<ParticleId>& id_2,
                                           const std::vector<BondParameters>& parameters,
                                           const Vec3& gravity, double threshold) {
  BondWeightCheck out;
  out.threshold = threshold;
  const double g = gravity.norm();
  if (id_1.empty() || g <= 0 || particles.size() == 0) return out;
  const Vec3 up = -gravity / g;
  double top = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < particles.size(); ++i) {
    if (!particles.fixed[i]) top = std::max(top, particles.position[i].dot(up));
  }
  std::vector<double> ratios;
  ratios.reserve(id_1.size());
  double surface_min = std::numeric_limits<double>::infinity();
  for (std::size_t b = 0; b < id_1.size(); ++b) {
    const std::uint32_t i = particles.index_of(id_1[b]);
    const std::uint32_t j = particles.index_of(id_2[b]);
    const std::uint32_t light = particles.mass[i] <= particles.mass[j] ? i : j;
    const double weight = particles.mass[light] * g;
    if (!(weight > 0)) continue;
    const double strength = std::min(parameters[b].normal_adhesion, parameters[b].shear_adhesion);
    const double depth =
        std::max(0.0, top - 0.5 * (particles.position[i] + particles.position[j]).dot(up));
    const double stacked = std::max(1.0, depth / (2.0 * particles.radius[light]));
    ratios.push_back(strength / (weight * stacked));
    surface_min = std::min(surface_min, strength / weight);
  }
  if (ratios.empty()) return out;
  out.bonds = ratios.size();
  out.weak = static_cast<std::size_t>(
      std::count_if(ratios.begin(), ratios.end(), [&](double r) { return r < threshold; }));
  out.min_ratio = *std::min_element(ratios.begin(), ratios.end());
  const auto middle = ratios.begin() + static_cast<std::ptrdiff_t>(ratios.size() / 2);
  std::nth_element(ratios.begin(), middle, ratios.end());
  out.median_ratio = *middle;
  out.surface_min_ratio = surface_min;
  return out;
}

}  // namespace micpdem
