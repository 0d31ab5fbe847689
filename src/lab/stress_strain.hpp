#pragma once
#include <cstddef>
#include <vector>

namespace micpdem {

// Headline numbers of a loading curve (stress vs strain, compression positive), as the
// laboratory reports them (model-spec section 6). Used by the UCS and triaxial tests.
struct CurveFeatures {
  std::size_t peak_index = 0;
  double peak_stress = 0, strain_at_peak = 0;
  bool peak_found = false;       // the stress fell below 95 % of its maximum after it
  double initial_stiffness = 0;  // Pa: least-squares slope over 0-30 % of the peak, rising branch
  double e50 = 0;                // Pa: secant modulus at the first point reaching 50 % of the peak
};

// `strain` and `stress` are the rows of the curve in loading order (equal sizes).
CurveFeatures curve_features(const std::vector<double>& strain, const std::vector<double>& stress);

}  // namespace micpdem
