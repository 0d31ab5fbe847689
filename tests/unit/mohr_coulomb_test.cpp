// Mohr-Coulomb fit: peaks made from a known cohesion and friction angle are recovered; the p-q
// line equals a direct least-squares fit of q on p; bad sets of tests are refused.
#include "lab/mohr_coulomb.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <stdexcept>

#include "core/error.hpp"

using namespace micpdem;

namespace {

constexpr double kDegree = M_PI / 180.0;

// sigma_1 at failure for a Mohr-Coulomb material (closed form).
double failure_sigma1(double sigma3, double cohesion, double phi) {
  const double s = std::sin(phi);
  return sigma3 * (1 + s) / (1 - s) + 2 * cohesion * std::cos(phi) / (1 - s);
}

class TriaxialFolders : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = std::filesystem::temp_directory_path() /
            ("micpdem_mohr_coulomb_test_" +
             std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    std::filesystem::create_directories(root_);
  }
  void TearDown() override { std::filesystem::remove_all(root_); }
  std::filesystem::path folder(const std::string& name, const std::string& summary) {
    const auto dir = root_ / name;
    std::filesystem::create_directories(dir);
    std::ofstream(dir / "summary.json") << summary;
    return dir;
  }
  std::filesystem::path root_;
};

}  // namespace

TEST(MohrCoulombFit, RecoversCohesionAndFrictionAngleFromThreeTests) {
  const double c = 50e3, phi = 35 * kDegree;
  std::vector<double> s3 = {50e3, 100e3, 200e3}, s1;
  for (double p : s3) s1.push_back(failure_sigma1(p, c, phi));
  const MohrCoulombFit f = fit_mohr_coulomb(s3, s1);
  EXPECT_EQ(f.tests, 3u);
  EXPECT_NEAR(f.friction_angle / kDegree, 35.0, 1e-9);
  EXPECT_NEAR(f.cohesion, c, 1e-9 * c);
  EXPECT_NEAR(f.r_squared, 1.0, 1e-12);
  const double s = std::sin(phi);
  EXPECT_NEAR(f.slope, (1 + s) / (1 - s), 1e-12);
  EXPECT_NEAR(f.pq_slope, 6 * s / (3 - s), 1e-12);
  EXPECT_NEAR(f.q_intercept, 6 * c * std::cos(phi) / (3 - s), 1e-9 * c);
}

TEST(MohrCoulombFit, TwoTestsGiveTheExactLine) {
  const double c = 120e3, phi = 28 * kDegree;
  const MohrCoulombFit f = fit_mohr_coulomb(
      {30e3, 400e3}, {failure_sigma1(30e3, c, phi), failure_sigma1(400e3, c, phi)});
  EXPECT_NEAR(f.friction_angle, phi, 1e-12);
  EXPECT_NEAR(f.cohesion, c, 1e-9 * c);
  EXPECT_EQ(f.r_squared, 1.0);
}

TEST(MohrCoulombFit, ScatteredPeaksMatchTheClosedFormLeastSquares) {
  // sigma_1 = 100 + 3 sigma_3 + residuals (+e, -2e, +e): the residuals are orthogonal to
  // (1, sigma_3) for equally spaced sigma_3, so the least-squares line is exactly a = 100 kPa,
  // b = 3, and R^2 = 1 - 6 e^2 / S_11.
  const std::vector<double> s3 = {100e3, 200e3, 300e3};
  const double e = 10e3;
  const std::vector<double> s1 = {100e3 + 300e3 + e, 100e3 + 600e3 - 2 * e, 100e3 + 900e3 + e};
  const MohrCoulombFit f = fit_mohr_coulomb(s3, s1);
  EXPECT_NEAR(f.slope, 3.0, 1e-12);
  EXPECT_NEAR(f.intercept, 100e3, 1e-6);
  double mean = 0, s11 = 0;
  for (double v : s1) mean += v / 3;
  for (double v : s1) s11 += (v - mean) * (v - mean);
  EXPECT_NEAR(f.r_squared, 1 - 6 * e * e / s11, 1e-12);
  EXPECT_LT(f.r_squared, 1.0);
  EXPECT_NEAR(std::sin(f.friction_angle), 0.5, 1e-12);  // (3 - 1) / (3 + 1)
  // The p-q line is the fitted line rewritten in p and q (not a regression of q on p, which
  // differs for scattered peaks because p contains the scattered sigma_1).
  EXPECT_NEAR(f.pq_slope, 3 * (3.0 - 1) / (3.0 + 2), 1e-12);
  EXPECT_NEAR(f.q_intercept, 3 * 100e3 / (3.0 + 2), 1e-6);
}

TEST(MohrCoulombFit, PqLineOfExactPeaksIsTheirDirectFit) {
  const double c = 50e3, phi = 35 * kDegree;
  std::vector<double> s3 = {50e3, 100e3, 200e3}, s1, p, q;
  for (double v : s3) s1.push_back(failure_sigma1(v, c, phi));
  const MohrCoulombFit f = fit_mohr_coulomb(s3, s1);
  for (std::size_t i = 0; i < 3; ++i) {
    p.push_back((s1[i] + 2 * s3[i]) / 3);
    q.push_back(s1[i] - s3[i]);
  }
  const double mp = (p[0] + p[1] + p[2]) / 3, mq = (q[0] + q[1] + q[2]) / 3;
  double spp = 0, spq = 0;
  for (std::size_t i = 0; i < 3; ++i) {
    spp += (p[i] - mp) * (p[i] - mp);
    spq += (p[i] - mp) * (q[i] - mq);
  }
  EXPECT_NEAR(f.pq_slope, spq / spp, 1e-12);
  EXPECT_NEAR(f.q_intercept, mq - spq / spp * mp, 1e-9 * c);
}

TEST(MohrCoulombFit, RefusesTooFewOrDegenerateTests) {
  EXPECT_THROW(fit_mohr_coulomb({100e3}, {300e3}), std::invalid_argument);
  EXPECT_THROW(fit_mohr_coulomb({100e3, 100e3}, {300e3, 310e3}), std::invalid_argument);
  EXPECT_THROW(fit_mohr_coulomb({100e3, 200e3}, {300e3}), std::invalid_argument);
  EXPECT_THROW(fit_mohr_coulomb({100e3, 200e3}, {300e3, 250e3}), std::invalid_argument);  // b < 0
  EXPECT_THROW(fit_mohr_coulomb({100e3, NAN}, {300e3, 400e3}), std::invalid_argument);
}

TEST_F(TriaxialFolders, ReadsThePeakAndNamesTheFolderAndKeyOnError) {
  const auto good = folder("good", R"({"triaxial": {"confining_pressure": 100000.0,
      "peak_deviator": 250000.0, "axial_strain_at_peak": 0.04, "peak_found": false}})");
  const TriaxialPeak p = read_triaxial_peak(good);
  EXPECT_EQ(p.confining_pressure, 100e3);
  EXPECT_EQ(p.peak_deviator, 250e3);
  EXPECT_EQ(p.major_principal_stress(), 350e3);
  EXPECT_FALSE(p.peak_found);
  EXPECT_EQ(p.axial_strain_at_peak, 0.04);

  const auto expect_error = [](const std::filesystem::path& dir, const std::string& fragment) {
    try {
      read_triaxial_peak(dir);
      FAIL() << "no error for " << dir;
    } catch (const InputError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find(dir.string()), std::string::npos) << m;
      EXPECT_NE(m.find(fragment), std::string::npos) << m;
      EXPECT_EQ(m.find('\n'), std::string::npos) << m;
    }
  };
  std::filesystem::create_directories(root_ / "nothing");
  expect_error(root_ / "nothing", "no summary.json");
  expect_error(folder("heap", R"({"heap": {"theta_deg": 20}})"), "'triaxial'");
  expect_error(folder("nodev", R"({"triaxial": {"confining_pressure": 1e5}})"),
               "'triaxial.peak_deviator'");
  expect_error(
      folder("text", R"({"triaxial": {"confining_pressure": "high", "peak_deviator": 1}})"),
      "'triaxial.confining_pressure' = \"high\"");
}
