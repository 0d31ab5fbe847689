#pragma once
#include <filesystem>
#include <vector>

namespace micpdem {

struct PlotCommandOptions {
  std::filesystem::path folder;                    // a result folder of `micpdem run`
  std::vector<std::filesystem::path> experiments;  // curves or peak tables to overlay
  int width = 1000, height = 700;                  // PNG pixels
  bool svg = true;
};

// `micpdem plot`: the plots of a result folder (docs/plots.md). Returns the exit code: 0 when the
// scripts were written (also when gnuplot is missing, with a warning), 2 on bad input (no folder,
// nothing to plot, a bad experiment file), 1 when gnuplot failed.
int plot_command(const PlotCommandOptions& options);

// For the end of `micpdem run`: the same plots with default options; warnings go to stderr, one
// line each, and never fail the run.
void plot_results_after_run(const std::filesystem::path& result_dir);

}  // namespace micpdem
