// Grain size distributions by mass: the four kinds, stratified sampling and the sieve-curve reader.
#include "sample/size_distribution.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

#include "core/error.hpp"

using namespace micpdem;

namespace {
const std::filesystem::path kSand =
    std::filesystem::path(MICPDEM_SOURCE_DIR) / "data" / "sand_psd.csv";

std::filesystem::path write_temp(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / ("micpdem_psd_" + name);
  std::ofstream(path) << text;
  return path;
}

void expect_csv_error(const std::string& text, std::initializer_list<std::string> fragments) {
  const auto path = write_temp("bad.csv", text);
  try {
    SizeDistribution::read_sieve_csv(path);
    ADD_FAILURE() << "expected an InputError for:\n" << text;
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    EXPECT_NE(message.find(path.string()), std::string::npos) << message;
    for (const auto& f : fragments) EXPECT_NE(message.find(f), std::string::npos) << message;
  }
  std::filesystem::remove(path);
}

double mass_fraction_of(const std::vector<double>& diameters, double size) {
  double part = 0, total = 0;
  for (double d : diameters) {
    total += d * d * d;
    if (d == size) part += d * d * d;
  }
  return part / total;
}
}  // namespace

TEST(SizeDistributionMono, EverySampledDiameterEqualsIt) {
  const SizeDistribution s = SizeDistribution::mono(0.5e-3);
  const std::vector<double> d = s.sample_diameters(1000, 7);
  ASSERT_EQ(d.size(), 1000u);
  for (double x : d) EXPECT_EQ(x, 0.5e-3);
  EXPECT_EQ(s.fraction_passing(0.4999e-3), 0.0);
  EXPECT_EQ(s.fraction_passing(0.5e-3), 1.0);
  EXPECT_EQ(s.diameter_at(0.1), 0.5e-3);
  EXPECT_NEAR(s.mean_grain_volume(), std::numbers::pi / 6 * std::pow(0.5e-3, 3), 1e-25);
  EXPECT_EQ(max_grading_deviation(s, d), 0.0);
  EXPECT_EQ(s.describe(), "mono-sized 0.5 mm");
  EXPECT_THROW(SizeDistribution::mono(0), InputError);
}

TEST(SizeDistributionUniform, PassingExactAtEndsAndMidpoint) {
  const SizeDistribution s = SizeDistribution::uniform(0.2e-3, 0.8e-3);
  EXPECT_EQ(s.fraction_passing(0.2e-3), 0.0);
  EXPECT_EQ(s.fraction_passing(0.1e-3), 0.0);
  EXPECT_EQ(s.fraction_passing(0.8e-3), 1.0);
  EXPECT_EQ(s.fraction_passing(1e-3), 1.0);
  EXPECT_NEAR(s.fraction_passing(0.5e-3), 0.5, 1e-15);
  EXPECT_NEAR(s.fraction_passing(0.35e-3), 0.25, 1e-15);
  EXPECT_NEAR(s.diameter_at(0.5), 0.5e-3, 1e-18);
  EXPECT_EQ(s.d_min(), 0.2e-3);
  EXPECT_EQ(s.d_max(), 0.8e-3);
  EXPECT_EQ(s.describe(), "uniform 0.2-0.8 mm by mass");
  EXPECT_THROW(SizeDistribution::uniform(0.8e-3, 0.2e-3), InputError);
  EXPECT_THROW(s.diameter_at(1.5), InputError);
}

TEST(SizeDistributionUniform, MeanGrainVolumeMatchesClosedForm) {
  // By count n(d) ∝ d^-3 on [a, b]: E[d^3] = integral(d^0) / integral(d^-3)
  // = (b - a) / ((a^-2 - b^-2) / 2) = 2 a^2 b^2 / (a + b), so E[V] = (pi/3) a^2 b^2 / (a + b).
  const double a = 0.2e-3, b = 0.8e-3;
  const SizeDistribution s = SizeDistribution::uniform(a, b);
  const double expected = std::numbers::pi / 3 * a * a * b * b / (a + b);
  EXPECT_NEAR(s.mean_grain_volume() / expected, 1.0, 1e-14);
  // The stratified sample has that mean volume too (measured: 2e-7 relative for this seed, at
  // most 3e-5 over seeds 1-200).
  const std::vector<double> d = s.sample_diameters(10000, 3);
  double sum = 0;
  for (double x : d) sum += std::numbers::pi / 6 * x * x * x;
  EXPECT_NEAR(sum / 10000 / expected, 1.0, 2e-4);
}

TEST(SizeDistributionMixture, CountsAreLargestRemainderAndMassWithinOneGrain) {
  const double small = 0.15e-3, large = 0.5e-3;
  const SizeDistribution s = SizeDistribution::mixture({large, small}, {0.7, 0.3});
  EXPECT_EQ(s.d_min(), small);
  EXPECT_NEAR(s.fraction_passing(small), 0.3, 1e-15);
  EXPECT_EQ(s.fraction_passing(0.4e-3), s.fraction_passing(small));
  EXPECT_EQ(s.fraction_passing(large), 1.0);
  EXPECT_EQ(s.diameter_at(0.3), small);
  EXPECT_EQ(s.diameter_at(0.31), large);
  EXPECT_EQ(s.describe(), "mixture 0.15 mm 30 %, 0.5 mm 70 % by mass");
  for (std::size_t count : {1u, 7u, 1000u, 10001u}) {
    const std::vector<double> d = s.sample_diameters(count, 11);
    ASSERT_EQ(d.size(), count);
    // Count fraction of the small grains: (0.3 / small^3) / (0.3 / small^3 + 0.7 / large^3).
    const double w_small = 0.3 / std::pow(small, 3), w_large = 0.7 / std::pow(large, 3);
    const double exact = w_small / (w_small + w_large) * static_cast<double>(count);
    const double rest = static_cast<double>(count) * w_large / (w_small + w_large);
    std::size_t n_small = static_cast<std::size_t>(std::floor(exact));
    if (n_small + static_cast<std::size_t>(std::floor(rest)) < count &&
        exact - std::floor(exact) >= rest - std::floor(rest)) {
      ++n_small;
    }
    EXPECT_EQ(static_cast<std::size_t>(std::count(d.begin(), d.end(), small)), n_small) << count;
    EXPECT_EQ(static_cast<std::size_t>(std::count(d.begin(), d.end(), large)), count - n_small);
    if (count >= 1000) {
      // Achieved mass fraction within one (large) grain's mass of the target.
      double total = 0;
      for (double x : d) total += x * x * x;
      EXPECT_LE(std::abs(mass_fraction_of(d, small) - 0.3), std::pow(large, 3) / total) << count;
    }
  }
  // The order of the input does not matter.
  EXPECT_EQ(SizeDistribution::mixture({small, large}, {0.3, 0.7}).sample_diameters(1000, 11),
            s.sample_diameters(1000, 11));
  EXPECT_THROW(SizeDistribution::mixture({small, large}, {0.3, 0.0}), InputError);
  EXPECT_THROW(SizeDistribution::mixture({small}, {0.3, 0.7}), InputError);
}

TEST(SizeDistributionMixture, OneThousandGrainsHaveTheKnownCounts) {
  // 0.15 / 0.5 mm at 0.3 / 0.7 by mass: count fraction of the small grains 88.89 / 94.49 =
  // 0.94073, 1000 grains -> 940.73 and 59.27: largest remainder 941 and 59.
  const std::vector<double> d =
      SizeDistribution::mixture({0.15e-3, 0.5e-3}, {0.3, 0.7}).sample_diameters(1000, 1);
  EXPECT_EQ(std::count(d.begin(), d.end(), 0.15e-3), 941);
  EXPECT_EQ(std::count(d.begin(), d.end(), 0.5e-3), 59);
}

TEST(SizeDistributionSieve, ReadsAndTrimsTheShippedCurve) {
  const SizeDistribution s = SizeDistribution::read_sieve_csv(kSand);
  EXPECT_EQ(s.kind(), SizeDistribution::Kind::kSieve);
  // Trimmed to the last 0 % row (0.075 mm) and the first 100 % row (0.6 mm).
  const std::vector<double> expected_d = {0.075e-3, 0.106e-3, 0.150e-3, 0.212e-3,
                                          0.300e-3, 0.425e-3, 0.500e-3, 0.600e-3};
  const std::vector<double> expected_f = {0, 1.79, 14.36, 52.14, 99.71, 99.71, 99.93, 100};
  ASSERT_EQ(s.curve_diameters(), expected_d);
  for (std::size_t i = 0; i < expected_d.size(); ++i) {
    EXPECT_NEAR(s.fraction_passing(expected_d[i]), expected_f[i] / 100, 1e-15) << i;
  }
  // Log-linear between 0.150 mm (14.36 %) and 0.212 mm (52.14 %).
  const double t = (50 - 14.36) / (52.14 - 14.36);
  const double d50 = 0.150e-3 * std::pow(0.212 / 0.150, t);
  EXPECT_NEAR(s.diameter_at(0.5), d50, 1e-15);
  EXPECT_NEAR(s.fraction_passing(d50), 0.5, 1e-13);
  EXPECT_NEAR(s.fraction_passing(std::sqrt(0.150e-3 * 0.212e-3)), (14.36 + 52.14) / 200, 1e-13);
  // On the flat part 0.300-0.425 mm the inverse gives the smallest diameter.
  EXPECT_NEAR(s.diameter_at(0.9971), 0.300e-3, 1e-15);
  EXPECT_EQ(s.diameter_at(0.0), 0.075e-3);
  EXPECT_EQ(s.diameter_at(1.0), 0.6e-3);
  for (double f : {0.01, 0.1, 0.3, 0.6, 0.9, 0.999}) {
    EXPECT_NEAR(s.fraction_passing(s.diameter_at(f)), f, 1e-12) << f;
  }
  EXPECT_NE(s.describe().find("sand_psd.csv"), std::string::npos) << s.describe();
  EXPECT_NE(s.describe().find("0.075-0.6 mm"), std::string::npos) << s.describe();
}

TEST(SizeDistributionSieve, MeanGrainVolumeMatchesNumericalIntegration) {
  const SizeDistribution s = SizeDistribution::read_sieve_csv(kSand);
  // integral(d^-3 dF) with the midpoint rule in ln d, 4000 sub-intervals per segment.
  const std::vector<double> d = s.curve_diameters();
  double weight = 0;
  for (std::size_t i = 0; i + 1 < d.size(); ++i) {
    const int n = 4000;
    const double h = std::log(d[i + 1] / d[i]) / n;
    const double slope =
        (s.fraction_passing(d[i + 1]) - s.fraction_passing(d[i])) / std::log(d[i + 1] / d[i]);
    for (int k = 0; k < n; ++k) weight += slope * h * std::pow(d[i] * std::exp((k + 0.5) * h), -3);
  }
  EXPECT_NEAR(s.mean_grain_volume() / (std::numbers::pi / 6 / weight), 1.0, 1e-6);
}

TEST(SizeDistributionSieve, NormalisesFinesAndAcceptsAnyRowOrder) {
  const auto path = write_temp("fines.csv",
                               "# a comment\nnote,percent_passing,sieve_mm\n"
                               "x,100,2\nfirst,10,0.5\ny,100,4\nz,55,1\n");
  const SizeDistribution s = SizeDistribution::read_sieve_csv(path);
  std::filesystem::remove(path);
  EXPECT_EQ(s.d_min(), 0.5e-3);
  EXPECT_EQ(s.d_max(), 2e-3);
  EXPECT_NEAR(s.fraction_passing(1e-3), 0.5, 1e-15);  // (55 - 10) / (100 - 10)
  EXPECT_NE(s.describe().find("10 % finer than 0.5 mm left out"), std::string::npos)
      << s.describe();
}

TEST(SizeDistributionSampling, TenThousandUniformGrainsMatchTheGrading) {
  // Stratified sampling fixes the count in every 1/10000 of the count distribution; what is left
  // is the position of each grain inside its stratum, and the mass is dominated by the coarse
  // end: the largest grain (0.8 mm) is 10 times the mean grain volume, i.e. 0.1 % of the mass of
  // 10 000 grains, which bounds the error. Measured (max over the check diameters): 0.052 %
  // passing for seed 1; over seeds 1-1000 median 0.051 %, max 0.076 %. Tolerance 0.15 % passing.
  const SizeDistribution s = SizeDistribution::uniform(0.2e-3, 0.8e-3);
  const std::vector<double> d = s.sample_diameters(10000, 1);
  ASSERT_EQ(d.size(), 10000u);
  EXPECT_GE(*std::min_element(d.begin(), d.end()), 0.2e-3);
  EXPECT_LE(*std::max_element(d.begin(), d.end()), 0.8e-3);
  const double deviation = max_grading_deviation(s, d);
  RecordProperty("max_deviation_percent", std::to_string(100 * deviation));
  EXPECT_LT(deviation, 1.5e-3) << deviation;
}

TEST(SizeDistributionSampling, TenThousandSandGrainsMatchTheGrading) {
  // As above for data/sand_psd.csv. Here the coarse tail (0.3-0.6 mm, 0.29 % of the mass) is
  // about 1/10000 of the grains by count, so 10 000 grains hold one grain there, drawn anywhere in
  // the top stratum; a 0.6 mm grain would be 0.42 % of the sample mass (42 mean grain volumes),
  // which bounds the error. Measured: 0.119 % passing for seed 1 (at 0.485 mm, just below that
  // grain); over seeds 1-1000 median 0.168 %, 99th percentile 0.393 %, max 0.399 %. Tolerance
  // 0.5 % passing.
  const SizeDistribution s = SizeDistribution::read_sieve_csv(kSand);
  const std::vector<double> d = s.sample_diameters(10000, 1);
  const double deviation = max_grading_deviation(s, d);
  RecordProperty("max_deviation_percent", std::to_string(100 * deviation));
  EXPECT_LT(deviation, 5e-3) << deviation;
  // The grading table compares the same numbers.
  const std::string csv = grading_csv(s, d);
  EXPECT_EQ(csv.rfind("diameter [m],target_passing [%],achieved_passing [%]\n", 0), 0u);
  EXPECT_EQ(static_cast<std::size_t>(std::count(csv.begin(), csv.end(), '\n')),
            grading_check_diameters(s).size() + 1);
}

TEST(SizeDistributionSampling, SameSeedSameDiametersOtherSeedDifferent) {
  const SizeDistribution s = SizeDistribution::read_sieve_csv(kSand);
  const std::vector<double> a = s.sample_diameters(2000, 42);
  EXPECT_EQ(a, s.sample_diameters(2000, 42));
  EXPECT_NE(a, s.sample_diameters(2000, 43));
  const SizeDistribution m = SizeDistribution::mixture({0.15e-3, 0.5e-3}, {0.3, 0.7});
  EXPECT_EQ(m.sample_diameters(500, 42), m.sample_diameters(500, 42));
  EXPECT_NE(m.sample_diameters(500, 42), m.sample_diameters(500, 43));
  // A random order, not sorted.
  EXPECT_FALSE(std::is_sorted(a.begin(), a.end()));
  EXPECT_TRUE(s.sample_diameters(0, 1).empty());
}

TEST(SizeDistributionScaled, MultipliesEveryDiameterExactly) {
  for (const SizeDistribution& s :
       {SizeDistribution::read_sieve_csv(kSand), SizeDistribution::uniform(0.2e-3, 0.8e-3),
        SizeDistribution::mixture({0.15e-3, 0.5e-3}, {0.3, 0.7})}) {
    const SizeDistribution big = s.scaled(5);
    EXPECT_EQ(big.diameter_at(0.5), 5 * s.diameter_at(0.5)) << s.describe();
    EXPECT_EQ(big.d_min(), 5 * s.d_min());
    EXPECT_EQ(big.d_max(), 5 * s.d_max());
    EXPECT_NEAR(big.fraction_passing(5 * s.diameter_at(0.3)),
                s.fraction_passing(s.diameter_at(0.3)), 1e-12);
    EXPECT_NEAR(big.mean_grain_volume() / s.mean_grain_volume(), 125, 1e-10);
    const std::vector<double> a = s.sample_diameters(100, 9), b = big.sample_diameters(100, 9);
    for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(b[i], 5 * a[i]);
    EXPECT_NE(big.describe().find("scaled x5"), std::string::npos) << big.describe();
  }
}

TEST(SizeDistributionCsv, BadFilesGiveOneLineErrors) {
  expect_csv_error("sieve_mm,passing\n1,100\n0.1,0\n", {"missing column 'percent_passing'"});
  expect_csv_error("sieve_mm,percent_passing\n1,100\n0.5,60\n0.3,70\n0.1,0\n",
                   {"percent_passing", "value 60", "must not decrease"});
  expect_csv_error("sieve_mm,percent_passing\n1,120\n0.1,0\n",
                   {":2:", "percent_passing", "value 120", "[0, 100]"});
  expect_csv_error("sieve_mm,percent_passing\n1,100\n-0.1,0\n",
                   {":3:", "sieve_mm", "value -0.1", "> 0 mm"});
  expect_csv_error("sieve_mm,percent_passing\n1,100\n0.1,zero\n",
                   {":3:", "percent_passing", "'zero'", "finite number"});
  expect_csv_error("sieve_mm,percent_passing\n1,95\n0.1,0\n", {"never reaches 100", "95"});
  expect_csv_error("sieve_mm,percent_passing\n1,100\n0.1,100\n", {"less than 100"});
  expect_csv_error("sieve_mm,percent_passing\n1,100\n0.5,40\n0.5,50\n0.1,0\n",
                   {"sieve_mm", "value 0.5", "repeated"});
  expect_csv_error("sieve_mm,percent_passing\n1,100,3\n", {":2:", "3 values for 2 columns"});
  expect_csv_error("# only a comment\n", {"no header and data rows"});
  EXPECT_THROW(SizeDistribution::read_sieve_csv("/nonexistent/psd.csv"), InputError);
}
