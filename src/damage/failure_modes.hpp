#pragma once
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "core/types.hpp"

namespace micpdem {

// Plane through a point cloud by principal components: the normal is the direction of least
// spread (eigenvector of the smallest eigenvalue of the covariance).
struct PlaneFit {
  bool valid = false;  // at least kMinCrackPoints points
  std::size_t points = 0;
  Vec3 centroid = Vec3::Zero();
  Vec3 normal = Vec3::UnitZ();  // unit, n_z >= 0
  // Angle between the plane and the horizontal (deg): 90 = vertical (splitting), 0 = horizontal.
  double dip_deg = 0;
  // 1 - lambda_min / lambda_mid: 1 for points on a plane, 0 for an isotropic cloud.
  double planarity = 0;
};
PlaneFit fit_plane(const std::vector<Vec3>& points);

// Fraction of the points within half_width (m) of the plane.
double fraction_within_band(const std::vector<Vec3>& points, const PlaneFit& plane,
                            double half_width);

// The column in the reference state: vertical axis through the grains' mean (x, y).
struct ColumnGeometry {
  double axis_x = 0, axis_y = 0;
  double bottom = 0, top = 0;  // m, lowest and highest grain surface
  double radius = 0;           // m, largest radial extent of a grain
  double mean_grain_diameter = 0;
  double height() const { return top - bottom; }
};
ColumnGeometry column_geometry(const std::vector<Vec3>& reference,
                               const std::vector<double>& radius);

// Radial growth of the outer grains (reference radial distance within one mean grain diameter of
// the column radius): median (r - r0) / R over the middle third of the height, and over the top
// and bottom sixths (by reference height); the current axis is the current mean (x, y) of all
// grains. bulging_index = mid - ends (> 0: the middle grew more than the ends).
struct Bulging {
  double mid_height_growth = 0, end_growth = 0, index = 0;
};
Bulging bulging(const std::vector<Vec3>& reference, const std::vector<Vec3>& current,
                const ColumnGeometry& column);

// The bulging profile: the outer grains (as for bulging()) in `slices` equal slices of the
// reference height; per slice the median outer radius (radial distance from the axis + grain
// radius) in the reference state (reference axis) and now (current mean axis); NaN for a slice
// without an outer grain. As CSV: height_fraction [-], radius_at_load_start [m], radius_at_end [m].
std::string radius_profile_csv(const std::vector<Vec3>& reference, const std::vector<Vec3>& current,
                               const std::vector<double>& radius, const ColumnGeometry& column,
                               std::size_t slices = 12);

// Grains connected by contact (centre distance <= (1 + tolerance)(r_1 + r_2)) or by an intact
// bond. Returns, per grain, 1 if it is outside the largest connected group.
std::vector<std::uint8_t> detached_grains(
    const std::vector<Vec3>& position, const std::vector<double>& radius,
    const std::vector<std::pair<std::uint32_t, std::uint32_t>>& intact_bonds, double tolerance);

// Classification thresholds: fixed, documented in docs/damage.md (not tuned per example).
struct FailureThresholds {
  static constexpr std::size_t kMinCrackPoints = 20;  // fewer cracks: no crack plane
  // Band around the crack plane: half-width as a fraction of the column diameter.
  static constexpr double kBandHalfWidthOverDiameter = 0.1;
  static constexpr double kMinLocalisation = 0.5;      // fraction of cracks within the band
  static constexpr double kMinPlanarity = 0.3;         // crack cloud flat enough to be a plane
  static constexpr double kMinSplitDipDeg = 70.0;      // steeper: vertical split
  static constexpr double kMinShearDipDeg = 25.0;      // 25-70 deg: shear band
  static constexpr double kMinBulgingIndex = 0.01;     // mid-height grows 1 % of R more than ends
  static constexpr double kMinSpalledFraction = 0.01;  // 1 % of the grains detached
};

struct FailureMetrics {
  PlaneFit crack_plane;
  std::string crack_source;  // "broken_bonds" or "separated_pairs"
  double localisation = 0;   // fraction of the crack points in the band around the plane
  Bulging bulging;
  double spalled_fraction = 0;  // grains detached that belonged to the main body at the reference
  std::vector<std::string> modes;  // each mode whose criterion holds
  std::string classification;      // one of modes, "mixed" if several, "none" if none
};

// Applies the thresholds to the measured numbers (fills modes and classification).
void classify(FailureMetrics& metrics);

}  // namespace micpdem
