#include "lab/stress_strain.hpp"

namespace micpdem {

CurveFeatures curve_features(const std::vector<double>& strain, const std::vector<double>& stress) {
  CurveFeatures f;
  if (stress.empty() || strain.size() != stress.size()) return f;
  for (std::size_t k = 0; k < stress.size(); ++k) {
    if (stress[k] > stress[f.peak_index]) f.peak_index = k;
  }
  f.peak_stress = stress[f.peak_index];
  f.strain_at_peak = strain[f.peak_index];
  f.peak_found = stress.back() < 0.95 * f.peak_stress;
  // Initial stiffness: least squares through the rising branch up to 30 % of the peak.
  double sxx = 0, sxy = 0, sx = 0, sy = 0;
  std::size_t n = 0;
  for (std::size_t k = 0; k <= f.peak_index; ++k) {
    if (stress[k] > 0.3 * f.peak_stress) break;
    sx += strain[k];
    sy += stress[k];
    sxx += strain[k] * strain[k];
    sxy += strain[k] * stress[k];
    ++n;
  }
  const double denominator = static_cast<double>(n) * sxx - sx * sx;
  if (n >= 2 && denominator > 0) {
    f.initial_stiffness = (static_cast<double>(n) * sxy - sx * sy) / denominator;
  }
  for (std::size_t k = 0; k <= f.peak_index; ++k) {
    if (stress[k] >= 0.5 * f.peak_stress) {
      f.e50 = strain[k] > 0 ? stress[k] / strain[k] : 0.0;
      break;
    }
  }
  return f;
}

}  // namespace micpdem
