#include "app/report_command.hpp"

#include <fmt/format.h>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "report/html_report.hpp"

namespace micpdem {

int report_command(const ReportOptions& options) {
  Report report;
  try {
    if (options.out.has_parent_path() && !std::filesystem::is_directory(options.out.parent_path())) {
      throw InputError(fmt::format("--out {}: the folder {} does not exist", options.out.string(),
                                   options.out.parent_path().string()));
    }
    report = build_report({options.folders, options.experiments});
  } catch (const InputError& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 2;
  }
  try {
    write_file_atomically(options.out, report.html);
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: writing {}: {}\n", options.out.string(), e.what());
    return 1;
  }
  for (const std::string& w : report.warnings) fmt::print(stderr, "warning: {}\n", w);
  fmt::print("report: {} ({} folder(s), {} KiB, self-contained)\n", options.out.string(),
             options.folders.size(), (report.html.size() + 1023) / 1024);
  return 0;
}

}  // namespace micpdem
