#include "lab/mohr_coulomb.hpp"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "core/error.hpp"

namespace micpdem {

TriaxialPeak read_triaxial_peak(const std::filesystem::path& folder) {
  const std::filesystem::path file = folder / "summary.json";
  std::ifstream in(file);
  if (!in) {
    throw InputError(
        fmt::format("{}: no summary.json: give the --out folders of triaxial runs "
                    "(micpdem run with a [triaxial] table)",
                    folder.string()));
  }
  nlohmann::json summary;
  try {
    summary = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(fmt::format("{}: not valid JSON: {}", file.string(), e.what()));
  }
  if (!summary.is_object() || !summary.contains("triaxial") || !summary["triaxial"].is_object()) {
    throw InputError(
        fmt::format("{}: no key 'triaxial': not the result of a triaxial test", file.string()));
  }
  const nlohmann::json& t = summary["triaxial"];
  const auto number = [&](const char* key) {
    if (!t.contains(key) || !t[key].is_number() || !std::isfinite(t[key].get<double>())) {
      throw InputError(fmt::format("{}: key 'triaxial.{}' = {}: must be a finite number (Pa)",
                                   file.string(), key,
                                   t.contains(key) ? t[key].dump() : "missing"));
    }
    return t[key].get<double>();
  };
  TriaxialPeak p;
  p.folder = folder;
  p.confining_pressure = number("confining_pressure");
  p.peak_deviator = number("peak_deviator");
  if (t.contains("peak_found")) {
    if (!t["peak_found"].is_boolean()) {
      throw InputError(fmt::format("{}: key 'triaxial.peak_found' = {}: must be true or false",
                                   file.string(), t["peak_found"].dump()));
    }
    p.peak_found = t["peak_found"].get<bool>();
  }
  if (t.contains("axial_strain_at_peak") && t["axial_strain_at_peak"].is_number()) {
    p.axial_strain_at_peak = t["axial_strain_at_peak"].get<double>();
  }
  return p;
}

MohrCoulombFit fit_mohr_coulomb(const std::vector<double>& confining_pressure,
                                const std::vector<double>& major_principal_stress) {
  const std::size_t n = confining_pressure.size();
  if (n != major_principal_stress.size()) {
    throw std::invalid_argument("fit_mohr_coulomb: as many sigma_1 as sigma_3 values needed");
  }
  if (n < 2) {
    throw std::invalid_argument(
        fmt::format("{} test(s): a Mohr-Coulomb fit needs at least two confining pressures", n));
  }
  double mean3 = 0, mean1 = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(confining_pressure[i]) || !std::isfinite(major_principal_stress[i])) {
      throw std::invalid_argument("fit_mohr_coulomb: a stress is not finite");
    }
    mean3 += confining_pressure[i];
    mean1 += major_principal_stress[i];
  }
  mean3 /= static_cast<double>(n);
  mean1 /= static_cast<double>(n);
  // Centred sums: no cancellation when the pressures are large and close together.
  double s33 = 0, s31 = 0, s11 = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double d3 = confining_pressure[i] - mean3;
    const double d1 = major_principal_stress[i] - mean1;
    s33 += d3 * d3;
    s31 += d3 * d1;
    s11 += d1 * d1;
  }
  if (!(s33 > 0)) {
    throw std::invalid_argument(
        "all tests have the same confining pressure: a Mohr-Coulomb fit needs at least two "
        "different ones");
  }
  MohrCoulombFit f;
  f.tests = n;
  f.slope = s31 / s33;
  f.intercept = mean1 - f.slope * mean3;
  if (!(f.slope > 0)) {
    throw std::invalid_argument(fmt::format(
        "sigma_1 = {:.6g} Pa + {:.6g} sigma_3: the peak stress does not rise with the confining "
        "pressure, so there is no friction angle",
        f.intercept, f.slope));
  }
  double residual = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double r = major_principal_stress[i] - (f.intercept + f.slope * confining_pressure[i]);
    residual += r * r;
  }
  f.r_squared = n == 2 || s11 == 0 ? 1.0 : 1.0 - residual / s11;
  const double sin_phi = (f.slope - 1) / (f.slope + 1);
  f.friction_angle = std::asin(sin_phi);
  f.cohesion = f.intercept * (1 - sin_phi) / (2 * std::cos(f.friction_angle));
  // sigma_3 = (3 p - a) / (b + 2) on the line, so q = a + (b - 1) sigma_3 is linear in p.
  f.pq_slope = 3 * (f.slope - 1) / (f.slope + 2);
  f.q_intercept = 3 * f.intercept / (f.slope + 2);
  return f;
}

}  // namespace micpdem
