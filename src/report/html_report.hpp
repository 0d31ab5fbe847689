#pragma once
#include <filesystem>
#include <string>
#include <vector>

namespace micpdem {

// One self-contained HTML page (inline SVG plots and styles, no network) for result folders
// (summary.json), sweeps (sweep.json) and calibrations (calibration.json): each experiment's
// curve or profile with the laboratory data on top, model vs experiment with relative errors,
// the parameters used, and the run manifest.

struct ReportRequest {
  std::vector<std::filesystem::path> folders;
  // Laboratory data drawn over the results and compared in tables: curves (x, y in the result's
  // units), peak tables (peak_stress_kpa, strain_at_peak_percent) and heap tables (exp_theta_deg,
  // exp_eta), as docs/calibration.md describes.
  std::vector<std::filesystem::path> experiments;
};

struct Report {
  std::string html;
  std::vector<std::string> warnings;  // one line each
};

// Throws InputError (one line naming the folder or file and what is valid) when a folder holds
// none of summary.json, sweep.json, calibration.json, or an experiment file cannot be read.
Report build_report(const ReportRequest& request);

}  // namespace micpdem
