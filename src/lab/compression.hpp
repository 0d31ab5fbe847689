#pragma once
#include <string>
#include <utility>
#include <vector>

#include "lab/compression_config.hpp"
#include "lab/controllers.hpp"
#include "sim/simulation.hpp"

namespace micpdem {

class StateArchive;

struct CompressionRecord {
  double time = 0;
  double axial_strain = 0;        // (H0 - H) / H0
  double axial_stress = 0;        // Pa, top platen force / initial area A0 (compression positive)
  double corrected_stress = 0;    // Pa, force / (A0 / (1 - strain)): constant-volume area
  double love_weber_zz = 0;       // Pa, Love-Weber sigma_zz in V = A0 H
  double love_weber_lateral = 0;  // Pa, (sigma_xx + sigma_yy) / 2
  double inertial_number = 0;     // strain_rate d50 sqrt(rho / p), p = max(axial / 3, 1 Pa)
  double broken_fraction = 0;     // broken bonds / bonds made
};

struct CompressionSummary {
  double peak_stress = 0, strain_at_peak = 0;
  bool peak_found = false;       // the stress fell after its maximum (else the value at the end)
  double initial_stiffness = 0;  // Pa: least-squares slope over 0-30 % of the peak, rising branch
  double e50 = 0;                // Pa: secant modulus at 50 % of the peak
  double max_inertial_number = 0;
  double love_weber_max_difference = 0;  // max |LW - platen| / platen, 20-90 % of the peak, rising
  double broken_fraction = 0;
  double initial_height = 0, area = 0;
  bool peak_quasi_static = false;     // the peak was taken over the quasi-static rows only
  std::size_t quasi_static_rows = 0;  // rows that passed (all rows with "max")
  std::size_t rows = 0;
  double inertial_number_at_peak = 0;
  // The largest platen stress of any row, quasi-static or not, and its strain: with
  // peak = "quasi_static" a column that fails dynamically has no peak but still this maximum.
  double max_stress = 0, strain_at_max_stress = 0;
};

// Whether a row counts for the peak under [compression] peak = "quasi_static": it carries load,
// its Love-Weber axial stress is within `tolerance` x the platen stress, and its inertial number
// is at most `max_inertial_number`.
bool is_quasi_static_row(const CompressionRecord& r, double tolerance, double max_inertial_number);

// Drives unconfined compression: at start_time the lateral walls are switched off, the top
// platen is placed on the sample's top and moved towards the bottom at strain_rate * H0; rows are
// recorded every record_interval steps until max_axial_strain (or the post-peak drop).
class CompressionTest {
 public:
  CompressionTest(const CompressionConfig& config, Simulation& sim);  // InputError on bad walls
  // Warnings raised since the last call (the caller reports them; this class prints nothing).
  std::vector<std::string> take_warnings() { return std::exchange(warnings_, {}); }
  bool update(Simulation& sim);  // after every step; true when finished
  const std::vector<CompressionRecord>& records() const { return records_; }
  CompressionSummary summary() const;
  std::string csv() const;
  const std::string& end_reason() const { return end_reason_; }
  bool started() const { return started_; }
  // Every member that update() changes (io/checkpoint.cpp); the config comes from the scenario.
  void checkpoint(StateArchive& archive);

 private:
  void start(Simulation& sim);
  CompressionConfig config_;
  std::size_t top_ = 0, bottom_ = 0;
  bool started_ = false, done_ = false, released_ = false;
  void release(Simulation& sim);
  double h0_ = 0, area_ = 0, d50_ = 0, density_ = 0;
  std::uint64_t start_step_ = 0;
  PeakStop stop_;  // peak tracking, max strain, drop after the peak
  std::string end_reason_;
  std::vector<CompressionRecord> records_;
  bool warned_ = false;
  std::vector<std::string> warnings_;  // not yet taken by take_warnings()
};

}  // namespace micpdem
