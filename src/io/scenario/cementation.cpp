#include <fmt/format.h>

#include <cmath>

#include "core/error.hpp"
#include "io/scenario/sections.hpp"

namespace micpdem::scenario_sections {

namespace {

// model = "graded" with `groups = [[fraction, level], ...]` given in the scenario.
void read_cementation_groups(TableReader& r, CementationConfig& c) {
  const auto level_ok = [](double v) { return v >= 0.0 && v <= 100.0; };
  const toml::node* node = r.get("groups");
  const toml::array* groups = node->as_array();
  const std::string valid =
      "must be an array of [fraction, level %] pairs, fractions summing to at most 1";
  if (!groups || groups->empty()) r.fail("groups", describe(*node), valid);
  double total = 0;
  for (const toml::node& g : *groups) {
    const toml::array* pair = g.as_array();
    if (!pair || pair->size() != 2) r.fail("groups", describe(*node), valid);
    const auto value = [&](std::size_t k) {
      const toml::node& e = *pair->get(k);
      if (auto f = e.as_floating_point()) return f->get();
      if (auto i = e.as_integer()) return static_cast<double>(i->get());
      r.fail("groups", describe(*node), valid);
    };
    const CementationGroup group{value(0), value(1)};
    if (group.fraction <= 0 || group.fraction > 1 || !level_ok(group.level)) {
      r.fail("groups", describe(*node), valid);
    }
    total += group.fraction;
    c.groups.push_back(group);
  }
  if (total > 1.0 + 1e-9) r.fail("groups", describe(*node), valid);
  c.source = "graded: user groups";
}

}  // namespace

// [cementation]: how levels are spread over the grains.
CementationConfig read_cementation(const toml::table& t, const std::string& file,
                                   const std::filesystem::path& folder) {
  TableReader r(t, file, "[cementation]");
  CementationConfig c;
  using Model = CementationConfig::Model;
  c.model = r.choice("model", Model::kHomogeneous,
                     {{"homogeneous", Model::kHomogeneous},
                      {"binary", Model::kBinary},
                      {"graded", Model::kGraded}});
  const auto level_ok = [](double v) { return v >= 0.0 && v <= 100.0; };
  const std::string level_valid = "must be a level in [0, 100] (% of the pore space)";
  if (c.model == Model::kHomogeneous) {
    c.level = r.required_number("level", level_ok, level_valid);
    c.source = fmt::format("homogeneous {} %", c.level);
  } else if (c.model == Model::kBinary) {
    c.level = r.required_number("level", level_ok, level_valid);
    c.cemented_fraction = r.required_number(
        "cemented_fraction", [](double v) { return v >= 0.0 && v <= 1.0; },
        "must be a fraction in [0, 1] of the grains");
    c.groups = {{c.cemented_fraction, c.level}};
    c.source = fmt::format("binary: {} of the grains at {} %, the rest loose", c.cemented_fraction,
                           c.level);
  } else {  // Model::kGraded
    if (r.has("groups")) {
      read_cementation_groups(r, c);
    } else {
      const std::string table = r.required_string(
          "table",
          "must be the path of a graded-model CSV (e.g. data/graded_cementation_models.csv)");
      const std::filesystem::path path = folder / table;
      if (!std::filesystem::is_regular_file(path)) {
        r.fail("table", "\"" + table + "\"", "file not found at " + path.string());
      }
      const double number = r.required_number(
          "model_number", [](double v) { return v >= 1 && v == std::floor(v); },
          "must be a model number (integer >= 1) of the table");
      c.groups = read_graded_model(path, static_cast<int>(number));
      c.source = fmt::format("graded model {} of {}", number, path.string());
    }
  }
  r.finish();
  return c;
}

}  // namespace micpdem::scenario_sections
