#include <fmt/format.h>

#include "core/error.hpp"
#include "io/scenario/sections.hpp"

namespace micpdem::scenario_sections {

// [compression]: the unconfined compression test; its walls go to `references`.
CompressionConfig read_compression(const toml::table& t, const std::string& file,
                                   std::vector<WallReference>& references) {
  TableReader r(t, file, "[compression]");
  CompressionConfig c;
  c.enabled = true;
  c.top = r.string("top", c.top, "must name the moving platen wall (normal [0, 0, -1])");
  c.bottom = r.string("bottom", c.bottom, "must name the fixed platen wall");
  references.push_back({"compression", "top", c.top});
  references.push_back({"compression", "bottom", c.bottom});
  if (r.has("remove_at_start")) {
    c.remove_at_start = r.string_list("remove_at_start", "must be an array of wall names");
    for (const std::string& w : c.remove_at_start) {
      references.push_back({"compression", "remove_at_start", w});
    }
  }
  c.start_time = r.number("start_time", 0.0, non_negative, "must be a number >= 0 (s)");
  c.release_time = r.number(
      "release_time", -1.0, [&](double v) { return v >= 0 && v <= c.start_time; },
      "must be a number in [0, start_time] (s; the lateral walls go then)");
  c.strain_rate = r.number("strain_rate", c.strain_rate, positive, "must be a number > 0 (1/s)");
  c.max_axial_strain = r.number(
      "max_axial_strain", c.max_axial_strain, [](double v) { return v > 0 && v < 1; },
      "must be a number in (0, 1)");
  c.stop_after_drop = r.number(
      "stop_after_drop", 0.0, [](double v) { return v >= 0 && v < 1; },
      "must be a number in [0, 1) (0: run to max_axial_strain)");
  c.sample_diameter = r.number("sample_diameter", 0.0, non_negative,
                               "must be a number >= 0 (m; 0: from the grains)");
  c.record_interval = r.count("record_interval", c.record_interval, "must be an integer >= 1");
  if (c.record_interval == 0) r.fail("record_interval", "0", "must be an integer >= 1 (steps)");
  const std::string valid_peak =
      "must be \"max\" (the largest platen stress) or \"quasi_static\" (the largest where the "
      "Love-Weber stress agrees with the platen's and the inertial number is low)";
  c.peak_quasi_static =
      r.choice("peak", false, {{"max", false}, {"quasi_static", true}}, valid_peak);
  c.quasi_static_tolerance = r.number(
      "quasi_static_tolerance", c.quasi_static_tolerance, [](double v) { return v > 0 && v < 1; },
      "must be a number in (0, 1): |Love-Weber - platen| / platen of a quasi-static row");
  c.quasi_static_inertial_number =
      r.number("quasi_static_inertial_number", c.quasi_static_inertial_number, positive,
               "must be a number > 0 (largest inertial number of "
               "a quasi-static row)");
  r.finish();
  return c;
}

}  // namespace micpdem::scenario_sections
