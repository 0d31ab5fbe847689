#pragma once
#include <filesystem>
#include <string>
#include <toml++/toml.h>
#include <vector>

#include "io/scenario.hpp"

namespace micpdem {

// One `--set KEY=VALUE` of the command line: a scenario key path (the [sweep] syntax,
// e.g. cementation.level or material.sand.friction_angle_deg) and its value as written.
struct KeyOverride {
  std::string path;
  std::string value_text;  // a TOML value (50, 3e5, "triad", [1, 2]); bare words are strings
};

// Splits "KEY=VALUE" arguments. Throws InputError naming the argument when one has no '=' or an
// empty key.
std::vector<KeyOverride> parse_key_overrides(const std::vector<std::string>& arguments);

// The parsed TOML of `file` with every override set (in order). Throws InputError as below.
toml::table scenario_table_with_overrides(const std::filesystem::path& file,
                                          const std::vector<KeyOverride>& overrides);

// Loads `file` as load_scenario() does with every override set first (in order; a later one wins).
// Errors name the file and, for an override that cannot be applied, the --set argument.
Scenario load_scenario_with_overrides(const std::filesystem::path& file,
                                      const std::vector<KeyOverride>& overrides);

// load_scenario() of a parsed TOML table; `file` names it and its folder resolves relative paths.
Scenario load_scenario_table(const toml::table& root, const std::filesystem::path& file);

}  // namespace micpdem
