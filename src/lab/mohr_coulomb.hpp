#pragma once
#include <filesystem>
#include <string>
#include <vector>

namespace micpdem {

// Mohr-Coulomb strength parameters from triaxial tests at several confining pressures
// (docs/mohr-coulomb.md). Compression positive; stresses in Pa, angles in radians.

// One test's peak, from the "triaxial" section of a result folder's summary.json.
struct TriaxialPeak {
  std::filesystem::path folder;
  double confining_pressure = 0;  // sigma_3, Pa
  double peak_deviator = 0;       // q = sigma_1 - sigma_3 at the peak, Pa
  bool peak_found = true;         // false: no peak before the end strain; the value at the end
  double axial_strain_at_peak = 0;
  double major_principal_stress() const { return confining_pressure + peak_deviator; }
};

// Reads DIR/summary.json's "triaxial" section: confining_pressure, peak_deviator (numbers),
// peak_found (boolean, default true), axial_strain_at_peak (optional). Throws InputError with one
// line naming the folder and the missing or bad key.
TriaxialPeak read_triaxial_peak(const std::filesystem::path& folder);

struct MohrCoulombFit {
  std::size_t tests = 0;
  double intercept = 0;       // a, Pa: sigma_1 = a + b sigma_3 (least squares)
  double slope = 0;           // b = (1 + sin phi) / (1 - sin phi)
  double r_squared = 1;       // of the sigma_1 fit; 1 for two tests (exact)
  double friction_angle = 0;  // phi = asin((b - 1) / (b + 1))
  double cohesion = 0;        // c = a (1 - sin phi) / (2 cos phi), Pa
  // The same failure line in p-q (triaxial compression, p = (sigma_1 + 2 sigma_3) / 3,
  // q = sigma_1 - sigma_3): q = q_intercept + pq_slope p, pq_slope = 6 sin phi / (3 - sin phi),
  // q_intercept = 6 c cos phi / (3 - sin phi).
  double pq_slope = 0;
  double q_intercept = 0;  // Pa
};

// Least-squares fit of sigma_1 = a + b sigma_3. Throws std::invalid_argument for fewer than two
// tests, sizes that differ, a non-finite value, all confining pressures equal, or b <= 0 (the
// strength does not rise with confinement: no friction angle).
MohrCoulombFit fit_mohr_coulomb(const std::vector<double>& confining_pressure,
                                const std::vector<double>& major_principal_stress);

}  // namespace micpdem
