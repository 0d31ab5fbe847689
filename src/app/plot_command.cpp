#include "app/plot_command.hpp"

#include <fmt/format.h>

#include "core/error.hpp"
#include "lab/plots.hpp"

namespace micpdem {

namespace {

void print_report(const PlotReport& report) {
  for (const std::string& w : report.warnings) fmt::print(stderr, "warning: {}\n", w);
  if (!report.images.empty()) {
    std::string names;
    for (const auto& image : report.images) {
      names += (names.empty() ? "" : ", ") + image.filename().string();
    }
    fmt::print("plots: {} ({})\n", report.images.front().parent_path().string(), names);
  }
}

}  // namespace

int plot_command(const PlotCommandOptions& options) {
  PlotOptions plot;
  plot.width = options.width;
  plot.height = options.height;
  plot.svg = options.svg;
  try {
    if (!std::filesystem::is_directory(options.folder)) {
      throw InputError(fmt::format("{}: not a folder: give the --out folder of a micpdem run",
                                   options.folder.string()));
    }
    if (options.width < 100 || options.height < 100 || options.width > 10000 ||
        options.height > 10000) {
      throw InputError(fmt::format("--width {} --height {}: must be pixels in [100, 10000]",
                                   options.width, options.height));
    }
    for (const auto& file : options.experiments) plot.experiments.push_back(read_experiment(file));
  } catch (const InputError& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 2;
  }
  PlotReport report;
  // A sweep or calibration folder: the seed bands of its ensembles (cases that differ only by
  // their seed, the seed runs of the best point).
  const bool ensembles = std::filesystem::is_regular_file(options.folder / "sweep.json") ||
                         std::filesystem::is_regular_file(options.folder / "calibration.json");
  try {
    report = ensembles ? write_seed_band_plots(options.folder, plot)
                       : write_result_plots(options.folder, plot);
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: writing plots in {}: {}\n", options.folder.string(), e.what());
    return 1;
  }
  if (report.scripts.empty() && ensembles) {
    for (const std::string& w : report.warnings) fmt::print(stderr, "warning: {}\n", w);
    fmt::print(stderr,
               "error: {}: nothing to plot: a sweep or calibration folder is plotted as seed "
               "bands, which need cases that differ only by simulation.seed (or calibration "
               "seeds) with compression.csv, triaxial.csv, heap_profile.csv or "
               "slump_profile.csv; plot a case folder for its own plots\n",
               options.folder.string());
    return 2;
  }
  if (report.scripts.empty()) {
    for (const std::string& w : report.warnings) fmt::print(stderr, "warning: {}\n", w);
    fmt::print(stderr,
               "error: {}: nothing to plot: needs compression.csv, triaxial.csv, heap_profile.csv, "
               "slump_profile.csv or history.csv\n",
               options.folder.string());
    return 2;
  }
  print_report(report);
  const bool failed = !report.gnuplot_missing && report.images.empty();
  return failed ? 1 : 0;
}

void plot_results_after_run(const std::filesystem::path& result_dir) {
  try {
    print_report(write_result_plots(result_dir, PlotOptions{}));
  } catch (const std::exception& e) {
    fmt::print(stderr, "warning: plots in {}: {}\n", result_dir.string(), e.what());
  }
}

}  // namespace micpdem
