#include "bonds/strength_spread.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace micpdem {
namespace {

std::vector<double> factors(double m, std::uint64_t seed, int count) {
  std::vector<double> f;
  for (int i = 0; i < count; ++i) {
    f.push_back(bond_strength_factor(seed, static_cast<ParticleId>(i), static_cast<ParticleId>(i + 7), m));
  }
  return f;
}

TEST(StrengthSpread, SameFactorForEitherOrderOfThePair) {
  EXPECT_EQ(bond_strength_factor(3, 10, 42, 2.0), bond_strength_factor(3, 42, 10, 2.0));
  EXPECT_NE(bond_strength_factor(3, 10, 42, 2.0), bond_strength_factor(4, 10, 42, 2.0));
  EXPECT_NE(bond_strength_factor(3, 10, 42, 2.0), bond_strength_factor(3, 10, 43, 2.0));
}

TEST(StrengthSpread, MeanOneAndWeibullVarianceAtSeveralModuli) {
  for (double m : {1.0, 2.0, 5.0}) {
    const std::vector<double> f = factors(m, 1, 200000);
    double sum = 0, sum2 = 0;
    for (double x : f) {
      sum += x;
      sum2 += x * x;
    }
    const double mean = sum / f.size();
    const double variance = sum2 / f.size() - mean * mean;
    // Closed form for mean 1: Gamma(1 + 2/m) / Gamma(1 + 1/m)^2 - 1.
    const double g1 = std::tgamma(1.0 + 1.0 / m);
    const double expected_variance = std::tgamma(1.0 + 2.0 / m) / (g1 * g1) - 1.0;
    EXPECT_NEAR(mean, 1.0, 0.01) << "m = " << m;
    EXPECT_NEAR(variance, expected_variance, 0.03 * expected_variance + 0.002) << "m = " << m;
  }
}

TEST(StrengthSpread, DistributionFollowsTheWeibullCdf) {
  const double m = 2.0;
  std::vector<double> f = factors(m, 9, 50000);
  std::sort(f.begin(), f.end());
  const double scale = 1.0 / std::tgamma(1.0 + 1.0 / m);
  double worst = 0;  // Kolmogorov-Smirnov distance
  for (std::size_t i = 0; i < f.size(); ++i) {
    const double cdf = 1.0 - std::exp(-std::pow(f[i] / scale, m));
    worst = std::max(worst, std::abs(cdf - (i + 0.5) / f.size()));
  }
  EXPECT_LT(worst, 1.63 / std::sqrt(static_cast<double>(f.size())));  // 1 % level
}

}  // namespace
}  // namespace micpdem
