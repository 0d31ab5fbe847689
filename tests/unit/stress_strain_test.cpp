// Headline numbers of a loading curve (lab/stress_strain.hpp) on synthetic curves with known
// answers.
#include "lab/stress_strain.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace micpdem {
namespace {

TEST(CurveFeatures, LinearRiseThenSofteningGivesTheSlopeAndThePeak) {
  // stress = E strain up to 1 %, then falls linearly to half the peak at 2 %.
  const double modulus = 2.5e7;
  std::vector<double> strain, stress;
  for (int k = 0; k <= 200; ++k) {
    const double e = 1e-4 * k;
    strain.push_back(e);
    stress.push_back(e <= 0.01 ? modulus * e : modulus * 0.01 * (1.0 - 50.0 * (e - 0.01)));
  }
  const CurveFeatures f = curve_features(strain, stress);
  EXPECT_EQ(f.peak_index, 100u);
  EXPECT_DOUBLE_EQ(f.peak_stress, modulus * 0.01);
  EXPECT_DOUBLE_EQ(f.strain_at_peak, 0.01);
  EXPECT_TRUE(f.peak_found);
  EXPECT_NEAR(f.initial_stiffness, modulus, 1e-6 * modulus);
  EXPECT_NEAR(f.e50, modulus, 1e-9 * modulus);
}

TEST(CurveFeatures, StiffeningCurveHasNoPeakAndASecantBelowTheTangent) {
  // stress = a e + b e^2 rising to the end: the maximum is the last value, not a peak.
  const double a = 1e7, b = 5e8;
  std::vector<double> strain, stress;
  for (int k = 0; k <= 100; ++k) {
    const double e = 1e-3 * k;
    strain.push_back(e);
    stress.push_back(a * e + b * e * e);
  }
  const CurveFeatures f = curve_features(strain, stress);
  EXPECT_FALSE(f.peak_found);
  EXPECT_EQ(f.peak_index, 100u);
  // The least-squares slope over 0-30 % of the maximum lies between the tangent at 0 (a) and
  // the tangent at the end of that range.
  const double peak = a * 0.1 + b * 0.01;
  const double e30 = (-a + std::sqrt(a * a + 4 * b * 0.3 * peak)) / (2 * b);
  EXPECT_GT(f.initial_stiffness, a);
  EXPECT_LT(f.initial_stiffness, a + 2 * b * e30);
  // E50 is the secant at the first row at or above half the maximum.
  for (std::size_t k = 0; k < stress.size(); ++k) {
    if (stress[k] >= 0.5 * peak) {
      EXPECT_DOUBLE_EQ(f.e50, stress[k] / strain[k]);
      break;
    }
  }
}

TEST(CurveFeatures, EmptyOrMismatchedInputGivesZeros) {
  EXPECT_EQ(curve_features({}, {}).peak_stress, 0.0);
  EXPECT_EQ(curve_features({0.0, 1.0}, {1.0}).peak_stress, 0.0);
}

}  // namespace
}  // namespace micpdem
