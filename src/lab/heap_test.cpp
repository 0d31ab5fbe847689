#include "lab/heap_test.hpp"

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
      phase_ = Phase::kRest;
    }
    return false;
  }
  if (phase_ == Phase::kRest && sim.time() >= next_measure_) {
    next_measure_ += config_.measure_interval;
    const double ratio = sim.unbalanced_force_ratio();
    measure(sim, ratio);
    const std::size_t n = measurements_.size();
    if (n >= 2 && ratio == ratio && ratio < config_.rest_unbalanced_force) {
      const HeapFit& a = measurements_[n - 2].fit;
      const HeapFit& b = measurements_[n - 1].fit;
      if (std::abs(a.theta - b.theta) <= config_.theta_tolerance &&
          std::abs(a.eta - b.eta) <= config_.eta_tolerance) {
        converged_ = true;
        end_reason_ = "profile converged";
        phase_ = Phase::kDone;
        return true;
      }
    }
    if (sim.time() - lift_time_ > config_.max_time_after_removal) {
      end_reason_ = "max_time_after_removal reached before the profile converged";
      phase_ = Phase::kDone;
      return true;
    }
    return false;
  }
  if (phase_ == Phase::kRest || steps % config_.check_interval != 0) return false;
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
