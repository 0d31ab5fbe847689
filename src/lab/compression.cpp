#include "lab/compression.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/error.hpp"
#include "lab/lab_support.hpp"
#include "lab/stress.hpp"
#include "lab/stress_strain.hpp"
#include "sample/size_distribution.hpp"

namespace micpdem {


CompressionTest::CompressionTest(const CompressionConfig& config, Simulation& sim)
    : config_(config),
      stop_(config.max_axial_strain, config.stop_after_drop, "stress fell after the peak") {
  top_ = find_wall(sim, config.top, "compression", "top");
  bottom_ = find_wall(sim, config.bottom, "compression", "bottom");
  const Wall& t = sim.walls()[top_];
  if (std::abs(std::abs(t.normal.z()) - 1.0) > 1e-12 || t.normal.z() > 0) {
    throw InputError(fmt::format(
        "[compression] key 'top' = \"{}\": the top platen must face down (normal [0, 0, -1])",
        config.top));
  }
}

void CompressionTest::release(Simulation& sim) {
  released_ = true;
  for (const std::string& name : config_.remove_at_start) {
    for (Wall& w : sim.walls()) {
      if (w.name == name) w.removal_time = sim.time();
    }
  }
}

void CompressionTest::start(Simulation& sim) {
  started_ = true;
  start_step_ = sim.step_count();
  if (!released_) release(sim);
  const SampleExtent sample = measure_sample(sim.particles());
  d50_ = sample.d50;
  density_ = sample.density;
  Wall& platen = sim.walls()[top_];
  const Wall& floor = sim.walls()[bottom_];
  place_platen(platen, sample.top, sim.time());
  const double top = sample.top, rho = sample.reach;
  h0_ = top - floor.origin.z();
  platen.velocity = Vec3(0, 0, -config_.strain_rate * h0_);
  const double diameter = config_.sample_diameter > 0 ? config_.sample_diameter : 2.0 * rho;
  area_ = 0.25 * std::numbers::pi * diameter * diameter;
}

bool CompressionTest::update(Simulation& sim) {
  if (done_) return true;
  if (!started_) {
    if (!released_ && config_.release_time >= 0 &&
        sim.time() >= config_.release_time * (1 - 1e-12)) {
      release(sim);
    }
    if (sim.time() >= config_.start_time * (1 - 1e-12)) start(sim);
    return false;
  }
  if ((sim.step_count() - start_step_) % config_.record_interval != 0) return false;
  const Wall& platen = sim.walls()[top_];
  const Wall& floor = sim.walls()[bottom_];
  const double h = platen.origin.z() - floor.origin.z();
  CompressionRecord r;
  r.time = sim.time();
  r.axial_strain = (h0_ - h) / h0_;
  r.axial_stress = platen.force.z() / area_;
  r.corrected_stress = r.axial_stress * (1.0 - r.axial_strain);
  const Eigen::Matrix3d s = love_weber_stress(sim, area_ * h);
  r.love_weber_zz = s(2, 2);
  r.love_weber_lateral = 0.5 * (s(0, 0) + s(1, 1));
  const double pressure = std::max(r.axial_stress / 3.0, 1.0);
  r.inertial_number = config_.strain_rate * d50_ * std::sqrt(density_ / pressure);
  const std::size_t made = sim.bonds().size() + sim.wall_bonds().size();
  r.broken_fraction = made ? static_cast<double>(sim.cracks().size()) / made : 0.0;
  records_.push_back(r);
  // Checked once the sample carries load (at zero stress the inertial number is unbounded).
  if (r.inertial_number > 1e-3 && !warned_ && r.axial_strain > 0.002 &&
      r.axial_stress > 0.1 * stop_.peak()) {
    warnings_.push_back(fmt::format(
        "inertial number {:.2g} > 1e-3 at axial strain {:.3g}: not quasi-static; lower "
        "[compression] strain_rate",
        r.inertial_number, r.axial_strain));
    warned_ = true;
  }
  const bool counts = !config_.peak_quasi_static ||
                      is_quasi_static_row(r, config_.quasi_static_tolerance,
                                          config_.quasi_static_inertial_number);
  if (std::optional<std::string> end = stop_.observe(r.axial_stress, r.axial_strain, counts)) {
    end_reason_ = *end;
    done_ = true;
  }
  return done_;
}

bool is_quasi_static_row(const CompressionRecord& r, double tolerance,
                         double max_inertial_number) {
  return r.axial_stress > 0 && r.inertial_number <= max_inertial_number &&
         std::abs(r.love_weber_zz - r.axial_stress) <= tolerance * r.axial_stress;
}

CompressionSummary CompressionTest::summary() const {
  CompressionSummary s;
  s.initial_height = h0_;
  s.area = area_;
  if (records_.empty()) return s;
  std::vector<double> strain, stress;
  std::vector<std::size_t> row_of;  // index into records_ of each point of the curve
  s.rows = records_.size();
  s.peak_quasi_static = config_.peak_quasi_static;
  for (std::size_t k = 0; k < records_.size(); ++k) {
    const CompressionRecord& r = records_[k];
    s.max_inertial_number = std::max(s.max_inertial_number, r.inertial_number);
    if (r.axial_stress > s.max_stress) {
      s.max_stress = r.axial_stress;
      s.strain_at_max_stress = r.axial_strain;
    }
    if (config_.peak_quasi_static &&
        !is_quasi_static_row(r, config_.quasi_static_tolerance,
                             config_.quasi_static_inertial_number)) {
      continue;
    }
    strain.push_back(r.axial_strain);
    stress.push_back(r.axial_stress);
    row_of.push_back(k);
  }
  s.quasi_static_rows = strain.size();
  if (strain.empty()) return s;  // no quasi-static row: no peak (summary says 0 rows)
  const CurveFeatures f = curve_features(strain, stress);
  const std::size_t peak = row_of[f.peak_index];
  s.inertial_number_at_peak = records_[peak].inertial_number;
  s.peak_stress = f.peak_stress;
  s.strain_at_peak = f.strain_at_peak;
  s.peak_found = f.peak_found;
  s.initial_stiffness = f.initial_stiffness;
  s.e50 = f.e50;
  s.broken_fraction = records_.back().broken_fraction;
  for (std::size_t k = 0; k <= peak; ++k) {
    const CompressionRecord& r = records_[k];
    if (r.axial_stress < 0.2 * s.peak_stress || r.axial_stress > 0.9 * s.peak_stress) continue;
    s.love_weber_max_difference = std::max(
        s.love_weber_max_difference, std::abs(r.love_weber_zz - r.axial_stress) / r.axial_stress);
  }
  return s;
}

std::string CompressionTest::csv() const {
  std::string out =
      "time [s],axial_strain [-],axial_stress [Pa],area_corrected_stress [Pa],"
      "love_weber_zz [Pa],love_weber_lateral [Pa],inertial_number [-],broken_bond_fraction [-]\n";
  for (const CompressionRecord& r : records_) {
    out += fmt::format("{},{},{},{},{},{},{},{}\n", r.time, r.axial_strain, r.axial_stress,
                       r.corrected_stress, r.love_weber_zz, r.love_weber_lateral, r.inertial_number,
                       r.broken_fraction);
  }
  return out;
}

}  // namespace micpdem
