#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace micpdem {

// [triaxial]: isotropic consolidation, then strain-controlled axial loading under a constant
// lateral pressure applied by a flexible membrane (docs/triaxial.md).
struct TriaxialConfig {
  bool enabled = false;
  std::string top = "platen";    // the platen that moves (its normal points into the sample)
  std::string bottom = "floor";  // the fixed platen
  std::vector<std::string> remove_at_start = {"mould"};  // replaced by the membrane at start_time
  double confining_pressure = 0;  // Pa (required)
  double start_time = 0;          // s: consolidation starts (mould off, membrane on)
  double pressure_ramp_time = 0.02;  // s: the pressure rises linearly to its value over this time
  // Consolidation ends when the platen stress is within this fraction of the pressure and the
  // unbalanced-force ratio is below consolidation_unbalanced_force, at `hold_checks` successive
  // checks (check_interval steps apart); or after consolidation_max_time (then "not consolidated").
  double consolidation_tolerance = 0.01;
  double consolidation_unbalanced_force = 0.02;
  double consolidation_max_time = 1.0;  // s
  int hold_checks = 5;
  std::uint64_t check_interval = 200;
  double max_platen_speed = 0.05;  // m/s: cap of the servo's platen speed
  // Fraction of the stiffness-based correction applied per step (YADE: 0.75 with memory 0.8).
  double servo_gain = 0.02;
  double strain_rate = 0.5;        // 1/s, nominal: platen speed = strain_rate * H0
  double max_axial_strain = 0.15;
  double stop_after_drop = 0;  // stop when q < (1 - this) * peak q (from 0.5 % strain); 0: off
  int membrane_sectors = 0;    // 0: circumference / d50
  int membrane_slices = 0;     // 0: height / d50
  std::uint64_t membrane_update_interval = 100;  // steps between choices of the outer grains
  std::uint64_t record_interval = 200;          // steps between rows of triaxial.csv
};

}  // namespace micpdem
