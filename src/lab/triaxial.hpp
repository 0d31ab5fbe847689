#pragma once
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "lab/controllers.hpp"
#include "lab/membrane.hpp"
#include "lab/triaxial_config.hpp"
#include "sim/simulation.hpp"

namespace micpdem {

class StateArchive;

struct TriaxialRecord {
  double time = 0;
  double axial_strain = 0;        // (H0 - H) / H0, from the consolidated state
  double radial_strain = 0;       // (R0 - R) / R0, R = sqrt(V / (pi H)): negative when it bulges
  double volumetric_strain = 0;   // (V0 - V) / V0, V inside the membrane
  double axial_stress = 0;        // Pa, top platen force / (V / H): current mean cross-section
  double lateral_stress = 0;      // Pa, membrane radial force / (2 pi R H)
  double deviator = 0;            // Pa, axial - lateral
  double love_weber_zz = 0;       // Pa, Love-Weber stress in V, membrane and platens included
  double love_weber_lateral = 0;  // Pa, (sigma_xx + sigma_yy) / 2
  double inertial_number = 0;     // strain_rate d50 sqrt(rho / p), p = (axial + 2 lateral) / 3
  double broken_fraction = 0;     // broken bonds / bonds made
  double unbalanced_force = 0;    // unbalanced-force ratio (consolidation rows)
  double target_pressure = 0;     // Pa, the (ramped) pressure (consolidation rows)
};

struct TriaxialSummary {
  bool consolidated = false;
  double consolidation_time = 0;  // s from start_time to the start of shearing
  double porosity_after_consolidation = 0;
  double peak_deviator = 0, axial_strain_at_peak = 0;
  bool peak_found = false;
  double deviator_at_end = 0, axial_strain_at_end = 0, volumetric_strain_at_end = 0;
  double initial_stiffness = 0, e50 = 0;  // Pa, from q vs axial strain (0-30 % / 50 % of peak q)
  double max_lateral_deviation = 0;       // max |lateral - p| / p over the shearing rows
  double max_love_weber_lateral_deviation = 0;
  double max_inertial_number = 0;
  double broken_fraction = 0;
  double initial_height = 0, initial_diameter = 0;  // m, after consolidation
  // Radius change (relative) from the start of shearing: middle third of the height vs the top
  // and bottom sixths. Bulging: mid > ends.
  double mid_height_radius_change = 0, end_radius_change = 0;
  double membrane_coverage = 0;
};

// Drives the triaxial test: at start_time the mould goes and the membrane takes over with a
// pressure ramped to the confining pressure while a servo moves the top platen to hold the same
// axial stress (isotropic consolidation). When consolidated, the top platen moves down at
// strain_rate * H0 (bottom fixed) with the membrane pressure held, until max_axial_strain.
class TriaxialTest {
 public:
  TriaxialTest(const TriaxialConfig& config, Simulation& sim);  // InputError on bad walls
  // Warnings raised since the last call (the caller reports them; this class prints nothing).
  std::vector<std::string> take_warnings() { return std::exchange(warnings_, {}); }
  bool update(Simulation& sim);  // after every step; true when finished
  const std::vector<TriaxialRecord>& records() const { return records_; }
  const std::vector<TriaxialRecord>& consolidation_records() const { return consolidation_; }
  TriaxialSummary summary() const;
  std::string csv() const;
  std::string consolidation_csv() const;
  const std::string& end_reason() const { return end_reason_; }
  std::string phase() const;  // "waiting", "consolidating", "shearing" or "done"
  // Slice radii (m, bottom to top) at the start of shearing and now, for the bulging profile.
  std::string radius_profile_csv() const;
  // Every member that update() changes (io/checkpoint.cpp); the config comes from the scenario.
  void checkpoint(StateArchive& archive);

 private:
  enum class Stage { kWaiting, kConsolidating, kShearing, kDone };
  void start(Simulation& sim);
  void apply_membrane(Simulation& sim, double pressure);
  void servo(Simulation& sim, double target_stress);
  TriaxialRecord measure(const Simulation& sim, double pressure) const;
  void start_shearing(Simulation& sim);
  TriaxialConfig config_;
  std::size_t top_ = 0, bottom_ = 0;
  Stage stage_ = Stage::kWaiting;
  std::unique_ptr<PressureMembrane> membrane_;
  double d50_ = 0, density_ = 0, solid_volume_ = 0;
  double consolidation_start_ = 0, shear_start_time_ = 0;
  std::uint64_t stage_start_step_ = 0;
  int calm_checks_ = 0;
  bool consolidated_ = false;
  double h0_ = 0, v0_ = 0, r0_ = 0;
  PeakStop stop_;  // peak tracking, max strain, drop after the peak
  std::vector<double> radius_at_shear_start_;
  std::string end_reason_;
  std::vector<TriaxialRecord> records_, consolidation_;
  bool warned_ = false;
  std::vector<std::string> warnings_;  // not yet taken by take_warnings()
};

}  // namespace micpdem
