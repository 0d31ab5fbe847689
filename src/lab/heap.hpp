#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "lab/heap_config.hpp"
#include "lab/heap_profile.hpp"
#include "sim/simulation.hpp"

namespace micpdem {

class StateArchive;

// One measurement of the heap at a rest threshold.
struct HeapMeasurement {
  double threshold = 0;  // unbalanced-force ratio at the measurement
  double time = 0;       // s
  std::uint64_t step = 0;
  HeapFit fit;
};

// Drives a Simulation through the heap procedure: the walls in remove_at_start are switched off,
// the sample settles under gravity in the mould until the unbalanced-force ratio is below
// settle_unbalanced_force, the mould is removed (or lifted at lift_speed and removed once clear of
// the grains), and the heap runs to rest: every measure_interval the surface profile is measured
// and fitted, and the test ends when the unbalanced-force ratio is below rest_unbalanced_force and
// two successive fits agree within the tolerances (the study lowered a rest threshold until the
// shape converged; converging on the shape itself is the same criterion, stated directly), or
// after max_time_after_removal or max_steps (not converged); with profile_time_after_removal the
// profile is read at that time instead. floor_material, if given, replaces the floor wall's
// material (throws InputError if no material has that name or it is stiffer than the grains).
// Call update() after every step.
class HeapTest {
 public:
  HeapTest(const HeapConfig& config, Simulation& sim);  // throws InputError on unknown walls
  // Returns true when the test is over.
  bool update(Simulation& sim);
  std::string phase() const;
  bool converged() const { return converged_; }
  const std::string& end_reason() const { return end_reason_; }
  const std::vector<HeapMeasurement>& measurements() const { return measurements_; }
  const std::vector<SurfacePoint>& profile() const { return profile_; }
  double bin_width() const { return bin_width_; }
  double lift_time() const { return lift_time_; }
  std::string convergence_csv() const;
  // Every member that update() changes (io/checkpoint.cpp); the config comes from the scenario.
  void checkpoint(StateArchive& archive);

 private:
  enum class Phase { kSettle, kLift, kRest, kDone };
  void measure(Simulation& sim, double threshold);
  void set_floor_material(Simulation& sim);  // config_.floor_material onto the floor wall
  HeapConfig config_;
  Phase phase_ = Phase::kSettle;
  std::size_t mould_ = 0, floor_ = 0;
  std::vector<std::size_t> also_removed_;
  Vec3 axis_point_ = Vec3::Zero();
  double bin_width_ = 0;
  double next_measure_ = 0;
  double settle_start_ = 0;
  double lift_time_ = -1;
  std::uint64_t start_step_ = 0;
  bool converged_ = false;
  std::string end_reason_;
  std::vector<HeapMeasurement> measurements_;
  std::vector<SurfacePoint> profile_;
};

}  // namespace micpdem
