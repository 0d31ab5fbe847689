#include "io/overrides.hpp"

#include <fmt/format.h>

#include <stdexcept>

#include "core/error.hpp"
#include "io/sweep.hpp"
#include "io/toml_reader.hpp"

namespace micpdem {

std::vector<KeyOverride> parse_key_overrides(const std::vector<std::string>& arguments) {
  std::vector<KeyOverride> out;
  for (const std::string& a : arguments) {
    const std::size_t eq = a.find('=');
    if (eq == std::string::npos || eq == 0) {
      throw InputError(fmt::format(
          "--set '{}': must be KEY=VALUE with a scenario key path, e.g. cementation.level=50", a));
    }
    out.push_back({a.substr(0, eq), a.substr(eq + 1)});
  }
  return out;
}

namespace {

// The value as TOML reads it; text that is not a TOML value (a bare word) is taken as a string,
// so that --set cementation.model=homogeneous needs no shell quoting.
toml::table value_holder(const KeyOverride& o) {
  try {
    toml::table t = toml::parse("value = " + o.value_text);
    if (t.size() == 1 && t.contains("value")) return t;
  } catch (const toml::parse_error&) {
  }
  toml::table t;
  t.insert("value", o.value_text);
  return t;
}

}  // namespace

toml::table scenario_table_with_overrides(const std::filesystem::path& file,
                                          const std::vector<KeyOverride>& overrides) {
  toml::table root = parse_toml_file(file);
  for (const KeyOverride& o : overrides) {
    const toml::table holder = value_holder(o);
    try {
      set_key_path(root, o.path, *holder.get("value"));
    } catch (const std::invalid_argument& e) {
      throw InputError(fmt::format("{}: --set {}={}: the key path {}", file.string(), o.path,
                                   o.value_text, e.what()));
    }
  }
  return root;
}

Scenario load_scenario_with_overrides(const std::filesystem::path& file,
                                      const std::vector<KeyOverride>& overrides) {
  if (overrides.empty()) return load_scenario(file);
  return load_scenario_table(scenario_table_with_overrides(file, overrides), file);
}

}  // namespace micpdem
