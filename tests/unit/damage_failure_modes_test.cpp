// Failure-mode metrics on synthetic samples with a known answer: a crack plane planted in a
// sample is found with its orientation; bulging, spalling and the classification rules.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <sstream>

#include "damage/failure_modes.hpp"
#include "damage/pair_distance.hpp"
#include "damage_test_samples.hpp"

namespace micpdem {
namespace {

Vec3 normal_with_dip(double dip_deg, double azimuth_deg) {
  const double d = dip_deg * M_PI / 180, a = azimuth_deg * M_PI / 180;
  return Vec3(std::sin(d) * std::cos(a), std::sin(d) * std::sin(a), std::cos(d));
}

// Plants a crack: the grains on the positive side of the plane through `centre` with normal `n`
// move by `opening` along n. Returns the midpoints of the separated reference pairs.
std::vector<Vec3> planted_crack_points(const test::Sample& s, const Vec3& centre, const Vec3& n,
                                       double opening) {
  std::vector<Vec3> x = s.position;
  for (Vec3& p : x) {
    if ((p - centre).dot(n) > 0) p += opening * n;
  }
  const std::vector<ReferencePair> pairs = reference_pairs(s.position, s.radius, {});
  const double threshold = 0.05 * mean_initial_distance(pairs);
  const std::vector<std::uint8_t> separated = separated_pairs(pairs, x, threshold);
  std::vector<Vec3> mid;
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    if (separated[k]) mid.push_back(0.5 * (x[pairs[k].grain_1] + x[pairs[k].grain_2]));
  }
  return mid;
}

class PlantedCrack : public ::testing::TestWithParam<double> {};

TEST_P(PlantedCrack, IsFoundWithItsDip) {
  const double dip = GetParam();
  // 10 mm column radius, 40 mm high, grains of radius 0.5 mm (about 12 000 grains).
  const test::Sample s = test::cylinder_sample(0.010, 0.040, 0.0005, 0.00005, 11);
  const Vec3 n = normal_with_dip(dip, 30);
  const std::vector<Vec3> points = planted_crack_points(s, Vec3(0, 0, 0.02), n, 0.0002);
  ASSERT_GT(points.size(), 100u);
  const PlaneFit fit = fit_plane(points);
  ASSERT_TRUE(fit.valid);
  // The separated pairs straddle the plane: their midpoints lie within a grain of it.
  EXPECT_NEAR(fit.dip_deg, dip, 2.0);
  EXPECT_GT(std::abs(fit.normal.dot(n)), std::cos(2.0 * M_PI / 180));
  EXPECT_GT(fit.planarity, 0.9);
  FailureMetrics m;
  m.crack_plane = fit;
  m.localisation = fraction_within_band(points, fit, 0.1 * 0.020);
  EXPECT_GT(m.localisation, 0.99);
  classify(m);
  if (dip >= FailureThresholds::kMinSplitDipDeg) {
    EXPECT_EQ(m.classification, "vertical split");
  } else if (dip >= FailureThresholds::kMinShearDipDeg) {
    EXPECT_EQ(m.classification, "shear band");
  } else {
    EXPECT_EQ(m.classification, "none");
  }
}

INSTANTIATE_TEST_SUITE_P(Dips, PlantedCrack, ::testing::Values(90.0, 80.0, 55.0, 35.0, 10.0));

TEST(DamageFailureModes, ScatteredCracksAreNotAPlane) {
  // Crack points uniform in the column: no flat cloud, little in any band: no split, no band.
  std::mt19937 gen(2);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Vec3> points;
  while (points.size() < 2000) {
    const Vec3 p(0.01 * u(gen), 0.01 * u(gen), 0.02 + 0.02 * u(gen));
    if (p.x() * p.x() + p.y() * p.y() <= 1e-4) points.push_back(p);
  }
  FailureMetrics m;
  m.crack_plane = fit_plane(points);
  m.localisation = fraction_within_band(points, m.crack_plane, 0.1 * 0.02);
  EXPECT_LT(m.localisation, FailureThresholds::kMinLocalisation);
  classify(m);
  EXPECT_EQ(m.classification, "none");
}

TEST(DamageFailureModes, TooFewCracksGiveNoPlane) {
  EXPECT_FALSE(
      fit_plane(std::vector<Vec3>(FailureThresholds::kMinCrackPoints - 1, Vec3(0, 0, 1))).valid);
}

TEST(DamageFailureModes, BulgingIndexOfAPrescribedProfile) {
  // The outer grains of the middle third move out by 3 % of R, the ends stay: index 0.03.
  const test::Sample s = test::cylinder_sample(0.010, 0.040, 0.0005, 0.0, 12);
  const ColumnGeometry c = column_geometry(s.position, s.radius);
  EXPECT_NEAR(c.radius, 0.010, 0.0006);
  std::vector<Vec3> x = s.position;
  for (Vec3& p : x) {
    const double h = (p.z() - c.bottom) / c.height();
    const double r = std::hypot(p.x() - c.axis_x, p.y() - c.axis_y);
    if (h > 0.3 && h < 0.7 && r > 0) {
      p.x() += 0.03 * c.radius * (p.x() - c.axis_x) / r;
      p.y() += 0.03 * c.radius * (p.y() - c.axis_y) / r;
    }
  }
  const Bulging b = bulging(s.position, x, c);
  EXPECT_NEAR(b.mid_height_growth, 0.03, 1e-9);
  EXPECT_NEAR(b.end_growth, 0.0, 1e-9);
  EXPECT_NEAR(b.index, 0.03, 1e-9);
  FailureMetrics m;
  m.bulging = b;
  classify(m);
  EXPECT_EQ(m.classification, "bulging");
}

TEST(DamageFailureModes, RadiusProfileShowsTheBulgeSliceBySlice) {
  // As above: the middle slices' outer radius grows by 3 % of R, the end slices' stays.
  const test::Sample s = test::cylinder_sample(0.010, 0.040, 0.0005, 0.0, 12);
  const ColumnGeometry c = column_geometry(s.position, s.radius);
  std::vector<Vec3> x = s.position;
  for (Vec3& p : x) {
    const double h = (p.z() - c.bottom) / c.height();
    const double r = std::hypot(p.x() - c.axis_x, p.y() - c.axis_y);
    if (h > 0.3 && h < 0.7 && r > 0) {
      p.x() += 0.03 * c.radius * (p.x() - c.axis_x) / r;
      p.y() += 0.03 * c.radius * (p.y() - c.axis_y) / r;
    }
  }
  std::istringstream csv(radius_profile_csv(s.position, x, s.radius, c, 10));
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line, "height_fraction [-],radius_at_load_start [m],radius_at_end [m]");
  int rows = 0, with_grains = 0;
  while (std::getline(csv, line)) {
    double h = 0, before = 0, after = 0;
    ASSERT_EQ(std::sscanf(line.c_str(), "%lf,%lf,%lf", &h, &before, &after), 3) << line;
    EXPECT_NEAR(h, (rows + 0.5) / 10, 1e-12);
    ++rows;
    if (std::isnan(before)) continue;
    ++with_grains;
    EXPECT_NEAR(before, c.radius, 0.1 * c.radius);
    const double expected = h > 0.35 && h < 0.65 ? 0.03 * c.radius : 0.0;
    if (h < 0.25 || h > 0.75 || (h > 0.35 && h < 0.65)) {
      EXPECT_NEAR(after - before, expected, 1e-9) << line;
    }
  }
  EXPECT_EQ(rows, 10);
  EXPECT_GE(with_grains, 8);
}

TEST(DamageFailureModes, DetachedGrainsAreSpalled) {
  const test::Sample s = test::cylinder_sample(0.005, 0.010, 0.0005, 0.0, 13);
  std::vector<Vec3> x = s.position;
  const std::vector<std::uint8_t> before = detached_grains(x, s.radius, {}, 0.02);
  EXPECT_EQ(std::count(before.begin(), before.end(), 1), 0);
  for (int k = 0; k < 7; ++k) x[k * 10] += Vec3(0.05 + 0.01 * k, 0, 0);  // far apart, alone
  const std::vector<std::uint8_t> d = detached_grains(x, s.radius, {}, 0.02);
  EXPECT_EQ(std::count(d.begin(), d.end(), 1), 7);
  // An intact bond keeps a grain attached at any distance.
  const std::vector<std::uint8_t> bonded = detached_grains(x, s.radius, {{0u, 1u}}, 0.02);
  EXPECT_EQ(std::count(bonded.begin(), bonded.end(), 1), 6);
}

TEST(DamageFailureModes, SeveralCriteriaMeanMixed) {
  FailureMetrics m;
  m.bulging.index = 0.05;
  m.spalled_fraction = 0.05;
  classify(m);
  EXPECT_EQ(m.classification, "mixed");
  EXPECT_EQ(m.modes.size(), 2u);
}

}  // namespace
}  // namespace micpdem
