#include "lab/heap.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "lab/lab_support.hpp"

namespace micpdem {

HeapTest::HeapTest(const HeapConfig& config, Simulation& sim) : config_(config) {
  mould_ = find_wall(sim, config.mould, config.strip_profile ? "slump" : "heap",
                     config.strip_profile ? "walls" : "mould");
  floor_ = find_wall(sim, config.floor, config.strip_profile ? "slump" : "heap", "floor");
  if (!config.floor_material.empty()) set_floor_material(sim);
  for (const std::string& name : config.remove_at_start) {
    for (Wall& w : sim.walls()) {
      if (w.name == name) w.removal_time = sim.time();
    }
  }
  for (const std::string& name : config.also_removed) also_removed_.push_back(find_wall(sim, name, "slump", "walls"));
  const Wall& mould = sim.walls()[mould_];
  axis_point_ = Vec3(mould.origin.x(), mould.origin.y(), sim.walls()[floor_].origin.z());
  if (config.axis_at_centroid && sim.particles().size() > 0) {
    Vec3 sum = Vec3::Zero();
    for (const Vec3& x : sim.particles().position) sum += x;
    sum /= static_cast<double>(sim.particles().size());
    axis_point_.x() = sum.x();
    axis_point_.y() = sum.y();
  }
  bin_width_ = config.bin_width > 0 ? config.bin_width : measure_sample(sim.particles()).d50;
  start_step_ = sim.step_count();
  settle_start_ = sim.time();
}

void HeapTest::set_floor_material(Simulation& sim) {
  const std::string table = config_.strip_profile ? "slump" : "heap";
  const std::vector<Material>& materials = sim.materials().materials();
  std::string names;
  for (std::size_t m = 0; m < materials.size(); ++m) {
    if (materials[m].name != config_.floor_material) {
      names += (names.empty() ? "" : ", ") + materials[m].name;
      continue;
    }
    // The time step was chosen for the stiffness of the grains' own contacts; a stiffer floor
    // would need a smaller one.
    double grain_modulus = 0;
    for (MaterialIndex g : sim.particles().material) {
      grain_modulus = std::max(grain_modulus, materials[g].contact_modulus);
    }
    if (materials[m].contact_modulus > grain_modulus) {
      throw InputError(fmt::format(
          "[{}] key 'floor_material' = \"{}\": its contact_modulus {:g} Pa exceeds the grains' "
          "({:g} Pa), for which the time step was set: give the floor material a contact_modulus "
          "<= {:g} Pa",
          table, config_.floor_material, materials[m].contact_modulus, grain_modulus,
          grain_modulus));
    }
    sim.walls()[floor_].material = static_cast<MaterialIndex>(m);
    return;
  }
  throw InputError(fmt::format("[{}] key 'floor_material' = \"{}\": no [[material]] has that name "
                               "(materials: {})",
                               table, config_.floor_material, names));
}

std::string HeapTest::phase() const {
  switch (phase_) {
    case Phase::kSettle:
      return "settle";
    case Phase::kLift:
      return "lift";
    case Phase::kRest:
      return "rest";
    case Phase::kDone:
      break;
  }
  return "done";
}

void HeapTest::measure(Simulation& sim, double threshold) {
  const ParticleStore& p = sim.particles();
  if (config_.strip_profile) {
    const double half_width = config_.strip_half_width > 0
                                  ? config_.strip_half_width
                                  : std::numeric_limits<double>::max();
    profile_ = strip_surface_profile(p.position, p.radius, axis_point_, bin_width_, half_width);
  } else {
    profile_ = radial_surface_profile(p.position, p.radius, axis_point_, bin_width_);
  }
  HeapMeasurement m;
  m.threshold = threshold;
  m.time = sim.time();
  m.step = sim.step_count();
  m.fit = fit_heap_profile(profile_);
  measurements_.push_back(m);
}

bool HeapTest::update(Simulation& sim) {
  if (phase_ == Phase::kDone) return true;
  const std::uint64_t steps = sim.step_count() - start_step_;
  if (steps >= config_.max_steps) {
    if (phase_ == Phase::kRest && measurements_.empty()) measure(sim, sim.unbalanced_force_ratio());
    end_reason_ = fmt::format("max_steps in phase {}", phase());
    phase_ = Phase::kDone;
    return true;
  }
  Wall& mould = sim.walls()[mould_];
  if (phase_ == Phase::kLift) {
    // Removed once its lower end is above every grain.
    double top = -std::numeric_limits<double>::infinity();
    const ParticleStore& p = sim.particles();
    for (std::size_t i = 0; i < p.size(); ++i) top = std::max(top, p.position[i].z() + p.radius[i]);
    if (mould.origin.z() > top) {
      mould.removal_time = sim.time();
      // Fits start one interval after the mould is clear: counting from the start of the lift
      // made them catch up one per step, and two fits a step apart always "agree".
      next_measure_ = sim.time() + config_.measure_interval;
      phase_ = Phase::kRest;
    }
    return false;
  }
  if (phase_ == Phase::kRest) {
    const bool fixed_time = config_.profile_time_after_removal > 0;
    const bool at_profile_time =
        fixed_time && sim.time() - lift_time_ >= config_.profile_time_after_removal;
    if (!at_profile_time && sim.time() < next_measure_) return false;
    if (!at_profile_time) next_measure_ += config_.measure_interval;
    const double ratio = sim.unbalanced_force_ratio();
    measure(sim, ratio);
    const std::size_t n = measurements_.size();
    bool agree = false;
    if (n >= 2 && ratio == ratio && ratio < config_.rest_unbalanced_force) {
      const HeapFit& a = measurements_[n - 2].fit;
      const HeapFit& b = measurements_[n - 1].fit;
      agree = std::abs(a.theta - b.theta) <= config_.theta_tolerance &&
              std::abs(a.eta - b.eta) <= config_.eta_tolerance;
    }
    if (at_profile_time) {
      // Read at the given time; "converged" says whether the shape had also come to rest.
      converged_ = agree;
      end_reason_ = "profile_time_after_removal reached";
      phase_ = Phase::kDone;
      return true;
    }
    if (agree && !fixed_time) {
      converged_ = true;
      end_reason_ = "profile converged";
      phase_ = Phase::kDone;
      return true;
    }
    if (!fixed_time && sim.time() - lift_time_ > config_.max_time_after_removal) {
      end_reason_ = "max_time_after_removal reached before the profile converged";
      phase_ = Phase::kDone;
      return true;
    }
    return false;
  }
  if (steps % config_.check_interval != 0) return false;
  const double ratio = sim.unbalanced_force_ratio();
  if (phase_ == Phase::kSettle) {
    const double settled_for = sim.time() - settle_start_;
    if ((settled_for >= config_.settle_min_time && ratio == ratio &&
         ratio < config_.settle_unbalanced_force) ||
        settled_for >= config_.settle_max_time) {
      lift_time_ = sim.time();
      next_measure_ = sim.time() + config_.measure_interval;
      if (config_.lift_speed > 0) {
        mould.velocity = Vec3(0, 0, config_.lift_speed);
        mould.motion_start_time = sim.time();
        phase_ = Phase::kLift;
      } else {
        mould.removal_time = sim.time();
        phase_ = Phase::kRest;
      }
      for (std::size_t w : also_removed_) sim.walls()[w].removal_time = sim.time();
    }
    return false;
  }
  return false;
}

std::string HeapTest::convergence_csv() const {
  std::string out =
      "unbalanced_force_ratio [-],time [s],step,theta [deg],eta [-],mu [-],base_half_width "
      "[m],height [m],"
      "rmse [m],repose_angle [deg]\n";
  for (const HeapMeasurement& m : measurements_) {
    out += fmt::format("{},{},{},{},{},{},{},{},{},{}\n", m.threshold, m.time, m.step,
                       m.fit.theta * 180.0 / M_PI, m.fit.eta, m.fit.mu, m.fit.base_half_width,
                       m.fit.height, m.fit.rmse, m.fit.repose_angle * 180.0 / M_PI);
  }
  return out;
}

}  // namespace micpdem
