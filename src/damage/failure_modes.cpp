#include "damage/failure_modes.hpp"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numeric>

#include "damage/grain_strain.hpp"

namespace micpdem {

PlaneFit fit_plane(const std::vector<Vec3>& points) {
  PlaneFit fit;
  fit.points = points.size();
  if (points.size() < FailureThresholds::kMinCrackPoints) return fit;
  for (const Vec3& p : points) fit.centroid += p;
  fit.centroid /= static_cast<double>(points.size());
  Mat3 covariance = Mat3::Zero();
  for (const Vec3& p : points) covariance += (p - fit.centroid) * (p - fit.centroid).transpose();
  covariance /= static_cast<double>(points.size());
  const Eigen::SelfAdjointEigenSolver<Mat3> solver(covariance);
  const Eigen::Vector3d lambda = solver.eigenvalues();  // ascending
  fit.normal = solver.eigenvectors().col(0).normalized();
  if (fit.normal.z() < 0) fit.normal = -fit.normal;
  fit.dip_deg = std::acos(std::clamp(fit.normal.z(), 0.0, 1.0)) * 180.0 / M_PI;
  fit.planarity = lambda(1) > 0 ? 1.0 - lambda(0) / lambda(1) : 0.0;
  fit.valid = true;
  return fit;
}

double fraction_within_band(const std::vector<Vec3>& points, const PlaneFit& plane,
                            double half_width) {
  if (points.empty() || !plane.valid) return 0;
  std::size_t inside = 0;
  for (const Vec3& p : points)
    inside += std::abs((p - plane.centroid).dot(plane.normal)) <= half_width;
  return static_cast<double>(inside) / static_cast<double>(points.size());
}

ColumnGeometry column_geometry(const std::vector<Vec3>& reference,
                               const std::vector<double>& radius) {
  ColumnGeometry c;
  if (reference.empty()) return c;
  double diameter_sum = 0;
  c.bottom = reference[0].z() - radius[0];
  c.top = reference[0].z() + radius[0];
  for (std::size_t i = 0; i < reference.size(); ++i) {
    c.axis_x += reference[i].x();
    c.axis_y += reference[i].y();
    c.bottom = std::min(c.bottom, reference[i].z() - radius[i]);
    c.top = std::max(c.top, reference[i].z() + radius[i]);
    diameter_sum += 2 * radius[i];
  }
  const double n = static_cast<double>(reference.size());
  c.axis_x /= n;
  c.axis_y /= n;
  c.mean_grain_diameter = diameter_sum / n;
  for (std::size_t i = 0; i < reference.size(); ++i) {
    c.radius = std::max(
        c.radius, std::hypot(reference[i].x() - c.axis_x, reference[i].y() - c.axis_y) + radius[i]);
  }
  return c;
}

namespace {
double median(std::vector<double> v) {
  if (v.empty()) return 0;
  const std::size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid), v.end());
  const double upper = v[mid];
  if (v.size() % 2) return upper;
  return 0.5 * (upper + *std::max_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid)));
}
}  // namespace

Bulging bulging(const std::vector<Vec3>& reference, const std::vector<Vec3>& current,
                const ColumnGeometry& column) {
  Bulging b;
  if (reference.empty() || column.radius <= 0) return b;
  double cx = 0, cy = 0;
  for (const Vec3& x : current) {
    cx += x.x();
    cy += x.y();
  }
  cx /= static_cast<double>(current.size());
  cy /= static_cast<double>(current.size());
  std::vector<double> mid, ends;
  const double h = column.height();
  for (std::size_t i = 0; i < reference.size(); ++i) {
    const double r0 =
        std::hypot(reference[i].x() - column.axis_x, reference[i].y() - column.axis_y);
    // Outer grains: centres within one mean diameter (plus a radius) of the outer surface.
    if (r0 < column.radius - 1.5 * column.mean_grain_diameter) continue;
    const double growth =
        (std::hypot(current[i].x() - cx, current[i].y() - cy) - r0) / column.radius;
    const double height = (reference[i].z() - column.bottom) / h;
    if (height >= 1.0 / 3.0 && height <= 2.0 / 3.0) mid.push_back(growth);
    if (height <= 1.0 / 6.0 || height >= 5.0 / 6.0) ends.push_back(growth);
  }
  b.mid_height_growth = median(mid);
  b.end_growth = median(ends);
  b.index = b.mid_height_growth - b.end_growth;
  return b;
}

std::string radius_profile_csv(const std::vector<Vec3>& reference, const std::vector<Vec3>& current,
                               const std::vector<double>& radius, const ColumnGeometry& column,
                               std::size_t slices) {
  std::string out = "height_fraction [-],radius_at_load_start [m],radius_at_end [m]\n";
  if (reference.empty() || current.size() != reference.size() || column.radius <= 0 ||
      slices == 0) {
    return out;
  }
  double cx = 0, cy = 0;
  for (const Vec3& x : current) {
    cx += x.x();
    cy += x.y();
  }
  cx /= static_cast<double>(current.size());
  cy /= static_cast<double>(current.size());
  std::vector<std::vector<double>> before(slices), after(slices);
  const double h = column.height();
  for (std::size_t i = 0; i < reference.size(); ++i) {
    const double r0 =
        std::hypot(reference[i].x() - column.axis_x, reference[i].y() - column.axis_y);
    if (r0 < column.radius - 1.5 * column.mean_grain_diameter) continue;  // as bulging()
    const double height = std::clamp((reference[i].z() - column.bottom) / h, 0.0, 1.0);
    const std::size_t k =
        std::min(slices - 1, static_cast<std::size_t>(height * static_cast<double>(slices)));
    before[k].push_back(r0 + radius[i]);
    after[k].push_back(std::hypot(current[i].x() - cx, current[i].y() - cy) + radius[i]);
  }
  for (std::size_t k = 0; k < slices; ++k) {
    const double fraction = (static_cast<double>(k) + 0.5) / static_cast<double>(slices);
    if (before[k].empty()) {
      out += fmt::format("{},nan,nan\n", fraction);
    } else {
      out += fmt::format("{},{},{}\n", fraction, median(before[k]), median(after[k]));
    }
  }
  return out;
}

std::vector<std::uint8_t> detached_grains(
    const std::vector<Vec3>& position, const std::vector<double>& radius,
    const std::vector<std::pair<std::uint32_t, std::uint32_t>>& intact_bonds, double tolerance) {
  const std::size_t n = position.size();
  std::vector<std::uint32_t> parent(n);
  std::iota(parent.begin(), parent.end(), 0u);
  auto root = [&](std::uint32_t i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };
  auto join = [&](std::uint32_t a, std::uint32_t b) {
    a = root(a);
    b = root(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  };
  for (const auto& [a, b] : pairs_within(position, radius, 1.0 + tolerance)) join(a, b);
  for (const auto& [a, b] : intact_bonds) join(a, b);
  std::vector<std::size_t> size(n, 0);
  for (std::uint32_t i = 0; i < n; ++i) ++size[root(i)];
  const std::uint32_t main =
      static_cast<std::uint32_t>(std::max_element(size.begin(), size.end()) - size.begin());
  std::vector<std::uint8_t> out(n);
  for (std::uint32_t i = 0; i < n; ++i) out[i] = root(i) != main;
  return out;
}

void classify(FailureMetrics& m) {
  using T = FailureThresholds;
  m.modes.clear();
  const PlaneFit& p = m.crack_plane;
  const bool localised =
      p.valid && m.localisation >= T::kMinLocalisation && p.planarity >= T::kMinPlanarity;
  if (localised && p.dip_deg >= T::kMinSplitDipDeg) m.modes.push_back("vertical split");
  if (localised && p.dip_deg >= T::kMinShearDipDeg && p.dip_deg < T::kMinSplitDipDeg) {
    m.modes.push_back("shear band");
  }
  if (m.bulging.index >= T::kMinBulgingIndex) m.modes.push_back("bulging");
  if (m.spalled_fraction >= T::kMinSpalledFraction) m.modes.push_back("spalling");
  if (m.modes.empty()) {
    m.classification = "none";
  } else if (m.modes.size() == 1) {
    m.classification = m.modes[0];
  } else {
    m.classification = "mixed";
  }
}

}  // namespace micpdem
