// Heap shape (model-spec section 7): surface profiles of sphere sets, the cubic fit recovering
// known heaps (exact, cone, noisy), the cubic's largest slope, the CSV text, bad input.
#include "lab/heap_profile.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

using namespace micpdem;

namespace {

constexpr double kPi = std::numbers::pi;

// For RecordProperty: std::to_string keeps only six decimals.
std::string sci(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3e", x);
  return text;
}

double cubic_zeta(double mu, double eta, double xi) {
  return mu * xi + (3 * eta - 2 * mu) * xi * xi + (mu - 2 * eta) * xi * xi * xi;
}

double cubic_slope(double mu, double eta, double xi) {
  return mu + 2 * (3 * eta - 2 * mu) * xi + 3 * (mu - 2 * eta) * xi * xi;
}

double brute_max_slope(double mu, double eta) {
  double best = -1e300;
  constexpr int kN = 100000;
  for (int i = 0; i <= kN; ++i) best = std::max(best, cubic_slope(mu, eta, double(i) / kN));
  return best;
}

// Points every 0.5 mm from r = 0 to 0.06 m on the cubic heap (mu, eta, l), height 0 beyond l.
std::vector<SurfacePoint> cubic_profile(double mu, double eta, double l) {
  std::vector<SurfacePoint> profile;
  for (int k = 0; k <= 120; ++k) {
    const double r = k * 0.0005;
    profile.push_back({r, r <= l ? l * cubic_zeta(mu, eta, (l - r) / l) : 0.0});
  }
  return profile;
}

// Deterministic pseudo-noise in [-1, 1) (64-bit LCG, top 53 bits).
struct PseudoNoise {
  std::uint64_t state = 12345;
  double next() {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return double(state >> 11) / double(1ULL << 53) * 2 - 1;
  }
};

}  // namespace

TEST(HeapProfileCubic, MaxSlopeMatchesBruteForce) {
  // Interior maximum, maximum at the toe, a flat-topped heap, the cone-like mu = eta, a negative
  // toe slope.
  for (auto [mu, eta] : {std::pair{0.3, 0.25}, std::pair{1.0, 0.1}, std::pair{0.0, 0.2},
                         std::pair{0.5, 0.5}, std::pair{-0.1, 0.3}, std::pair{0.4, 0.2}}) {
    EXPECT_NEAR(cubic_max_slope(mu, eta), brute_max_slope(mu, eta), 1e-9)
        << "mu " << mu << " eta " << eta;
  }
  // mu = 0.3, eta = 0.25: stationary point at xi = 1/4, slope 0.3375.
  EXPECT_NEAR(cubic_max_slope(0.3, 0.25), 0.3375, 1e-15);
}

TEST(HeapProfileFit, RecoversExactCubic) {
  const double mu = 0.3, eta = 0.25, l = 0.04;
  const auto profile = cubic_profile(mu, eta, l);
  const HeapFit fit = fit_heap_profile(profile);
  EXPECT_NEAR(fit.mu, mu, 1e-6 * mu);
  EXPECT_NEAR(fit.eta, eta, 1e-6 * eta);
  EXPECT_NEAR(fit.base_half_width, l, 1e-6 * l);
  EXPECT_NEAR(fit.height, eta * l, 1e-6 * eta * l);
  EXPECT_LT(fit.rmse, 1e-9);
  EXPECT_EQ(fit.points, profile.size());
  EXPECT_NEAR(fit.theta, std::atan(brute_max_slope(fit.mu, fit.eta)), 1e-9);
  EXPECT_NEAR(fit.theta, std::atan(0.3375), 1e-6);
  RecordProperty("mu_rel_error", sci(std::abs(fit.mu - mu) / mu));
  RecordProperty("eta_rel_error", sci(std::abs(fit.eta - eta) / eta));
  RecordProperty("l_rel_error", sci(std::abs(fit.base_half_width - l) / l));
  RecordProperty("rmse", sci(fit.rmse));
}

TEST(HeapProfileFit, TwoSidedProfileFoldsOntoOneSide) {
  const double mu = 0.3, eta = 0.25, l = 0.04;
  auto profile = cubic_profile(mu, eta, l);
  const auto one_side = profile;
  for (const auto& p : one_side) {
    if (p.radius > 0) profile.push_back({-p.radius, p.height});
  }
  const HeapFit fit = fit_heap_profile(profile);
  EXPECT_NEAR(fit.mu, mu, 1e-6 * mu);
  EXPECT_NEAR(fit.eta, eta, 1e-6 * eta);
  EXPECT_NEAR(fit.base_half_width, l, 1e-6 * l);
  EXPECT_LT(fit.rmse, 1e-9);
}

TEST(HeapProfileFit, ConeGivesReposeAngle) {
  const double l = 0.04, slope = std::tan(20.0 * kPi / 180);
  std::vector<SurfacePoint> profile;
  for (int k = 0; k <= 120; ++k) {
    const double r = k * 0.0005;
    profile.push_back({r, r <= l ? slope * (l - r) : 0.0});
  }
  const HeapFit fit = fit_heap_profile(profile);
  EXPECT_NEAR(fit.repose_angle, 20.0 * kPi / 180, 1e-9);
  // The cubic has zero slope at the apex, so a least-squares cubic through a cone is steeper
  // than the cone somewhere on its flank: theta overshoots 20 deg. The best cubic on [0, 1] for
  // zeta = tan(20 deg) xi at the true l has theta = 23.8 deg; with l free the fit gives 23.7 deg
  // (l 11 % past the toe, mu ~ 0). So theta is only bounded here; repose_angle is the cone's
  // measure.
  EXPECT_GT(fit.theta, 20.0 * kPi / 180);
  EXPECT_LT(fit.theta, 24.5 * kPi / 180);
  EXPECT_LT(fit.rmse, 0.05 * fit.height);
  EXPECT_NEAR(fit.theta, std::atan(brute_max_slope(fit.mu, fit.eta)), 1e-9);
  RecordProperty("cone_theta_deg", sci(fit.theta * 180 / kPi));
  RecordProperty("cone_rmse_over_h", sci(fit.rmse / fit.height));
}

TEST(HeapProfileFit, NoisyCubicWithinFewPercent) {
  const double mu = 0.3, eta = 0.25, l = 0.04, h = eta * l;
  auto profile = cubic_profile(mu, eta, l);
  PseudoNoise noise;
  for (auto& p : profile) {
    const double e = 0.01 * h * noise.next();
    // Beyond the toe a stray grain can only lie above the floor.
    p.height = p.radius <= l ? p.height + e : std::abs(e);
  }
  const HeapFit fit = fit_heap_profile(profile);
  EXPECT_NEAR(fit.base_half_width, l, 0.03 * l);
  EXPECT_NEAR(fit.eta, eta, 0.03 * eta);
  EXPECT_NEAR(fit.height, h, 0.03 * h);
  EXPECT_NEAR(fit.mu, mu, 0.05 * mu);
  EXPECT_NEAR(fit.theta, std::atan(0.3375), 0.03 * std::atan(0.3375));
  EXPECT_LT(fit.rmse, 0.01 * h);
  RecordProperty("noisy_mu_rel_error", sci(std::abs(fit.mu - mu) / mu));
  RecordProperty("noisy_eta_rel_error", sci(std::abs(fit.eta - eta) / eta));
  RecordProperty("noisy_l_rel_error", sci(std::abs(fit.base_half_width - l) / l));
  RecordProperty("noisy_rmse_over_h", sci(fit.rmse / h));
  RecordProperty("noisy_theta_rel_error",
                 sci(std::abs(fit.theta - std::atan(0.3375)) / std::atan(0.3375)));
}

TEST(HeapProfileSurface, RadialBinsTakeHighestTop) {
  // Floor at z = 0.05, axis through (0.1, 0.2). Bin width 1 mm.
  const Vec3 axis(0.1, 0.2, 0.05);
  const double w = 0.001;
  std::vector<Vec3> centers;
  std::vector<double> radii;
  auto add = [&](double dx, double dy, double z, double r) {
    centers.push_back(axis + Vec3(dx, dy, 0) + Vec3(0, 0, z));
    radii.push_back(r);
  };
  // Bin 0 (d in [0, 1) mm): a stack of three spheres on the axis.
  add(0.0, 0.0, 0.0005, 0.0005);
  add(0.0002, 0.0, 0.0015, 0.0005);
  add(0.0, 0.0001, 0.0025, 0.0005);  // top at 3.0 mm
  // Bin 2 (d in [2, 3) mm), at different azimuths: tops 1.0 and 1.8 mm.
  add(0.0025, 0.0, 0.0005, 0.0005);
  add(0.0, -0.0021, 0.0012, 0.0006);
  add(-0.0015, 0.0015, 0.0004, 0.0004);  // d = 2.121 mm, top 0.8 mm
  // Bin 5 (d in [5, 6) mm): one small grain, top 0.6 mm. Bins 1, 3, 4 empty.
  add(0.003, 0.004, 0.0003, 0.0003);
  const auto profile = radial_surface_profile(centers, radii, axis, w);
  ASSERT_EQ(profile.size(), 3u);
  EXPECT_NEAR(profile[0].radius, 0.0005, 1e-15);
  EXPECT_NEAR(profile[0].height, 0.0030, 1e-12);
  EXPECT_NEAR(profile[1].radius, 0.0025, 1e-15);
  EXPECT_NEAR(profile[1].height, 0.0018, 1e-12);
  EXPECT_NEAR(profile[2].radius, 0.0055, 1e-15);
  EXPECT_NEAR(profile[2].height, 0.0006, 1e-12);
}

TEST(HeapProfileSurface, StripIsSignedAndFiltersByY) {
  const Vec3 axis(0.0, 0.0, 0.0);
  const double w = 0.001;
  const std::vector<Vec3> centers = {
      {0.0003, 0.0, 0.002},        // bin 0, top 2.5 mm
      {-0.0004, 0.0001, 0.001},    // bin -1, top 1.5 mm
      {-0.0025, -0.0002, 0.0004},  // bin -3, top 0.9 mm
      {-0.0026, 0.0, 0.0006},      // bin -3, top 1.1 mm
      {0.0021, 0.0003, 0.0005},    // bin 2, top 1.0 mm
      {0.0022, 0.0030, 0.0050},    // outside the strip (|y| = 3 mm): ignored
  };
  const std::vector<double> radii = {0.0005, 0.0005, 0.0005, 0.0005, 0.0005, 0.0005};
  const auto profile = strip_surface_profile(centers, radii, axis, w, 0.001);
  ASSERT_EQ(profile.size(), 4u);
  EXPECT_NEAR(profile[0].radius, -0.0025, 1e-15);
  EXPECT_NEAR(profile[0].height, 0.0011, 1e-12);
  EXPECT_NEAR(profile[1].radius, -0.0005, 1e-15);
  EXPECT_NEAR(profile[1].height, 0.0015, 1e-12);
  EXPECT_NEAR(profile[2].radius, 0.0005, 1e-15);
  EXPECT_NEAR(profile[2].height, 0.0025, 1e-12);
  EXPECT_NEAR(profile[3].radius, 0.0025, 1e-15);
  EXPECT_NEAR(profile[3].height, 0.0010, 1e-12);
}

TEST(HeapProfileCsv, HeaderAndFittedColumn) {
  const auto profile = cubic_profile(0.3, 0.25, 0.04);
  const HeapFit fit = fit_heap_profile(profile);
  const std::string csv = heap_profile_csv(profile, fit);
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "radius [m],height [m],fitted_height [m]");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), std::ptrdiff_t(profile.size() + 1));
  // The axis row: radius 0, height 0.01, fitted 0.01 (to the fit's accuracy).
  const auto second = csv.substr(csv.find('\n') + 1);
  const auto row = second.substr(0, second.find('\n'));
  EXPECT_EQ(row.substr(0, row.find(',')), "0");
  EXPECT_NEAR(std::stod(row.substr(row.rfind(',') + 1)), 0.01, 1e-9);
  EXPECT_EQ(fitted_height(fit, 0.05), 0.0);
}

TEST(HeapProfileInput, BadInputThrows) {
  EXPECT_THROW(fit_heap_profile({}), std::invalid_argument);
  EXPECT_THROW(fit_heap_profile({{0.0, 0.0}, {0.01, 0.0}}), std::invalid_argument);
  EXPECT_THROW(fit_heap_profile({{0.0, 0.01}, {NAN, 0.0}}), std::invalid_argument);
  const std::vector<Vec3> c = {Vec3::Zero()};
  EXPECT_THROW(radial_surface_profile(c, {}, Vec3::Zero(), 0.001), std::invalid_argument);
  EXPECT_THROW(radial_surface_profile(c, {0.001}, Vec3::Zero(), 0.0), std::invalid_argument);
  EXPECT_THROW(strip_surface_profile(c, {0.001}, Vec3::Zero(), 0.001, -1.0), std::invalid_argument);
}
