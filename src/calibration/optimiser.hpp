#pragma once
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "calibration/calibration_config.hpp"
#include "calibration/features.hpp"

namespace micpdem {

// One parameter point: asked by the optimiser, answered by an evaluator (the calibrate command
// runs the experiments x seeds as child `micpdem run` processes), logged in evaluations.csv.
struct PointEvaluation {
  std::size_t index = 0;           // row in evaluations.csv
  std::string phase;               // start | design | local | sensitivity
  std::vector<double> parameters;  // physical values, one per plan.parameters
  bool ok = false;
  std::vector<TargetResult> targets;  // one per plan.targets (when ok)
  double objective = 0;               // when ok
  std::vector<std::int64_t> seeds;
  double wall_seconds = 0;
  std::string error;  // when not ok (not kept in the log)
};

struct PointRequest {
  std::vector<double> parameters;
  std::string phase;
};

// Evaluates points that are not in the log yet; returns one PointEvaluation per request, in order
// (index set by the evaluator).
using BatchEvaluator = std::function<std::vector<PointEvaluation>(const std::vector<PointRequest>&)>;

// evaluations.csv: a comment, a header naming the parameters and targets, one row per point.
std::string evaluation_log_header(const CalibrationPlan& plan);
std::string evaluation_log_row(const CalibrationPlan& plan, const PointEvaluation& e);
// Reads a log written for `plan`. A last row cut short (a killed run) is ignored. Throws
// InputError when the header is not the plan's (another calibration wrote it).
std::vector<PointEvaluation> read_evaluation_log(const CalibrationPlan& plan,
                                                 const std::filesystem::path& file);

// n points of a Latin hypercube in [0, 1]^d, from a seeded generator of its own (the same points
// on every platform).
std::vector<std::vector<double>> latin_hypercube(std::size_t n, std::size_t d, std::uint64_t seed);

struct Sensitivity {
  std::string parameter;
  double step_lower = 0, step_upper = 0;          // the parameter's values of the two points
  std::vector<double> d_target;                   // d target value / d parameter (per target)
  std::vector<double> elasticity;                 // (d F / F) / (d p / p), NaN where F or p is 0
  double d_objective = 0;
  bool ok = false;
};

struct CalibrationOutcome {
  std::vector<PointEvaluation> evaluations;  // every point asked, in the order asked
  std::optional<PointEvaluation> best;
  std::vector<Sensitivity> sensitivities;
  // Standard errors of the fitted values: from the seed scatter of the features at the optimum
  // (none with one seed) and from the targets' tolerances, by linearisation (J^T W J)^-1.
  std::vector<std::optional<double>> seed_standard_error, tolerance_standard_error;
  std::size_t new_evaluations = 0, logged_evaluations = 0;
  std::string stop_reason;
  std::string local_result;  // NLopt's result code, as text
};

// Thrown by an evaluator when SIGINT / SIGTERM stopped its runs (src/core/stop_signals.hpp):
// run_calibration passes it on, without evaluating anything more, so that the command can say
// where to resume. Not a std::exception, so that no catch-all on the way takes it for a failure.
struct CalibrationInterrupted {
  int signal_number = 0;
};

struct DriverCallbacks {
  BatchEvaluator evaluate;
  std::function<void(const PointEvaluation&)> on_logged;  // a point answered from the log
  std::function<bool()> out_of_time;                      // the wall-time budget is spent
};

// The planned number of points: start + design + local budget + 2 per parameter.
std::size_t planned_evaluations(const CalibrationPlan& plan);

// Start point, Latin hypercube design, local method (NLopt BOBYQA or Sbplx in [0, 1]^d) from the
// best point so far, then one-at-a-time sensitivities around the best. Points found in `logged`
// (by exact parameter values) are not evaluated again.
CalibrationOutcome run_calibration(const CalibrationPlan& plan,
                                   const std::vector<PointEvaluation>& logged,
                                   const DriverCallbacks& callbacks);

}  // namespace micpdem
