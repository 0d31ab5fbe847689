#include "lab/membrane.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace micpdem {

PressureMembrane::PressureMembrane(int slices, int sectors) : slices_(slices), sectors_(sectors) {
  if (slices < 1 || sectors < 3) {
    throw std::invalid_argument("a pressure membrane needs >= 1 slice and >= 3 sectors");
  }
}

namespace {
int slice_of(double z, double z_bottom, double dz, int slices) {
  return std::clamp(static_cast<int>(std::floor((z - z_bottom) / dz)), 0, slices - 1);
}
}  // namespace

void PressureMembrane::select(const Simulation& sim, double z_bottom, double z_top) {
  const ParticleStore& p = sim.particles();
  const double dz = (z_top - z_bottom) / slices_;
  // Slice centroids first: the radial direction is taken about each slice's own axis, so a
  // column that tilts or shears sideways is still pressed normal to its surface.
  std::vector<Eigen::Vector2d> sum(static_cast<std::size_t>(slices_), Eigen::Vector2d::Zero());
  std::vector<double> count(static_cast<std::size_t>(slices_), 0.0);
  for (ParticleId id = 0; id < p.size(); ++id) {
    const Vec3& x = p.position[p.index_of(id)];
    if (x.z() < z_bottom || x.z() > z_top) continue;
    const int k = slice_of(x.z(), z_bottom, dz, slices_);
    sum[k] += Eigen::Vector2d(x.x(), x.y());
    count[k] += 1;
  }
  axis_.assign(static_cast<std::size_t>(slices_), Eigen::Vector2d::Zero());
  for (int k = 0; k < slices_; ++k) {
    if (count[k] > 0) axis_[k] = sum[k] / count[k];
  }
  // Outermost grain per bin; ties go to the lower id (ids are visited in order), so the choice
  // does not depend on the storage order. The grain that carried a bin before keeps it unless
  // another reaches further by more than kHysteresis of its radius: without that, two grains
  // of nearly equal reach swap the load back and forth at every choice and the sample never
  // comes to rest (unbalanced force 0.025 instead of 0.002 on the small test sample).
  constexpr double kHysteresis = 0.1;
  const std::size_t bins = static_cast<std::size_t>(slices_) * sectors_;
  std::vector<double> reach(bins, -1.0);
  std::vector<ParticleId> chosen(bins, 0);
  std::vector<std::int64_t> bin_of(p.size(), -1);
  std::vector<double> reach_of(p.size(), 0.0);
  for (ParticleId id = 0; id < p.size(); ++id) {
    const std::uint32_t i = p.index_of(id);
    const Vec3& x = p.position[i];
    if (x.z() < z_bottom || x.z() > z_top) continue;
    const int k = slice_of(x.z(), z_bottom, dz, slices_);
    const double dx = x.x() - axis_[k].x(), dy = x.y() - axis_[k].y();
    double angle = std::atan2(dy, dx);
    if (angle < 0) angle += 2.0 * std::numbers::pi;
    const int s =
        std::min(sectors_ - 1, static_cast<int>(angle / (2.0 * std::numbers::pi) * sectors_));
    const double r = std::hypot(dx, dy) + p.radius[i];
    const std::size_t b = static_cast<std::size_t>(k) * sectors_ + s;
    bin_of[id] = static_cast<std::int64_t>(b);
    reach_of[id] = r;
    if (r > reach[b]) {
      reach[b] = r;
      chosen[b] = id;
    }
  }
  if (previous_.size() == bins) {
    for (std::size_t b = 0; b < bins; ++b) {
      const std::int64_t old = previous_[b];
      if (old < 0 || bin_of[old] != static_cast<std::int64_t>(b) || chosen[b] == old) continue;
      const double margin = kHysteresis * p.radius[p.index_of(static_cast<ParticleId>(old))];
      if (reach[b] <= reach_of[old] + margin) chosen[b] = static_cast<ParticleId>(old);
    }
  }
  previous_.assign(bins, -1);
  for (std::size_t b = 0; b < bins; ++b) {
    if (reach[b] >= 0) previous_[b] = chosen[b];
  }
  entries_.clear();
  for (std::size_t b = 0; b < bins; ++b) {
    if (reach[b] >= 0) entries_.push_back({chosen[b], static_cast<int>(b / sectors_)});
  }
}

double PressureMembrane::coverage() const {
  return static_cast<double>(entries_.size()) / (static_cast<double>(slices_) * sectors_);
}

std::vector<Simulation::ExternalForce> PressureMembrane::forces(const Simulation& sim,
                                                                double pressure, double z_bottom,
                                                                double z_top) {
  const ParticleStore& p = sim.particles();
  const double dz = (z_top - z_bottom) / slices_;
  const double dtheta = 2.0 * std::numbers::pi / sectors_;
  std::vector<Simulation::ExternalForce> out;
  out.reserve(entries_.size());
  std::vector<double> area(static_cast<std::size_t>(slices_), 0.0);  // sum 1/2 dtheta rho^2
  std::vector<int> filled(static_cast<std::size_t>(slices_), 0);
  for (const Entry& e : entries_) ++filled[e.slice];
  total_radial_force_ = 0;
  loaded_area_ = 0;
  love_weber_term_.setZero();
  for (const Entry& e : entries_) {
    const std::uint32_t i = p.index_of(e.id);
    const Vec3& x = p.position[i];
    const double dx = x.x() - axis_[e.slice].x(), dy = x.y() - axis_[e.slice].y();
    const double r = std::hypot(dx, dy);
    if (!(r > 0)) continue;  // a grain on the axis has no outward direction
    const Vec3 outward(dx / r, dy / r, 0.0);
    const double rho = r + p.radius[i];
    // The pressure on a slice's empty bins goes to its loaded ones, so every slice carries the
    // full pressure over its whole circumference.
    const double bin_area =
        dtheta * rho * dz * static_cast<double>(sectors_) / static_cast<double>(filled[e.slice]);
    const Vec3 force = -pressure * bin_area * outward;
    out.push_back({e.id, force});
    total_radial_force_ += pressure * bin_area;
    loaded_area_ += bin_area;
    // Branch from the contact point (on the grain's outer side) to its centre: -R * outward.
    love_weber_term_ += (-p.radius[i] * outward) * force.transpose();
    area[e.slice] += 0.5 * dtheta * rho * rho;
  }
  love_weber_term_ = 0.5 * (love_weber_term_ + love_weber_term_.transpose()).eval();
  slice_radius_.assign(static_cast<std::size_t>(slices_), 0.0);
  volume_ = 0;
  for (int k = 0; k < slices_; ++k) {
    if (filled[k] == 0) continue;
    // Empty sectors count with the slice's mean: a missing grain is a gap, not a hole to the axis.
    const double cross_section = area[k] * sectors_ / filled[k];
    slice_radius_[k] = std::sqrt(cross_section / std::numbers::pi);
    volume_ += cross_section * dz;
  }
  return out;
}

}  // namespace micpdem
