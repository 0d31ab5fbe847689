#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace micpdem {

// [heap]: the heap (mould lifting) test of model-spec section 6 (docs/heap.md).
struct HeapConfig {
  bool enabled = false;
  std::string mould = "mould";                         // the wall lifted or removed
  std::vector<std::string> remove_at_start = {"top"};  // walls removed before settling (if present)
  std::string floor = "bottom";           // the wall the heap rests on (heights from it)
  // A [[material]] for the floor instead of its own (a [sample] floor has the grains' material):
  // the study's table or a YADE floor may differ in friction and rolling resistance. "": keep.
  std::string floor_material;
  double settle_unbalanced_force = 0.05;  // settle in the mould until below this ...
  double settle_max_time = 0.5;           // s ... or for at most this long
  double settle_min_time = 0.2;           // s: but at least this long (the column must load)
  double lift_speed = 0.0;                // m/s; 0: the mould is removed at once
  // At rest: the unbalanced-force ratio below this, and two successive profile fits,
  // measure_interval apart, agree within the tolerances.
  double rest_unbalanced_force = 0.05;
  double measure_interval = 0.1;        // s of simulated time between profile fits
  double max_time_after_removal = 5.0;  // s: give up (not converged) after this
  // s after the mould starts to go (removed, or starts lifting); > 0: the profile is measured at
  // this time and the test ends there, converged or not (a heap of spheres without rolling
  // resistance never stops spreading, so its angle depends on when it is read). 0: at rest.
  double profile_time_after_removal = 0;
  double theta_tolerance = 0.2 * 3.14159265358979323846 / 180.0;  // rad
  double eta_tolerance = 0.002;
  std::uint64_t check_interval = 500;  // steps between checks
  std::uint64_t max_steps = 2'000'000;
  double bin_width = 0;  // m; 0: the grains' d50
  // The slump box ([slump], docs/slump.md) runs the same procedure with these set: more walls
  // removed with the mould, a two-sided profile along x instead of the radial one, and the heap
  // axis at the grains' centroid instead of the mould's axis.
  std::vector<std::string> also_removed;  // walls removed together with the mould
  bool strip_profile = false;
  double strip_half_width = 0;  // m; 0: every grain counts
  bool axis_at_centroid = false;
};

}  // namespace micpdem
