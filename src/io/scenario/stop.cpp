#include <fmt/format.h>

#include <cmath>

#include "core/error.hpp"
#include "io/scenario/sections.hpp"

namespace micpdem::scenario_sections {

// [stop]; `lab_test_stops`: a lab test table ends the run, so [stop] may be empty.
StopConfig read_stop(const toml::table& t, const std::string& file, bool lab_test_stops) {
  TableReader r(t, file, "[stop]");
  StopConfig c;
  c.max_steps = r.count("max_steps", 0, "must be an integer >= 0 (0: no limit)");
  c.max_time = r.number("max_time", std::numeric_limits<double>::infinity(), positive,
                        "must be a number > 0 (s)");
  c.kinetic_energy_below =
      r.number("kinetic_energy_below", -1.0, positive, "must be a number > 0 (J)");
  c.unbalanced_force_below =
      r.number("unbalanced_force_below", -1.0, positive, "must be a number > 0 (-)");
  c.check_interval = r.count("check_interval", 100, "must be an integer >= 1 (steps)");
  if (c.check_interval == 0) r.fail("check_interval", "0", "must be an integer >= 1 (steps)");
  c.min_steps = r.count("min_steps", 0, "must be an integer >= 0 (steps)");
  r.finish();
  if (!lab_test_stops && c.max_steps == 0 && !std::isfinite(c.max_time) &&
      c.kinetic_energy_below < 0 && c.unbalanced_force_below < 0) {
    throw InputError(fmt::format(
        "{}: [stop] has no stop condition: set max_steps, max_time, kinetic_energy_below or "
        "unbalanced_force_below",
        file));
  }
  return c;
}

}  // namespace micpdem::scenario_sections
