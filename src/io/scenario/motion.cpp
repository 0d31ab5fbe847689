#include <fmt/format.h>

#include "core/error.hpp"
#include "io/scenario/sections.hpp"

namespace micpdem::scenario_sections {

// A prescribed motion: `motion_time = [t0, t1, ...]` (s, strictly increasing) and, for each
// `value_key` given, an array of as many [x, y, z] vectors; piecewise linear in time, held at the
// end values outside the times. Returns empty paths when `motion_time` is absent (and refuses
// value arrays without it).
std::vector<VectorPath> read_motion(TableReader& r, const std::vector<std::string>& value_keys,
                                    const std::string& unit_of_values) {
  std::vector<VectorPath> paths(value_keys.size());
  const std::string time_valid =
      "must be an array of at least one time (s), each >= 0 and larger than the one before";
  const toml::node* time_node = r.get("motion_time");
  if (time_node == nullptr) {
    for (const std::string& key : value_keys) {
      if (r.has(key)) r.fail(key, describe(*r.get(key)), "needs 'motion_time' (s) beside it");
    }
    return paths;
  }
  const toml::array* time_array = time_node->as_array();
  if (time_array == nullptr || time_array->empty()) {
    r.fail("motion_time", describe(*time_node), time_valid);
  }
  std::vector<double> times;
  for (const toml::node& e : *time_array) {
    const double t = r.number_of(
        "motion_time", e, [](double v) { return v >= 0.0; }, time_valid);
    if (!times.empty() && t <= times.back())
      r.fail("motion_time", describe(*time_node), time_valid);
    times.push_back(t);
  }
  bool any = false;
  for (std::size_t k = 0; k < value_keys.size(); ++k) {
    const std::string& key = value_keys[k];
    const toml::node* node = r.get(key);
    if (node == nullptr) continue;
    any = true;
    const std::string valid =
        fmt::format("must be an array of {} vectors [x, y, z] ({}), one per 'motion_time'",
                    times.size(), unit_of_values);
    const toml::array* array = node->as_array();
    if (array == nullptr || array->size() != times.size()) r.fail(key, describe(*node), valid);
    std::vector<Vec3> values;
    for (const toml::node& e : *array) values.push_back(r.vec3_of(key, e, unit_of_values));
    paths[k] = VectorPath(times, std::move(values));
  }
  if (!any) {
    std::string names;
    for (const std::string& key : value_keys) names += (names.empty() ? "'" : " or '") + key + "'";
    r.fail("motion_time", describe(*time_node), "needs " + names + " beside it");
  }
  return paths;
}

}  // namespace micpdem::scenario_sections
