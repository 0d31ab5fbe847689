#include <fmt/format.h>

#include "core/error.hpp"
#include "io/scenario/sections.hpp"

namespace micpdem::scenario_sections {

// [triaxial]: the confined test with a membrane; its walls go to `references`.
TriaxialConfig read_triaxial(const toml::table& t, const std::string& file,
                             std::vector<WallReference>& references) {
  TableReader r(t, file, "[triaxial]");
  TriaxialConfig c;
  c.enabled = true;
  c.top = r.string("top", c.top, "must name the moving platen wall (normal [0, 0, -1])");
  c.bottom = r.string("bottom", c.bottom, "must name the fixed platen wall (normal [0, 0, 1])");
  references.push_back({"triaxial", "top", c.top});
  references.push_back({"triaxial", "bottom", c.bottom});
  if (r.has("remove_at_start")) {
    c.remove_at_start = r.string_list("remove_at_start", "must be an array of wall names");
    for (const std::string& w : c.remove_at_start) {
      references.push_back({"triaxial", "remove_at_start", w});
    }
  }
  c.confining_pressure =
      r.required_number("confining_pressure", positive, "must be a number > 0 (Pa)");
  c.start_time = r.number("start_time", 0.0, non_negative, "must be a number >= 0 (s)");
  c.pressure_ramp_time = r.number("pressure_ramp_time", c.pressure_ramp_time, non_negative,
                                  "must be a number >= 0 (s; 0: at once)");
  const auto fraction = [](double v) { return v > 0.0 && v < 1.0; };
  c.consolidation_tolerance =
      r.number("consolidation_tolerance", c.consolidation_tolerance, fraction,
               "must be a number in (0, 1) (fraction of the confining pressure)");
  c.consolidation_unbalanced_force =
      r.number("consolidation_unbalanced_force", c.consolidation_unbalanced_force, fraction,
               "must be an unbalanced-force ratio in (0, 1)");
  c.consolidation_max_time = r.number("consolidation_max_time", c.consolidation_max_time, positive,
                                      "must be a number > 0 (s)");
  c.hold_checks = static_cast<int>(
      r.count("hold_checks", static_cast<std::uint64_t>(c.hold_checks), "must be an integer >= 1"));
  if (c.hold_checks < 1) r.fail("hold_checks", "0", "must be an integer >= 1");
  c.check_interval = r.count("check_interval", c.check_interval, "must be an integer >= 1 (steps)");
  if (c.check_interval == 0) r.fail("check_interval", "0", "must be an integer >= 1 (steps)");
  c.max_platen_speed =
      r.number("max_platen_speed", c.max_platen_speed, positive, "must be a number > 0 (m/s)");
  c.servo_gain = r.number(
      "servo_gain", c.servo_gain, [](double v) { return v > 0 && v <= 1; },
      "must be a number in (0, 1] (fraction of the stiffness-based correction per step)");
  c.strain_rate = r.number("strain_rate", c.strain_rate, positive, "must be a number > 0 (1/s)");
  c.max_axial_strain =
      r.number("max_axial_strain", c.max_axial_strain, fraction, "must be a number in (0, 1)");
  c.stop_after_drop = r.number(
      "stop_after_drop", 0.0, [](double v) { return v >= 0 && v < 1; },
      "must be a number in [0, 1) (0: run to max_axial_strain)");
  const auto membrane_count = [&](const std::string& key, int fallback, int minimum) {
    const std::string valid = fmt::format(
        "must be 0 (automatic: about one grain per bin) or an "
        "integer >= {}",
        minimum);
    const int v = static_cast<int>(r.count(key, static_cast<std::uint64_t>(fallback), valid));
    if (v != 0 && v < minimum) r.fail(key, std::to_string(v), valid);
    return v;
  };
  c.membrane_sectors = membrane_count("membrane_sectors", 0, 3);
  c.membrane_slices = membrane_count("membrane_slices", 0, 1);
  c.membrane_update_interval = r.count("membrane_update_interval", c.membrane_update_interval,
                                       "must be an integer >= 1 (steps)");
  if (c.membrane_update_interval == 0) {
    r.fail("membrane_update_interval", "0", "must be an integer >= 1 (steps)");
  }
  c.record_interval = r.count("record_interval", c.record_interval, "must be an integer >= 1");
  if (c.record_interval == 0) r.fail("record_interval", "0", "must be an integer >= 1 (steps)");
  r.finish();
  return c;
}

}  // namespace micpdem::scenario_sections
