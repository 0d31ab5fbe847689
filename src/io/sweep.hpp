#pragma once
#include <toml++/toml.h>

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace micpdem {

// Parametric sweeps (docs/sweep.md): a scenario with a [sweep] table that maps key paths to lists
// of values. Every combination of the values is one case: the scenario with those values set and
// [sweep] removed, written as a scenario file of its own and run by `micpdem run`.

// The most cases a sweep may have (a case is a folder, a scenario check and a child run).
inline constexpr std::size_t kMaxSweepCases = 10000;

// One swept key: "material.0.friction_angle_deg" = [15, 25, 35].
struct SweepParameter {
  std::string path;  // dotted key path as written in [sweep]
  toml::array values;
};

struct SweepPlan {
  std::filesystem::path file;  // the sweep scenario
  // The scenario without [sweep]; the keys that name files are made absolute (relative to the
  // sweep scenario's folder), so that a case file anywhere finds them.
  toml::table base;
  std::vector<SweepParameter> parameters;       // in the order written; the first varies slowest
  std::vector<std::vector<std::size_t>> cases;  // value index per parameter, in case order
};

// Sets `value` at the dotted key path `path` in `root`. A segment names a table key; on an
// array, a segment is a 0-based index or, on an array of tables, the `name` of one of them
// (material.sand.friction_angle_deg). Missing tables on the way are created; the last segment is
// inserted or replaced; it must not name a table or an array of tables. Throws
// std::invalid_argument with a message (without the file) when the path cannot be followed.
void set_key_path(toml::table& root, const std::string& path, const toml::node& value);

// Every combination of indices 0 <= i_k < sizes[k], the last index varying fastest (the order of
// a nested loop, lexicographic in the indices). Empty when `sizes` is empty or holds a 0.
std::vector<std::vector<std::size_t>> sweep_combinations(const std::vector<std::size_t>& sizes);

// Reads a sweep scenario and checks, before anything runs, that [sweep] is a table of non-empty
// value lists and that the scenario loads (load_scenario) with each value and with each
// combination. Throws InputError with one line naming the file, the key path, the value and
// what is valid.
SweepPlan load_sweep(const std::filesystem::path& file);

// The scenario of case `index` as TOML text, with a comment header naming the sweep and values.
std::string case_scenario_text(const SweepPlan& plan, std::size_t index);

// A value as TOML would write it (25, 0.4, "triad", [0, 0, -9.81]), for messages.
std::string toml_value_text(const toml::node& value);

// A value for a CSV cell: numbers and booleans as TOML writes them, strings without quotes,
// arrays as their elements separated by blanks; commas become ';' so the cell stays one cell.
std::string csv_value_text(const toml::node& value);

// Keys that load_scenario resolves against the scenario's folder (a row per key; add one when a
// new scenario key names a file).
inline const std::vector<std::string>& scenario_path_keys() {
  static const std::vector<std::string> keys = {"particles.*.file", "bonds.table",
                                                "cementation.table", "sample.distribution.file"};
  return keys;
}

// Loads `file` as `micpdem run` would: "" when it is valid, else the one-line error without the
// file's name (for checks of scenarios written to a temporary folder).
std::string scenario_load_error(const std::filesystem::path& file);

// Rewrites the relative paths of scenario_path_keys() in `root` as absolute paths in `folder`.
void make_scenario_paths_absolute(toml::table& root, const std::filesystem::path& folder);

}  // namespace micpdem
