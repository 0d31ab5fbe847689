#pragma once
#include <toml++/toml.h>

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace micpdem {

// A calibration file (docs/calibration.md): base scenarios (one per experiment), free parameters
// (scenario key paths, ties, level-table column multipliers), targets (features of the results
// and whole curves against experimental CSVs) and the optimiser's budgets.

enum class ParameterScale { kLinear, kLog };

// "All normal cohesions x s": the value multiplies whole columns of the level table that the
// scenario key `key` names; the scaled copy is written next to the evaluation's scenario.
struct TableMultiplier {
  std::string key = "bonds.table";
  std::vector<std::string> columns;
};

struct FreeParameter {
  std::string name;
  std::vector<std::string> keys;            // the value is set at every key path (a tie)
  std::optional<TableMultiplier> table;     // or it multiplies table columns
  std::vector<std::string> experiments;     // experiments it applies to; empty: all
  double lower = 0, upper = 0;              // bounds, in the parameter's unit
  ParameterScale scale = ParameterScale::kLinear;
  std::optional<double> start;              // a first point, evaluated before the design
};

struct Experiment {
  std::string name;
  std::filesystem::path scenario;  // absolute
  toml::table base;                // the scenario, file keys made absolute
};

enum class TargetKind {
  kSummary,     // a number of summary.json, by its dotted path (compression.peak_stress)
  kCurvePoint,  // y of a result CSV interpolated at x = at (volumetric strain at 5 % axial)
  kCurve,       // a result curve against an experimental curve over a range of x
};

struct Target {
  std::string name;
  std::string experiment;
  TargetKind kind = TargetKind::kSummary;
  std::string feature;                // kSummary: dotted path in summary.json
  std::string csv, x_column, y_column;  // kCurvePoint, kCurve: result CSV and its column names
  double at = 0;                      // kCurvePoint
  double value = 0;                   // kSummary, kCurvePoint: the measured value
  // The experimental scatter, in the unit of the value (of y for a curve): the misfit is
  // (model - measured) / tolerance.
  double tolerance = 0;
  double weight = 1;
  // kCurve: the experimental curve, columns 1-based, scaled into the result CSV's units.
  std::filesystem::path data;
  int data_x_column = 1, data_y_column = 2;
  double data_x_scale = 1, data_y_scale = 1;
  double range_lower = 0, range_upper = 0;
  int points = 40;
  std::vector<double> data_x, data_y;  // read and scaled, sorted by x
};

struct CalibrationSettings {
  std::string name;
  std::string seed_key = "simulation.seed";
  std::vector<std::int64_t> seeds;  // each evaluation runs every seed and uses the mean
  int design_points = 0;            // Latin hypercube points after the start point
  std::uint64_t design_seed = 1;
  std::string local_method = "bobyqa";  // bobyqa | sbplx | none
  int max_evaluations = 40;             // design + local points (sensitivities come on top)
  double max_wall_seconds = 0;          // 0: no limit
  double parameter_tolerance = 1e-3;    // local method: step in the [0, 1] parameter space
  double initial_step = 0.15;           // local method: first step in the [0, 1] space
  double sensitivity_step = 0.02;       // +- step in the [0, 1] space
  bool keep_runs = true;                // keep every evaluation's result folders
};

struct CalibrationPlan {
  std::filesystem::path file;
  CalibrationSettings settings;
  std::vector<Experiment> experiments;
  std::vector<FreeParameter> parameters;
  std::vector<Target> targets;
};

// Reads and checks a calibration file: every key known, every value valid, every base scenario
// loadable with the parameters at their bounds. Throws InputError with one line naming the file,
// the key, the value and what is valid.
CalibrationPlan load_calibration(const std::filesystem::path& file);

// The parameter's value at u in [0, 1] (linear or logarithmic between the bounds), and back.
double parameter_value(const FreeParameter& p, double u);
double parameter_unit(const FreeParameter& p, double value);

// Index of the experiment called `name` in plan.experiments.
std::size_t experiment_index(const CalibrationPlan& plan, const std::string& name);

}  // namespace micpdem
