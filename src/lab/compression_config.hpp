#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace micpdem {

// [compression]: unconfined compression between platens (docs/ucs.md).
struct CompressionConfig {
  bool enabled = false;
  std::string top = "platen";    // the platen that moves (its normal points into the sample)
  std::string bottom = "floor";  // the fixed platen
  std::vector<std::string> remove_at_start = {"mould"};  // lateral walls removed at the start
  double start_time = 0;  // s: loading starts (after settling / bonding)
  // s: the remove_at_start walls go at this time (< 0: at start_time), so that the column can
  // settle without its mould before the platen touches it.
  double release_time = -1;
  double strain_rate = 0.5;  // 1/s, nominal: platen speed = strain_rate * H0
  double max_axial_strain = 0.15;
  // Stop when the stress falls below (1 - this) * peak, checked from 0.5 % axial strain on; 0: off.
  double stop_after_drop = 0;
  double sample_diameter = 0;           // m, for the area; 0: from the grains at the start
  std::uint64_t record_interval = 200;  // steps between rows of compression.csv
  // "max": the peak is the largest platen stress. "quasi_static": the largest over the rows where
  // the sample carries what the platen applies (|Love-Weber zz - platen| <= quasi_static_tolerance
  // x platen) at an inertial number <= quasi_static_inertial_number: platen seating on the top
  // grains and dynamic bursts, where the two disagree, are left out.
  bool peak_quasi_static = false;
  double quasi_static_tolerance = 0.2;
  double quasi_static_inertial_number = 1e-3;
};

}  // namespace micpdem
