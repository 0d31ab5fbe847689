#include "lab/triaxial.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/error.hpp"
#include "lab/lab_support.hpp"
#include "lab/stress.hpp"
#include "lab/stress_strain.hpp"

namespace micpdem {


TriaxialTest::TriaxialTest(const TriaxialConfig& config, Simulation& sim)
    : config_(config),
      stop_(config.max_axial_strain, config.stop_after_drop, "deviator fell after the peak") {
  top_ = find_wall(sim, config.top, "triaxial", "top");
  bottom_ = find_wall(sim, config.bottom, "triaxial", "bottom");
  const Wall& t = sim.walls()[top_];
  if (std::abs(std::abs(t.normal.z()) - 1.0) > 1e-12 || t.normal.z() > 0) {
    throw InputError(fmt::format(
        "[triaxial] key 'top' = \"{}\": the top platen must face down (normal [0, 0, -1])",
        config.top));
  }
  const Wall& b = sim.walls()[bottom_];
  if (std::abs(b.normal.z() - 1.0) > 1e-12) {
    throw InputError(fmt::format(
        "[triaxial] key 'bottom' = \"{}\": the bottom platen must face up (normal [0, 0, 1])",
        config.bottom));
  }
}

void TriaxialTest::start(Simulation& sim) {
  stage_ = Stage::kConsolidating;
  consolidation_start_ = sim.time();
  stage_start_step_ = sim.step_count();
  for (const std::string& name : config_.remove_at_start) {
    for (Wall& w : sim.walls()) {
      if (w.name == name) w.removal_time = sim.time();
    }
  }
  const SampleExtent sample = measure_sample(sim.particles());
  d50_ = sample.d50;
  density_ = sample.density;
  solid_volume_ = sample.solid_volume;
  const double top = sample.top, rho = sample.reach;
  Wall& platen = sim.walls()[top_];
  const Wall& floor = sim.walls()[bottom_];
  place_platen(platen, top, sim.time());
  platen.velocity.setZero();
  const double height = top - floor.origin.z();
  const int sectors = config_.membrane_sectors > 0
                          ? config_.membrane_sectors
                          : std::max(8, static_cast<int>(std::lround(2.0 * std::numbers::pi *
                                                                      rho / d50_)));
  const int slices = config_.membrane_slices > 0
                         ? config_.membrane_slices
                         : std::max(3, static_cast<int>(std::lround(height / d50_)));
  membrane_ = std::make_unique<PressureMembrane>(slices, sectors);
  membrane_->select(sim, floor.origin.z(), top);
  apply_membrane(sim, 0.0);
  v0_ = membrane_->volume();
}

void TriaxialTest::apply_membrane(Simulation& sim, double pressure) {
  const double z_bottom = sim.walls()[bottom_].origin.z(), z_top = sim.walls()[top_].origin.z();
  if ((sim.step_count() - stage_start_step_) % config_.membrane_update_interval == 0) {
    membrane_->select(sim, z_bottom, z_top);
  }
  sim.set_external_forces(membrane_->forces(sim, pressure, z_bottom, z_top));
}

// Stiffness-based servo as in YADE's TriaxialStressController (reference-yade-law.md 7.1): the
// displacement that would cancel the force error through the platen contacts' stiffness, capped
// by the maximum speed. Unlike YADE it moves by only `servo_gain` of that displacement per step
// and has no memory term: with YADE's factors (0.75 and a memory of 0.8) the platen of a small
// sample went into a limit cycle (+-14 % of the stress, period 14 steps; docs/triaxial.md).
void TriaxialTest::servo(Simulation& sim, double target_stress) {
  Wall& platen = sim.walls()[top_];
  const double height = platen.origin.z() - sim.walls()[bottom_].origin.z();
  const double area = membrane_->volume() > 0 ? membrane_->volume() / height : 0.0;
  const StiffnessServo servo{config_.servo_gain, config_.max_platen_speed};
  platen.velocity = Vec3(0, 0,
                         servo.velocity(platen.force.z(), target_stress * area,
                                        wall_contact_stiffness(sim, top_), sim.time_step()));
}

TriaxialRecord TriaxialTest::measure(const Simulation& sim, double pressure) const {
  const Wall& platen = sim.walls()[top_];
  const double height = platen.origin.z() - sim.walls()[bottom_].origin.z();
  const double volume = membrane_->volume();
  TriaxialRecord r;
  r.time = sim.time();
  r.target_pressure = pressure;
  const double radius = std::sqrt(volume / (std::numbers::pi * height));
  r.axial_stress = platen.force.z() / (volume / height);
  r.lateral_stress = membrane_->total_radial_force() / (2.0 * std::numbers::pi * radius * height);
  r.deviator = r.axial_stress - r.lateral_stress;
  const Eigen::Matrix3d s =
      love_weber_stress(sim, volume) + membrane_->love_weber_term() / volume;
  r.love_weber_zz = s(2, 2);
  r.love_weber_lateral = 0.5 * (s(0, 0) + s(1, 1));
  if (h0_ > 0) {
    r.axial_strain = (h0_ - height) / h0_;
    r.radial_strain = (r0_ - radius) / r0_;
    r.volumetric_strain = (v0_ - volume) / v0_;
  } else if (v0_ > 0) {
    r.volumetric_strain = (v0_ - volume) / v0_;  // consolidation: from the start of it
  }
  const double mean = std::max((r.axial_stress + 2.0 * r.lateral_stress) / 3.0, 1.0);
  r.inertial_number = config_.strain_rate * d50_ * std::sqrt(density_ / mean);
  const std::size_t made = sim.bonds().size() + sim.wall_bonds().size();
  r.broken_fraction = made ? static_cast<double>(sim.cracks().size()) / made : 0.0;
  r.unbalanced_force = sim.unbalanced_force_ratio();
  return r;
}

void TriaxialTest::start_shearing(Simulation& sim) {
  stage_ = Stage::kShearing;
  shear_start_time_ = sim.time();
  stage_start_step_ = sim.step_count();
  Wall& platen = sim.walls()[top_];
  h0_ = platen.origin.z() - sim.walls()[bottom_].origin.z();
  v0_ = membrane_->volume();
  r0_ = std::sqrt(v0_ / (std::numbers::pi * h0_));
  radius_at_shear_start_ = membrane_->slice_radius();
  platen.velocity = Vec3(0, 0, -config_.strain_rate * h0_);
  records_.push_back(measure(sim, config_.confining_pressure));
}

bool TriaxialTest::update(Simulation& sim) {
  switch (stage_) {
    case Stage::kDone:
      return true;
    case Stage::kWaiting:
      if (sim.time() >= config_.start_time * (1 - 1e-12)) start(sim);
      return false;
    case Stage::kConsolidating: {
      const double elapsed = sim.time() - consolidation_start_;
      const double ramp = config_.pressure_ramp_time > 0
                              ? std::min(1.0, elapsed / config_.pressure_ramp_time)
                              : 1.0;
      const double pressure = ramp * config_.confining_pressure;
      apply_membrane(sim, pressure);
      servo(sim, pressure);
      if ((sim.step_count() - stage_start_step_) % config_.check_interval != 0) return false;
      const TriaxialRecord r = measure(sim, pressure);
      consolidation_.push_back(r);
      const bool calm =
          ramp >= 1.0 &&
          std::abs(r.axial_stress - config_.confining_pressure) <=
              config_.consolidation_tolerance * config_.confining_pressure &&
          r.unbalanced_force <= config_.consolidation_unbalanced_force;
      calm_checks_ = calm ? calm_checks_ + 1 : 0;
      if (calm_checks_ >= config_.hold_checks) {
        consolidated_ = true;
        start_shearing(sim);
      } else if (elapsed >= config_.consolidation_max_time) {
        warnings_.push_back(fmt::format(
            "[triaxial] not consolidated after consolidation_max_time = {} s (platen stress "
            "{:.4g} Pa for {:.4g} Pa, unbalanced force {:.3g}); shearing anyway",
            config_.consolidation_max_time, r.axial_stress, config_.confining_pressure,
            r.unbalanced_force));
        start_shearing(sim);
      }
      return false;
    }
    case Stage::kShearing: {
      apply_membrane(sim, config_.confining_pressure);
      if ((sim.step_count() - stage_start_step_) % config_.record_interval != 0) return false;
      const TriaxialRecord r = measure(sim, config_.confining_pressure);
      records_.push_back(r);
      if (r.inertial_number > 1e-3 && !warned_ && r.axial_strain > 0.002) {
        warnings_.push_back(fmt::format(
            "inertial number {:.2g} > 1e-3 at axial strain {:.3g}: not quasi-static; lower "
            "[triaxial] strain_rate",
            r.inertial_number, r.axial_strain));
        warned_ = true;
      }
      if (std::optional<std::string> end = stop_.observe(r.deviator, r.axial_strain)) {
        end_reason_ = *end;
        stage_ = Stage::kDone;
      }
      if (stage_ == Stage::kDone) sim.walls()[top_].velocity.setZero();
      return stage_ == Stage::kDone;
    }
  }
  return false;
}

std::string TriaxialTest::phase() const {
  switch (stage_) {
    case Stage::kWaiting:
      return "waiting";
    case Stage::kConsolidating:
      return "consolidating";
    case Stage::kShearing:
      return "shearing";
    case Stage::kDone:
      break;
  }
  return "done";
}

TriaxialSummary TriaxialTest::summary() const {
  TriaxialSummary s;
  s.consolidated = consolidated_;
  s.initial_height = h0_;
  s.initial_diameter = 2.0 * r0_;
  if (membrane_) s.membrane_coverage = membrane_->coverage();
  if (stage_ == Stage::kShearing || stage_ == Stage::kDone) {
    s.consolidation_time = shear_start_time_ - consolidation_start_;
    s.porosity_after_consolidation = v0_ > 0 ? 1.0 - solid_volume_ / v0_ : 0.0;
  }
  if (records_.empty()) return s;
  std::vector<double> strain, deviator;
  const double p = config_.confining_pressure;
  for (const TriaxialRecord& r : records_) {
    strain.push_back(r.axial_strain);
    deviator.push_back(r.deviator);
    s.max_lateral_deviation = std::max(s.max_lateral_deviation, std::abs(r.lateral_stress - p) / p);
    s.max_love_weber_lateral_deviation =
        std::max(s.max_love_weber_lateral_deviation, std::abs(r.love_weber_lateral - p) / p);
    s.max_inertial_number = std::max(s.max_inertial_number, r.inertial_number);
  }
  const CurveFeatures f = curve_features(strain, deviator);
  s.peak_deviator = f.peak_stress;
  s.axial_strain_at_peak = f.strain_at_peak;
  s.peak_found = f.peak_found;
  s.initial_stiffness = f.initial_stiffness;
  s.e50 = f.e50;
  s.deviator_at_end = records_.back().deviator;
  s.axial_strain_at_end = records_.back().axial_strain;
  s.volumetric_strain_at_end = records_.back().volumetric_strain;
  s.broken_fraction = records_.back().broken_fraction;
  const std::vector<double>& now = membrane_->slice_radius();
  const std::size_t n = std::min(now.size(), radius_at_shear_start_.size());
  double mid = 0, ends = 0;
  int n_mid = 0, n_ends = 0;
  for (std::size_t k = 0; k < n; ++k) {
    if (radius_at_shear_start_[k] <= 0 || now[k] <= 0) continue;
    const double change = now[k] / radius_at_shear_start_[k] - 1.0;
    const double height_fraction = (static_cast<double>(k) + 0.5) / static_cast<double>(n);
    if (height_fraction > 1.0 / 3.0 && height_fraction < 2.0 / 3.0) {
      mid += change;
      ++n_mid;
    } else if (height_fraction < 1.0 / 6.0 || height_fraction > 5.0 / 6.0) {
      ends += change;
      ++n_ends;
    }
  }
  if (n_mid) s.mid_height_radius_change = mid / n_mid;
  if (n_ends) s.end_radius_change = ends / n_ends;
  return s;
}

std::string TriaxialTest::csv() const {
  std::string out =
      "time [s],axial_strain [-],radial_strain [-],volumetric_strain [-],axial_stress [Pa],"
      "lateral_stress [Pa],deviator_stress [Pa],love_weber_zz [Pa],love_weber_lateral [Pa],"
      "inertial_number [-],broken_bond_fraction [-]\n";
  for (const TriaxialRecord& r : records_) {
    out += fmt::format("{},{},{},{},{},{},{},{},{},{},{}\n", r.time, r.axial_strain,
                       r.radial_strain, r.volumetric_strain, r.axial_stress, r.lateral_stress,
                       r.deviator, r.love_weber_zz, r.love_weber_lateral, r.inertial_number,
                       r.broken_fraction);
  }
  return out;
}

std::string TriaxialTest::consolidation_csv() const {
  std::string out =
      "time [s],target_pressure [Pa],axial_stress [Pa],lateral_stress [Pa],love_weber_zz [Pa],"
      "love_weber_lateral [Pa],volumetric_strain [-],unbalanced_force_ratio [-]\n";
  for (const TriaxialRecord& r : consolidation_) {
    out += fmt::format("{},{},{},{},{},{},{},{}\n", r.time, r.target_pressure, r.axial_stress,
                       r.lateral_stress, r.love_weber_zz, r.love_weber_lateral,
                       r.volumetric_strain, r.unbalanced_force);
  }
  return out;
}

std::string TriaxialTest::radius_profile_csv() const {
  std::string out = "height_fraction [-],radius_at_shear_start [m],radius_at_end [m]\n";
  if (!membrane_) return out;
  const std::vector<double>& now = membrane_->slice_radius();
  const std::size_t n = std::min(now.size(), radius_at_shear_start_.size());
  for (std::size_t k = 0; k < n; ++k) {
    out += fmt::format("{},{},{}\n", (static_cast<double>(k) + 0.5) / static_cast<double>(n),
                       radius_at_shear_start_[k], now[k]);
  }
  return out;
}

}  // namespace micpdem
