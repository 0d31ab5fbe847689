#pragma once
#include <cstddef>
#include <string>
#include <vector>

#include "core/types.hpp"

namespace micpdem {

// Heap shape (model-spec section 7): the surface profile of a heap of spheres resting on a floor
// and the fit of the section-7 cubic to it.

struct SurfacePoint {
  double radius;  // m: distance from the heap axis (signed for a strip profile)
  double height;  // m: surface height above the floor
};

// Surface profile of a heap of spheres resting on a floor at z = axis_point.z(), axis vertical
// through (axis_point.x(), axis_point.y()). Grains are binned by the horizontal distance of their
// centre from the axis (all azimuths): bin i holds distances in [i w, (i + 1) w) with w =
// bin_width. The point of a bin has radius = its centre (i + 0.5) w and height = max(z + r) -
// floor_z over its grains; empty bins are skipped. Points come in increasing radius.
// Throws std::invalid_argument when the sizes of centers and radii differ or bin_width is not a
// positive finite number.
std::vector<SurfacePoint> radial_surface_profile(const std::vector<Vec3>& centers,
                                                 const std::vector<double>& radii, Vec3 axis_point,
                                                 double bin_width);

// Two-sided profile along x ("both sides" of the heap): only grains with |y - axis_y| <
// strip_half_width count; they are binned by the SIGNED offset s = x - axis_x, bin i holding s in
// [i w, (i + 1) w) (i negative on the -x side), radius = (i + 0.5) w. Heights and ordering as in
// radial_surface_profile. Throws std::invalid_argument as there, or when strip_half_width is not
// a positive finite number.
std::vector<SurfacePoint> strip_surface_profile(const std::vector<Vec3>& centers,
                                                const std::vector<double>& radii, Vec3 axis_point,
                                                double bin_width, double strip_half_width);

struct HeapFit {
  double base_half_width = 0;  // l, m
  double height = 0;           // h = eta l, m
  double mu = 0, eta = 0;      // cubic parameters (model-spec section 7)
  double theta = 0;            // rad: arctan of the largest slope dzeta/dxi of the cubic on [0, 1]
  double rmse = 0;             // m: root mean square of (fitted - measured) height, all points
  // rad: a cone's slope for comparison: arctan of minus the slope of the linear least-squares
  // fit of height vs |radius| over the points with 0.2 h <= height <= 0.8 h (h the fitted height
  // above); NaN when fewer than two distinct radii fall in that band.
  double repose_angle = 0;
  std::size_t points = 0;  // profile points used by the fit (all of them)
};

// Fits zeta = mu xi + (3 eta - 2 mu) xi^2 + (mu - 2 eta) xi^3 with xi = (l - |r|) / l (toe xi = 0
// at |r| = l, axis xi = 1) and zeta = height / l. |r| is used, so a two-sided strip profile is
// folded onto one side and both flanks are fitted together.
//
// For a given l the model is linear in (mu, eta): height = l [mu (xi - 2 xi^2 + xi^3) +
// eta (3 xi^2 - 2 xi^3)]; the 2x2 normal equations are solved in closed form over the points
// with |r| <= l. Every profile point counts in the objective: a point beyond the toe (|r| > l)
// is predicted at height 0, so a short l cannot win by dropping points, and the objective is
// continuous in l (the cubic is 0 at the toe). l minimises that RMSE over [l_min, l_max]:
// l_max = the largest |r| of any point, l_min = the largest |r| of the points higher than half
// the highest point (the heap reaches at least that far); a coarse scan of 200 equally spaced
// values is refined by golden-section search between the neighbours of the best scan value,
// and the better of the scan and the refinement is kept. An l whose 2x2 system is singular (fewer
// than two distinct points inside) is never chosen. The search never goes beyond the outermost
// point: a profile should extend past the toe.
//
// Throws std::invalid_argument when the profile is empty, holds a non-finite value, or no point
// has positive height.
HeapFit fit_heap_profile(const std::vector<SurfacePoint>& profile);

// Height of the fitted cubic at distance |radius| from the axis (0 beyond the toe).
double fitted_height(const HeapFit& fit, double radius);

// CSV text: the header "radius [m],height [m],fitted_height [m]", then one row per profile point
// (shortest round-trip decimal form), fitted_height from fitted_height(fit, radius).
std::string heap_profile_csv(const std::vector<SurfacePoint>& profile, const HeapFit& fit);

// Largest slope dzeta/dxi = mu + 2 (3 eta - 2 mu) xi + 3 (mu - 2 eta) xi^2 of the cubic over
// xi in [0, 1]: at an end (mu at the toe, 0 at the apex) or at the stationary point when it lies
// inside.
double cubic_max_slope(double mu, double eta);

}  // namespace micpdem
