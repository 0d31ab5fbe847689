#include <fmt/format.h>

#include "core/error.hpp"
#include "io/scenario/sections.hpp"

namespace micpdem::scenario_sections {

// [damage]: crack and strain maps of a loading test.
DamageConfig read_damage(const toml::table& t, const std::string& file) {
  TableReader r(t, file, "[damage]");
  DamageConfig d;
  d.enabled = r.boolean("enabled", true);
  if (const toml::node* node = r.get("levels")) {
    const std::string valid = "must be an array of fractions of the peak load in (0, 1]";
    const toml::array* array = node->as_array();
    if (!array || array->empty()) r.fail("levels", describe(*node), valid);
    d.levels.clear();
    for (const toml::node& e : *array) {
      d.levels.push_back(r.number_of(
          "levels", e, [](double v) { return v > 0 && v <= 1; }, valid));
    }
  }
  using Branch = DamageConfig::Branch;
  d.branch =
      r.choice("branch", Branch::kBefore,
               {{"before", Branch::kBefore}, {"after", Branch::kAfter}, {"both", Branch::kBoth}},
               "must be \"before\" (rising branch), \"after\" (post-peak) or \"both\"");
  d.separation_fraction =
      r.number("separation_fraction", d.separation_fraction, positive,
               "must be a number > 0 (fraction of the mean initial inter-grain distance)");
  d.strain_neighbour_factor = r.number(
      "strain_neighbour_factor", d.strain_neighbour_factor, [](double v) { return v >= 1; },
      "must be a number >= 1 (neighbours within this factor x (R_i + R_j))");
  d.map_cell_size = r.number("map_cell_size", d.map_cell_size, non_negative,
                             "must be a number >= 0 (m; 0: 1.5 mean grain diameters)");
  d.snapshot_every_rows = r.count("snapshot_every_rows", d.snapshot_every_rows,
                                  "must be an integer >= 1 (rows of the lab test)");
  if (d.snapshot_every_rows == 0) {
    r.fail("snapshot_every_rows", "0", "must be an integer >= 1 (rows of the lab test)");
  }
  d.images = r.boolean("images", d.images);
  r.finish();
  return d;
}

}  // namespace micpdem::scenario_sections
