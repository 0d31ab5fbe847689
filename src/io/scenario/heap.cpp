#include <fmt/format.h>

#include "core/error.hpp"
#include "io/scenario/sections.hpp"

namespace micpdem::scenario_sections {

namespace {

// [heap] and [slump] share the procedure and its keys (docs/heap.md, docs/slump.md).
void read_heap_keys(TableReader& r, HeapConfig& h, bool slump) {
  h.enabled = true;
  if (slump) {
    // The box's two short walls go at once; the profile runs along x on both sides.
    std::vector<std::string> walls = {"x_min", "x_max"};
    if (r.has("walls")) {
      walls = r.string_list("walls", "must be a non-empty array of wall names (removed at once)");
      if (walls.empty()) r.fail("walls", "[]", "must be a non-empty array of wall names");
    }
    h.mould = walls.front();
    h.also_removed.assign(walls.begin() + 1, walls.end());
    h.strip_profile = true;
    h.axis_at_centroid = true;
    h.strip_half_width = r.number("strip_half_width", 0.0, non_negative,
                                  "must be a number >= 0 (m; 0: every grain counts)");
  } else {
    h.mould = r.string("mould", h.mould, "must name the [[wall]] (or [sample] wall) to lift");
  }
  h.floor = r.string("floor", h.floor, "must name the wall the heap rests on");
  h.floor_material =
      r.string("floor_material", "",
               "must name a [[material]] for the floor (omit it: the floor keeps its own)");
  if (r.has("remove_at_start")) {
    h.remove_at_start = r.string_list("remove_at_start", "must be an array of wall names");
  }
  const auto ratio = [](double v) { return v > 0.0 && v < 1.0; };
  const std::string ratio_valid = "must be an unbalanced-force ratio in (0, 1)";
  h.settle_unbalanced_force =
      r.number("settle_unbalanced_force", h.settle_unbalanced_force, ratio, ratio_valid);
  if (!slump) {
    h.lift_speed = r.number("lift_speed", 0.0, non_negative,
                            "must be a number >= 0 (m/s; 0: the mould is removed at once)");
  }
  h.settle_max_time =
      r.number("settle_max_time", h.settle_max_time, positive, "must be a number > 0 (s)");
  h.settle_min_time = r.number(
      "settle_min_time", h.settle_min_time,
      [&](double v) { return v >= 0 && v <= h.settle_max_time; },
      "must be a number in [0, settle_max_time] (s)");
  h.rest_unbalanced_force =
      r.number("rest_unbalanced_force", h.rest_unbalanced_force, ratio, ratio_valid);
  h.measure_interval = r.number("measure_interval", h.measure_interval, positive,
                                "must be a number > 0 (s between profile fits)");
  h.max_time_after_removal = r.number("max_time_after_removal", h.max_time_after_removal, positive,
                                      "must be a number > 0 (s)");
  h.profile_time_after_removal =
      r.number("profile_time_after_removal", 0.0, non_negative,
               "must be a number >= 0 (s after the mould goes; 0: read the profile at rest)");
  h.theta_tolerance = kDegree * r.number("theta_tolerance_deg", h.theta_tolerance / kDegree,
                                         positive, "must be a number > 0 (degrees)");
  h.eta_tolerance = r.number("eta_tolerance", h.eta_tolerance, positive, "must be a number > 0");
  h.check_interval = r.count("check_interval", h.check_interval, "must be an integer >= 1");
  if (h.check_interval == 0) r.fail("check_interval", "0", "must be an integer >= 1 (steps)");
  h.max_steps = r.count("max_steps", h.max_steps, "must be an integer >= 1");
  h.bin_width =
      r.number("bin_width", 0.0, non_negative, "must be a number >= 0 (m; 0: the grains' d50)");
}

}  // namespace

// [heap] or (`slump`) [slump]; their walls go to `references`.
HeapConfig read_heap(const toml::table& t, const std::string& file, bool slump,
                     const std::set<std::string>& materials,
                     std::vector<WallReference>& references) {
  TableReader r(t, file, slump ? "[slump]" : "[heap]");
  HeapConfig h;
  read_heap_keys(r, h, slump);
  if (slump) {
    references.push_back({"slump", "walls", h.mould});
    for (const std::string& w : h.also_removed) references.push_back({"slump", "walls", w});
    references.push_back({"slump", "floor", h.floor});
  } else {
    references.push_back({"heap", "mould", h.mould});
    references.push_back({"heap", "floor", h.floor});
    // remove_at_start of a heap names walls removed "if present" (default "top").
  }
  if (!h.floor_material.empty()) check_material(r, "floor_material", h.floor_material, materials);
  r.finish();
  return h;
}

}  // namespace micpdem::scenario_sections
