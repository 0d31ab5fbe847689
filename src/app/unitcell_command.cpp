#include "app/unitcell_command.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <mutex>

#include "app/process_settings.hpp"
#include "core/error.hpp"
#include "unitcell/config.hpp"
#include "unitcell/material.hpp"
#include "unitcell/pipeline.hpp"

namespace micpdem {

int unitcell_command(const UnitCellOptions& options) {
  unitcell::UnitCellConfig config;
  try {
    config = unitcell::load_unit_cell_config(options.config);
  } catch (const InputError& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 2;
  }
  prepare_process_for_unit_cell(options.threads, unitcell::uses_implicit_gradient(config.cement));
  // MICPDEM_UNITCELL_TRACE=1: one line per increment of every load case on stderr
  // (docs/unitcell.md).
  std::mutex trace_mutex;
  if (const char* trace = std::getenv("MICPDEM_UNITCELL_TRACE"); trace && std::string(trace) == "1") {
    config.load.trace = [&trace_mutex](const std::string& line) {
      const std::lock_guard<std::mutex> lock(trace_mutex);
      fmt::print(stderr, "{}\n", line);
    };
  }
  const auto start = std::chrono::steady_clock::now();
  try {
    auto say = [&](const std::string& line) {
      if (!options.quiet) fmt::print("{}\n", line);
      std::fflush(stdout);
    };
    const auto results = unitcell::run_levels(config, say);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    unitcell::write_outputs(config, results, options.out, seconds,
                            [](const std::string& w) { fmt::print(stderr, "warning: {}\n", w); });
    if (!options.quiet) {
      fmt::print(
          "{:.1f} s; results in {} (bond_params.csv, curves.csv, curves_*.png, "
          "summary.json)\n",
          seconds, options.out.string());
    }
  } catch (const InputError& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: unit cell failed: {}\n", e.what());
    return 1;
  }
  return 0;
}

}  // namespace micpdem
