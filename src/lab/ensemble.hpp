#pragma once
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace micpdem {

// Seed ensembles: result folders that differ only by their seed (the cases of a sweep over
// simulation.seed, the K seed runs of a calibration's best point, runs whose summary.json have the
// same scenario_without_seed_hash). DEM results scatter from path to path, so these are read as
// one result with a spread: curves resampled on a common grid, their mean and min-max envelope;
// numbers as mean +- sample standard deviation.

struct XYCurve {
  std::vector<double> x, y;
};

// Mean, sample standard deviation (NaN with fewer than two values), min, max of the finite values.
struct Statistics {
  double mean = 0, sd = 0, min = 0, max = 0;
  std::size_t n = 0;
};
Statistics statistics_of(const std::vector<double>& values);

// The curves resampled (linear interpolation, each curve sorted by x first, non-finite points
// left out) on `points` equally spaced x over the range every curve covers, so that every grid
// point has all members; empty when that range is empty or a curve has fewer than 2 points.
struct CurveBand {
  std::vector<double> x, mean, sd, min, max;
  std::size_t members = 0;
};
CurveBand curve_band(const std::vector<XYCurve>& curves, std::size_t points = 200);

// Two columns of a result CSV by header name without the unit ("axial_strain" matches
// "axial_strain [-]"); '#' lines skipped. nullopt when the file or a column is missing.
std::optional<XYCurve> read_xy_columns(const std::filesystem::path& csv, const std::string& x,
                                       const std::string& y);

// The curves an ensemble draws as bands, in result units (SI).
struct EnsembleCurve {
  std::string stem;            // compression, triaxial, triaxial_volumetric, heap, slump
  std::string file;            // result CSV
  std::string x_column, y_column;
  std::string title, x_label, y_label;  // axes in display units
  double x_scale = 1, y_scale = 1;      // display = SI x scale
  bool stress = false;                  // a stress-strain curve (experiments go on it)
};
const std::vector<EnsembleCurve>& ensemble_curves();

struct Ensemble {
  std::string label;  // what the members share, e.g. "bonds.normal_cohesion = 1e5" or "ucs"
  std::vector<std::filesystem::path> runs;  // completed result folders (summary.json)
  std::vector<std::int64_t> seeds;          // their seeds, in the same order
};

// The ensembles of a sweep folder (sweep.json): completed cases grouped by their values of every
// key but simulation.seed; none when the seed is not swept. Only ensembles of 2 or more runs.
std::vector<Ensemble> sweep_seed_ensembles(const std::filesystem::path& sweep_dir);

// The ensembles of a calibration folder: best/EXPERIMENT/seed_N/ (one per experiment run at two
// or more seeds).
std::vector<Ensemble> calibration_seed_ensembles(const std::filesystem::path& calibration_dir);

// Result folders (summary.json) grouped by scenario_without_seed_hash, in the order given; only
// groups of 2 or more with distinct seeds.
std::vector<Ensemble> result_seed_ensembles(const std::vector<std::filesystem::path>& folders);

// The cementation level (%) a result stands for (summary.json "cementation"."level"), nullopt
// when it has none (binary and graded samples, explicit bond parameters, older results).
std::optional<double> result_cementation_level(const std::filesystem::path& result_dir);
// Its confining pressure (Pa, summary.json "triaxial"."confining_pressure"), when a triaxial run.
std::optional<double> result_confining_pressure(const std::filesystem::path& result_dir);

// Whether an experiment row at `row_level` % (and `row_confining` Pa, NaN when the table has no
// such column) belongs to a result at `level` (and `confining`): levels within 0.5 %, pressures
// within 1 %; a missing result value matches every row.
bool experiment_row_matches(double row_level, double row_confining, std::optional<double> level,
                            std::optional<double> confining);

// The level a curve file declares in a comment line "# cementation_percent = 35" (or ": 35"), so
// that files of several levels can all be given and each result shows its own; nullopt without.
std::optional<double> curve_file_level(const std::filesystem::path& file);

}  // namespace micpdem
