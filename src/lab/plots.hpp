#pragma once
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace micpdem {

// Plots of results, drawn by gnuplot (an external program, Debian package gnuplot-nox). For every
// plot a gnuplot script STEM.gp is written next to the data it reads, so that a user can edit it
// and run `gnuplot STEM.gp` in that folder again; micpdem runs the same script to make STEM.png
// (and STEM.svg). Without gnuplot the scripts are still written and a warning says so.

// An experimental data set drawn over a simulated stress-strain curve. Its kind is read from the
// file: a header row naming the columns peak_stress_kpa and strain_at_peak_percent (the shared
// data tables, e.g. triaxial_experiments.csv) gives peak markers; otherwise the file holds a curve
// of two numeric columns, axial strain [-] and stress [Pa], with optional '#' comment lines and an
// optional header row.
struct ExperimentData {
  enum class Kind { kCurve, kPeaks };
  Kind kind = Kind::kCurve;
  std::filesystem::path file;  // absolute, so that a script run in the result folder finds it
  bool has_header = false;     // kCurve: the first non-comment line is a header row
  // kPeaks: 1-based column numbers; label_column 0 when there is no cementation_percent column.
  int strain_column = 1, stress_column = 2, label_column = 0;
  int confining_column = 0;  // kPeaks: confining_kpa, 0 when absent
  // kCurve: the level it declares ("# cementation_percent = 35"); a result at another level
  // leaves it out.
  std::optional<double> level;
  std::size_t rows = 0;  // data rows
  std::vector<double> row_levels, row_confining;  // kPeaks: per row (NaN without the column)
};

// Reads and classifies an experiment file. Throws InputError (one line naming the file and what
// is valid) when it is missing or has no usable row.
ExperimentData read_experiment(const std::filesystem::path& file);

struct PlotOptions {
  std::vector<ExperimentData> experiments;  // overlaid on the stress-strain plots
  int width = 1000, height = 700;           // pixels of the PNG; the SVG has the same size
  bool svg = true;                          // also write STEM.svg
  std::string gnuplot = "gnuplot";          // program name (looked up in PATH) or path
};

struct PlotReport {
  std::vector<std::filesystem::path> scripts;  // .gp files written
  std::vector<std::filesystem::path> images;   // .png / .svg files made
  std::vector<std::string> warnings;           // one line each, without a "warning: " prefix
  bool gnuplot_missing = false;
};

// A plot before it becomes a script: `setup` lines run once (variables naming the data columns),
// `body` is drawn once per output format.
struct PlotScript {
  std::string stem;         // file names: STEM.gp, STEM.png, STEM.svg
  std::string description;  // first comment line of the script
  std::string setup;
  std::string body;
};

// The full gnuplot text of a plot: comments, the output name (the variable output_stem, default
// STEM, which micpdem overrides to write a temporary file first), the CSV separator, `setup`, and
// a loop over the formats (pngcairo, svg) that draws `body` into OUTPUT_STEM.FORMAT.
std::string gnuplot_script_text(const PlotScript& plot, const PlotOptions& options);

// Writes STEM.gp into `folder` (atomically) and, when gnuplot is found, runs it there; the images
// are written under temporary names and renamed when complete. Adds to `report`; never throws for
// a gnuplot problem (that is a warning), only when the script cannot be written.
void render_plot(const std::filesystem::path& folder, const PlotScript& plot,
                 const PlotOptions& options, PlotReport& report);

// A string literal for a gnuplot script (single quotes; a quote inside is doubled).
std::string gnuplot_string(const std::string& text);

// The plot scripts for the result files present in `result_dir`: compression.csv, triaxial.csv,
// heap_profile.csv, slump_profile.csv, history.csv (titles from summary.json when present). A file
// that lacks a column it needs, or has no data row, is skipped with a warning.
std::vector<PlotScript> result_plot_scripts(const std::filesystem::path& result_dir,
                                            const PlotOptions& options, PlotReport& report);

// result_plot_scripts() + render_plot() for each: the plots of one result folder.
PlotReport write_result_plots(const std::filesystem::path& result_dir, const PlotOptions& options);

// Seed bands (src/lab/ensemble.hpp): for the seed ensembles of a sweep folder (sweep.json) or of a
// calibration's best point (calibration.json, best/EXPERIMENT/seed_N/), per curve that the runs
// have (compression.csv, triaxial.csv, heap/slump profiles): seed_band_CURVE.csv (the curves
// resampled on the strain or radius range every run reached: mean, sample sd, min, max) and
// seed_band_CURVE.png/.svg, the mean with the min-max envelope shaded. In the sweep folder, or in
// best/EXPERIMENT/ for a calibration. An empty report when there is no ensemble.
PlotReport write_seed_band_plots(const std::filesystem::path& folder, const PlotOptions& options);

}  // namespace micpdem
