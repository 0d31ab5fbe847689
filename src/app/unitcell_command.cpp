#include "app/unitcell_command.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <chrono>
#include <cstdio>

#include "core/error.hpp"
#include "unitcell/config.hpp"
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
  omp_set_num_threads(options.threads);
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
