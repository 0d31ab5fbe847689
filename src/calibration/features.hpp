#pragma once
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "calibration/calibration_config.hpp"

namespace micpdem {

// Features of result folders (what `micpdem run` wrote), and the misfit of a point.

// A result CSV by column: names without their unit ("axial_strain [-]" -> "axial_strain").
struct ResultTable {
  std::vector<std::string> names;
  std::vector<std::vector<double>> columns;
  const std::vector<double>* column(const std::string& name) const;
};

// Throws std::runtime_error when the file is missing or has no data row.
ResultTable read_result_table(const std::filesystem::path& file);

// The number at a dotted path of summary.json; throws std::runtime_error naming the path.
double summary_number(const nlohmann::json& summary, const std::string& path);

// y(x) by linear interpolation of points sorted by x; outside [x_0, x_n] the end value (a test
// that stopped early holds its last value).
double interpolate(const std::vector<double>& x, const std::vector<double>& y, double at);

// The first part of x that rises (a test's loading branch), so that interpolation is defined.
void rising_part(std::vector<double>& x, std::vector<double>& y);

// `points` values of x evenly spaced over [lower, upper].
std::vector<double> resample_positions(double lower, double upper, int points);

// What one run gives a target: a number (kSummary, kCurvePoint) or the model's curve at
// resample_positions() (kCurve). Throws std::runtime_error when the folder lacks it.
std::vector<double> run_target_values(const Target& target, const std::filesystem::path& run);

// One target at one parameter point, over the seeds: `value` is the mean feature, or for a curve
// the RMS misfit (in tolerances) of the seed-mean curve; `standard_error` is sd / sqrt(K) over
// the seeds (0 for one seed).
struct TargetResult {
  double value = 0;
  double standard_error = 0;
};

TargetResult combine_seeds(const Target& target, const std::vector<std::vector<double>>& per_seed);

// The target's misfit in tolerances: (value - measured) / tolerance, or the curve's RMS misfit.
double target_misfit(const Target& target, double value);

// The objective: the weighted mean of the squared misfits.
double objective(const CalibrationPlan& plan, const std::vector<TargetResult>& targets);

}  // namespace micpdem
