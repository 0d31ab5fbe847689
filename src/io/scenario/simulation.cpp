#include <fmt/format.h>

#include <algorithm>

#include "core/error.hpp"
#include "io/scenario/sections.hpp"

namespace micpdem::scenario_sections {

// [simulation]: name, seed, time step, gravity, damping, neighbour list.
void read_simulation(const toml::table& t, const std::filesystem::path& path, Scenario& s) {
  TableReader r(t, path.string(), "[simulation]");
  const std::string name_valid = "must be a non-empty string without control characters";
  s.name = r.string("name", path.stem().string(), name_valid);
  const auto control = [](unsigned char c) { return c < 0x20 || c == 0x7f; };
  if (std::any_of(s.name.begin(), s.name.end(), control)) {
    if (r.has("name")) r.fail("name", describe(*r.get("name")), name_valid);
    std::replace_if(s.name.begin(), s.name.end(), control, '_');  // from the file name
  }
  s.seed = r.count("seed", 1, "must be an integer >= 0");
  if (r.has("time_step")) {
    s.time_step = r.number("time_step", 0.0, positive, "must be a number > 0 (s)");
  }
  s.time_step_safety = r.number(
      "time_step_safety", 0.3, [](double v) { return v > 0.0 && v <= 1.0; },
      "must be a number in (0, 1] (fraction of the critical time step)");
  s.allow_time_step_above_critical = r.boolean("allow_time_step_above_critical", false);
  const std::string health_valid =
      "must be an array of health checks that only warn: \"non_finite\", \"energy\", "
      "\"speed\", \"overlap\"";
  s.health_warn_only = r.string_list("health_warn_only", health_valid);
  for (const std::string& check : s.health_warn_only) {
    if (check != "non_finite" && check != "energy" && check != "speed" && check != "overlap") {
      r.fail("health_warn_only", "\"" + check + "\"", health_valid);
    }
  }
  s.gravity = r.vec3("gravity", Vec3(0, 0, -9.81), "m/s^2");
  s.local_damping = r.number(
      "local_damping", 0.0, [](double v) { return v >= 0.0 && v < 1.0; },
      "must be a number in [0, 1) (Cundall local damping coefficient)");
  s.verlet_skin = r.number("verlet_skin", 0.0, non_negative,
                           "must be a number >= 0 (m; 0 or omitted: 0.3 x mean radius)");
  s.sort_interval = static_cast<int>(
      r.count("sort_interval", 20, "must be an integer >= 0 (neighbour-list builds; 0: never)"));
  r.finish();
}

}  // namespace micpdem::scenario_sections
