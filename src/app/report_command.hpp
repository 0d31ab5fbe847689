#pragma once
#include <filesystem>
#include <vector>

namespace micpdem {

struct ReportOptions {
  std::vector<std::filesystem::path> folders;      // result, sweep and calibration folders
  std::vector<std::filesystem::path> experiments;  // laboratory data (--experiment)
  std::filesystem::path out = "report.html";
};

// `micpdem report`: one self-contained HTML file. Returns 0, or 2 on bad input (nothing written),
// 1 when the file cannot be written.
int report_command(const ReportOptions& options);

}  // namespace micpdem
