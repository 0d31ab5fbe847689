#include "lab/heap_profile.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <stdexcept>

namespace micpdem {

namespace {

void check_inputs(const std::vector<Vec3>& centers, const std::vector<double>& radii,
                  double bin_width) {
  if (centers.size() != radii.size()) {
    throw std::invalid_argument(
        fmt::format("heap profile: {} centres but {} radii", centers.size(), radii.size()));
  }
  if (!std::isfinite(bin_width) || bin_width <= 0) {
    throw std::invalid_argument(
        fmt::format("heap profile: bin width {} must be a positive finite number", bin_width));
  }
}

// Bins (index -> highest grain top above the floor) into points in increasing index.
std::vector<SurfacePoint> to_points(const std::map<std::int64_t, double>& bins, double bin_width) {
  std::vector<SurfacePoint> points;
  points.reserve(bins.size());
  for (const auto& [index, height] : bins) {
    points.push_back({(static_cast<double>(index) + 0.5) * bin_width, height});
  }
  return points;
}

void add_to_bin(std::map<std::int64_t, double>& bins, double coordinate, double bin_width,
                double top) {
  const auto index = static_cast<std::int64_t>(std::floor(coordinate / bin_width));
  auto [it, inserted] = bins.try_emplace(index, top);
  if (!inserted) it->second = std::max(it->second, top);
}

// Basis of the cubic in xi: zeta = mu a(xi) + eta b(xi).
double basis_mu(double xi) {
  return xi - 2 * xi * xi + xi * xi * xi;
}
double basis_eta(double xi) {
  return 3 * xi * xi - 2 * xi * xi * xi;
}

struct LFit {
  double sse = std::numeric_limits<double>::infinity();
  double mu = 0, eta = 0;
};

// Best (mu, eta) for a given l and the sum of squared height residuals over all points (points
// beyond the toe predicted at 0).
LFit fit_for_l(const std::vector<double>& r, const std::vector<double>& h, double l) {
  double saa = 0, sab = 0, sbb = 0, sah = 0, sbh = 0, outside = 0;
  std::size_t inside = 0;
  for (std::size_t i = 0; i < r.size(); ++i) {
    if (r[i] > l) {
      outside += h[i] * h[i];
      continue;
    }
    const double xi = (l - r[i]) / l;
    const double a = l * basis_mu(xi), b = l * basis_eta(xi);
    saa += a * a;
    sab += a * b;
    sbb += b * b;
    sah += a * h[i];
    sbh += b * h[i];
    ++inside;
  }
  LFit fit;
  const double det = saa * sbb - sab * sab;
  if (inside < 2 || !(det > 1e-12 * saa * sbb)) return fit;  // singular: never chosen
  fit.mu = (sah * sbb - sbh * sab) / det;
  fit.eta = (sbh * saa - sah * sab) / det;
  // The residuals directly (not from the normal equations), so that an exact fit gives ~0.
  double sse = outside;
  for (std::size_t i = 0; i < r.size(); ++i) {
    if (r[i] > l) continue;
    const double xi = (l - r[i]) / l;
    const double e = l * (fit.mu * basis_mu(xi) + fit.eta * basis_eta(xi)) - h[i];
    sse += e * e;
  }
  fit.sse = sse;
  return fit;
}

}  // namespace

std::vector<SurfacePoint> radial_surface_profile(const std::vector<Vec3>& centers,
                                                 const std::vector<double>& radii, Vec3 axis_point,
                                                 double bin_width) {
  check_inputs(centers, radii, bin_width);
  std::map<std::int64_t, double> bins;
  for (std::size_t i = 0; i < centers.size(); ++i) {
    const double d = std::hypot(centers[i].x() - axis_point.x(), centers[i].y() - axis_point.y());
    add_to_bin(bins, d, bin_width, centers[i].z() + radii[i] - axis_point.z());
  }
  return to_points(bins, bin_width);
}

std::vector<SurfacePoint> strip_surface_profile(const std::vector<Vec3>& centers,
                                                const std::vector<double>& radii, Vec3 axis_point,
                                                double bin_width, double strip_half_width) {
  check_inputs(centers, radii, bin_width);
  if (!std::isfinite(strip_half_width) || strip_half_width <= 0) {
    throw std::invalid_argument(fmt::format(
        "heap profile: strip half-width {} must be a positive finite number", strip_half_width));
  }
  std::map<std::int64_t, double> bins;
  for (std::size_t i = 0; i < centers.size(); ++i) {
    if (!(std::abs(centers[i].y() - axis_point.y()) < strip_half_width)) continue;
    add_to_bin(bins, centers[i].x() - axis_point.x(), bin_width,
               centers[i].z() + radii[i] - axis_point.z());
  }
  return to_points(bins, bin_width);
}

double cubic_max_slope(double mu, double eta) {
  // s(xi) = mu + 2 (3 eta - 2 mu) xi + 3 (mu - 2 eta) xi^2; s(0) = mu, s(1) = 0.
  double best = std::max(mu, 0.0);
  const double c2 = 3 * (mu - 2 * eta);
  const double c1 = 2 * (3 * eta - 2 * mu);
  if (c2 != 0) {
    const double xi = -c1 / (2 * c2);
    if (xi > 0 && xi < 1) best = std::max(best, mu + c1 * xi + c2 * xi * xi);
  }
  return best;
}

double fitted_height(const HeapFit& fit, double radius) {
  const double r = std::abs(radius);
  const double l = fit.base_half_width;
  if (!(l > 0) || r > l) return 0;
  const double xi = (l - r) / l;
  return l * (fit.mu * basis_mu(xi) + fit.eta * basis_eta(xi));
}

HeapFit fit_heap_profile(const std::vector<SurfacePoint>& profile) {
  if (profile.empty()) throw std::invalid_argument("heap fit: the profile has no points");
  std::vector<double> r, h;
  r.reserve(profile.size());
  h.reserve(profile.size());
  double h_max = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < profile.size(); ++i) {
    const auto& p = profile[i];
    if (!std::isfinite(p.radius) || !std::isfinite(p.height)) {
      throw std::invalid_argument(fmt::format(
          "heap fit: point {} (radius {}, height {}) is not finite", i, p.radius, p.height));
    }
    r.push_back(std::abs(p.radius));
    h.push_back(p.height);
    h_max = std::max(h_max, p.height);
  }
  if (!(h_max > 0)) throw std::invalid_argument("heap fit: no point has a positive height");

  const double l_max = *std::max_element(r.begin(), r.end());
  double l_min = 0;
  for (std::size_t i = 0; i < r.size(); ++i) {
    if (h[i] > 0.5 * h_max) l_min = std::max(l_min, r[i]);
  }
  // A heap whose high points all sit on the axis: start the search a little off zero.
  if (!(l_min > 0)) l_min = 1e-3 * l_max;
  if (!(l_max > 0)) throw std::invalid_argument("heap fit: all points lie on the axis");

  // Coarse scan.
  constexpr int kScan = 200;
  std::vector<double> ls(kScan);
  std::vector<LFit> fits(kScan);
  int best = 0;
  for (int k = 0; k < kScan; ++k) {
    ls[k] = l_min + (l_max - l_min) * k / (kScan - 1);
    fits[k] = fit_for_l(r, h, ls[k]);
    if (fits[k].sse < fits[best].sse) best = k;
  }
  if (!std::isfinite(fits[best].sse)) {
    throw std::invalid_argument("heap fit: too few distinct points inside the heap for the cubic");
  }
  double l_best = ls[best];
  LFit fit_best = fits[best];

  // Golden-section refinement between the neighbours of the best scan value.
  double lo = ls[std::max(best - 1, 0)], hi = ls[std::min(best + 1, kScan - 1)];
  if (hi > lo) {
    const double g = (std::sqrt(5.0) - 1) / 2;
    double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo);
    LFit f1 = fit_for_l(r, h, x1), f2 = fit_for_l(r, h, x2);
    for (int it = 0; it < 200 && hi - lo > 1e-15 * l_max; ++it) {
      if (f1.sse <= f2.sse) {
        hi = x2;
        x2 = x1;
        f2 = f1;
        x1 = hi - g * (hi - lo);
        f1 = fit_for_l(r, h, x1);
      } else {
        lo = x1;
        x1 = x2;
        f1 = f2;
        x2 = lo + g * (hi - lo);
        f2 = fit_for_l(r, h, x2);
      }
    }
    const double l_ref = f1.sse <= f2.sse ? x1 : x2;
    const LFit& f_ref = f1.sse <= f2.sse ? f1 : f2;
    if (f_ref.sse < fit_best.sse) {
      l_best = l_ref;
      fit_best = f_ref;
    }
  }

  HeapFit fit;
  fit.base_half_width = l_best;
  fit.mu = fit_best.mu;
  fit.eta = fit_best.eta;
  fit.height = fit.eta * l_best;
  fit.theta = std::atan(cubic_max_slope(fit.mu, fit.eta));
  fit.rmse = std::sqrt(fit_best.sse / static_cast<double>(r.size()));
  fit.points = r.size();

  // The cone's slope over the points between 20 % and 80 % of the fitted height.
  double n = 0, sr = 0, sh = 0;
  for (std::size_t i = 0; i < r.size(); ++i) {
    if (h[i] >= 0.2 * fit.height && h[i] <= 0.8 * fit.height) {
      n += 1;
      sr += r[i];
      sh += h[i];
    }
  }
  fit.repose_angle = std::numeric_limits<double>::quiet_NaN();
  if (n >= 2) {
    const double rm = sr / n, hm = sh / n;
    double srr = 0, srh = 0;
    for (std::size_t i = 0; i < r.size(); ++i) {
      if (h[i] >= 0.2 * fit.height && h[i] <= 0.8 * fit.height) {
        srr += (r[i] - rm) * (r[i] - rm);
        srh += (r[i] - rm) * (h[i] - hm);
      }
    }
    if (srr > 0) fit.repose_angle = std::atan(-srh / srr);
  }
  return fit;
}

std::string heap_profile_csv(const std::vector<SurfacePoint>& profile, const HeapFit& fit) {
  std::string out = "radius [m],height [m],fitted_height [m]\n";
  for (const auto& p : profile) {
    out += fmt::format("{},{},{}\n", p.radius, p.height, fitted_height(fit, p.radius));
  }
  return out;
}

}  // namespace micpdem
