#pragma once
#include <toml++/toml.h>

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "calibration/calibration_config.hpp"

namespace micpdem {

// How much a run writes: an evaluation needs only summary.json and the CSVs, the best point's
// runs keep what the base scenario asks for.
enum class RunOutputs { kLean, kAsScenario };

// The scenario of experiment `experiment` at the parameter values `values` (one per
// plan.parameters) and `seed` (none: the scenario's own): the base scenario with the values set
// at their key paths and, for table multipliers, a scaled copy of the table written into
// `folder` (created) and named by the key. Throws std::runtime_error when a table cannot be
// read or written, std::invalid_argument when a key path cannot be followed.
toml::table evaluation_scenario(const CalibrationPlan& plan, std::size_t experiment,
                                const std::vector<double>& values,
                                std::optional<std::int64_t> seed,
                                const std::filesystem::path& folder, RunOutputs outputs);

// The scenario as TOML text with a header comment.
std::string evaluation_scenario_text(const toml::table& scenario, const std::string& header);

// A level table CSV with the named columns multiplied by `factor`: comment lines and the header
// kept, the other cells as written. Throws std::invalid_argument naming a missing column.
std::string scaled_table_text(const std::string& table_text,
                              const std::vector<std::string>& columns, double factor);

}  // namespace micpdem
