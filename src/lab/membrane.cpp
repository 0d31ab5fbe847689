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
  // Each grain's bin and reach; then per bin the outermost reach and the candidates near it.
  // Grains are visited in id order, so the lists do not depend on the storage order.
  const std::size_t bins = static_cast<std::size_t>(slices_) * sectors_;
  std::vector<double> best(bins, -1.0), best_radius(bins, 0.0);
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
    const std::size_t b = static_cast<std::size_t>(k) * sectors_ + s;
    const double reach = std::hypot(dx, dy) + p.radius[i];
    bin_of[id] = static_cast<std::int64_t>(b);
    reach_of[id] = reach;
    if (reach > best[b]) {
      best[b] = reach;
      best_radius[b] = p.radius[i];
    }
  }
  std::vector<std::int64_t> index(bins, -1);  // bin -> position in bins_
  bins_.clear();
  filled_.assign(static_cast<std::size_t>(slices_), 0);
  for (std::size_t b = 0; b < bins; ++b) {
    if (best[b] < 0) continue;
    index[b] = static_cast<std::int64_t>(bins_.size());
    Bin bin;
    bin.slice = static_cast<int>(b / sectors_);
    bin.tau = kSoftness * best_radius[b];
    bins_.push_back(bin);
    ++filled_[bin.slice];
  }
  for (ParticleId id = 0; id < p.size(); ++id) {
    if (bin_of[id] < 0) continue;
    const std::size_t b = static_cast<std::size_t>(bin_of[id]);
    Bin& bin = bins_[static_cast<std::size_t>(index[b])];
    if (reach_of[id] >= best[b] - kCandidateDepth * bin.tau) bin.grains.push_back(id);
  }
}

double PressureMembrane::coverage() const {
  return static_cast<double>(bins_.size()) / (static_cast<double>(slices_) * sectors_);
}

std::vector<Simulation::ExternalForce> PressureMembrane::forces(const Simulation& sim,
                                                                double pressure, double z_bottom,
                                                                double z_top) {
  const ParticleStore& p = sim.particles();
  const double dz = (z_top - z_bottom) / slices_;
  const double dtheta = 2.0 * std::numbers::pi / sectors_;
  std::vector<Simulation::ExternalForce> out;
  std::vector<double> area(static_cast<std::size_t>(slices_), 0.0);  // sum 1/2 dtheta rho^2
  total_radial_force_ = 0;
  love_weber_term_.setZero();
  std::vector<double> reach;
  std::vector<Vec3> outward;
  for (const Bin& bin : bins_) {
    reach.clear();
    outward.clear();
    double highest = -1e300;
    for (const ParticleId id : bin.grains) {
      const std::uint32_t i = p.index_of(id);
      const Vec3& x = p.position[i];
      const double dx = x.x() - axis_[bin.slice].x(), dy = x.y() - axis_[bin.slice].y();
      const double r = std::max(std::hypot(dx, dy), 1e-300);
      outward.emplace_back(dx / r, dy / r, 0.0);
      reach.push_back(r + p.radius[i]);
      highest = std::max(highest, reach.back());
    }
    // Smooth maximum: rho = m + tau log sum exp((rho_i - m) / tau); weights = d rho / d rho_i.
    double weight_sum = 0;
    for (const double r : reach) weight_sum += std::exp((r - highest) / bin.tau);
    const double rho = highest + bin.tau * std::log(weight_sum);
    // The slice's empty bins count as its mean, so every slice carries the pressure over its
    // whole circumference: dV/drho_i = (sectors / filled) dtheta rho dz w_i.
    const double scale = static_cast<double>(sectors_) / filled_[bin.slice];
    const double bin_force = pressure * scale * dtheta * rho * dz;
    for (std::size_t k = 0; k < bin.grains.size(); ++k) {
      const double w = std::exp((reach[k] - highest) / bin.tau) / weight_sum;
      const Vec3 force = -bin_force * w * outward[k];
      out.push_back({bin.grains[k], force});
      const double radius = p.radius[p.index_of(bin.grains[k])];
      // Branch from the contact point (on the grain's outer side) to its centre.
      love_weber_term_ += (-radius * outward[k]) * force.transpose();
    }
    total_radial_force_ += bin_force;
    area[bin.slice] += 0.5 * dtheta * rho * rho;
  }
  love_weber_term_ = 0.5 * (love_weber_term_ + love_weber_term_.transpose()).eval();
  slice_radius_.assign(static_cast<std::size_t>(slices_), 0.0);
  volume_ = 0;
  for (int k = 0; k < slices_; ++k) {
    if (filled_[k] == 0) continue;
    const double cross_section = area[k] * sectors_ / filled_[k];
    slice_radius_[k] = std::sqrt(cross_section / std::numbers::pi);
    volume_ += cross_section * dz;
  }
  return out;
}

}  // namespace micpdem
