#pragma once
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace micpdem {

// Grain size distributions for sample generation. Everything is by MASS, the way sieve curves
// are defined: F(d) = mass fraction of the grains with diameter <= d. Diameters (not radii), in
// metres. All grains have the same density, so the mass of a grain is proportional to d^3.
//
// Four kinds:
// - mono-sized: every grain has one diameter;
// - uniform: mass passing linear in d between d_min and d_max (a straight grading line on a linear
//   axis). The source study's "uniform 0.2-0.8 mm" only says a uniform size range; reading it BY
//   MASS is our choice (by count it would give a much finer sample: the count density of this
//   kind falls as d^-3);
// - mixture: a few discrete diameters with mass fractions;
// - sieve curve: points (d_i, F_i) of a grading curve, linear in log(d) between them (straight
//   lines on the usual semi-log grading plot).
//
// The count (number) density is the mass density divided by d^3: n(d) dd ∝ d^-3 dF(d). Its
// integrals are done in closed form for every kind (see size_distribution.cpp).
//
// Errors (bad factory arguments, bad files, fractions outside [0, 1]) are InputError with a
// one-line message.
class SizeDistribution {
 public:
  enum class Kind { kMono, kUniform, kMixture, kSieve };

  static SizeDistribution mono(double diameter);
  // Mass passing linear in d between d_min and d_max (0 < d_min < d_max): "uniform by mass".
  static SizeDistribution uniform(double d_min, double d_max);
  // Discrete mixture: diameters (> 0, any order; repeated diameters are merged) with mass
  // fractions (> 0, normalised to sum to 1).
  static SizeDistribution mixture(std::vector<double> diameters,
                                  std::vector<double> mass_fractions);
  // Sieve curve CSV: a header row naming the columns sieve_mm (opening, mm, > 0) and
  // percent_passing (% of the mass, 0..100); other columns are ignored; '#' lines are comments;
  // rows in any order. Percent passing must not decrease as the opening grows. The curve is
  // trimmed to the last point at its smallest percent and the first 100 % point, so repeated 0 %
  // rows at the small end and 100 % rows at the top are fine. If the smallest sieve still passes
  // some mass (> 0 %), those fines are left out of the sample: the curve is renormalised so that
  // the smallest sieve passes 0 % (describe() says how much was left out). Example:
  // data/sand_psd.csv. Errors name the file, the line, the column and the value and say what is
  // valid: missing column, non-numeric value, opening <= 0, percent outside [0, 100], percent
  // decreasing with the opening, one opening with two percents, no 100 % point, no point below
  // 100 %.
  static SizeDistribution read_sieve_csv(const std::filesystem::path& file);

  Kind kind() const { return kind_; }
  // F(d): mass fraction of grains with diameter <= d, 0..1.
  double fraction_passing(double d) const;
  // Inverse of F (d_10 = diameter_at(0.1), d_50, ...): the smallest diameter d with
  // F(d) >= fraction (for a mixture or mono one of its diameters). fraction in [0, 1].
  double diameter_at(double fraction) const;
  double d_min() const;
  double d_max() const;
  // Diameters that define the curve: mono: the diameter; uniform: both ends; mixture: its
  // diameters; sieve: the points after trimming. Increasing.
  std::vector<double> curve_diameters() const;
  // Expected volume of one grain BY COUNT, m^3: (pi/6) / integral(d^-3 dF). Total solid volume /
  // this = number of grains.
  double mean_grain_volume() const;
  // Scaled copy: every diameter times factor (> 0), fractions unchanged (grain scaling of a
  // sample). Exact: diameter_at(f) of the copy is factor * diameter_at(f) of this, bit for bit.
  SizeDistribution scaled(double factor) const;

  // `count` diameters whose mass grading matches the curve as closely as possible, in a random
  // order. Continuous kinds: stratified sampling of the count distribution, grain k is the count
  // CDF inverted (in closed form) at (k + u_k) / count, u_k uniform in [0, 1). Mixture: the
  // number of grains of each size is the largest-remainder rounding of count * count fraction
  // (ties to the smaller diameter). Mono: every grain has the diameter. The order is a
  // Fisher-Yates shuffle. Random numbers: std::mt19937_64 seeded with `seed` (its output is fixed
  // by the standard), 53-bit doubles from its raw output and an unbiased bounded draw written
  // here, so no standard-library distribution is involved. The diameters then depend only on libm
  // (cbrt, exp, log) agreeing in the last bit.
  std::vector<double> sample_diameters(std::size_t count, std::uint64_t seed) const;

  // One line for summaries, e.g. "uniform 0.2-0.8 mm by mass".
  std::string describe() const;

 private:
  SizeDistribution() = default;
  double shape_inverse_count_cdf(double p) const;  // in unscaled diameters
  void compute_count_weights();

  Kind kind_ = Kind::kMono;
  // Unscaled diameters (the actual ones are scale_ times these, computed on use so that scaled()
  // is exact) and the cumulative mass fraction at each: mono {D}/{1}, uniform {a, b}/{0, 1},
  // mixture sizes / cumulative including that size, sieve points / F at each (first 0, last 1).
  std::vector<double> d_;
  std::vector<double> f_;
  // Cumulative count weight integral(d^-3 dF) up to each entry of d_, unscaled diameters.
  std::vector<double> count_cum_;
  double scale_ = 1.0;
  std::string source_;           // sieve: file name
  double fines_left_out_ = 0;    // sieve: mass fraction finer than the smallest sieve, dropped
  std::size_t file_points_ = 0;  // sieve: rows in the file
};

// Achieved grading of a set of diameters (mass of each d^3, equal density): at each diameter of
// `at`, the mass fraction of the grains with diameter <= it (0..1; all 0 if `diameters` is empty).
std::vector<double> achieved_passing(const std::vector<double>& diameters,
                                     const std::vector<double>& at);
// Diameters at which gradings are compared: the target's curve_diameters() plus `log_spaced`
// log-spaced diameters from d_min to d_max, sorted and without repeats.
std::vector<double> grading_check_diameters(const SizeDistribution& target,
                                            std::size_t log_spaced = 50);
// Max |F_target - F_achieved| over grading_check_diameters(target), fraction units (0.01 = 1 %
// passing).
double max_grading_deviation(const SizeDistribution& target, const std::vector<double>& diameters);
// CSV text, header "diameter [m],target_passing [%],achieved_passing [%]" and one row per check
// diameter, for writing next to a generated sample.
std::string grading_csv(const SizeDistribution& target, const std::vector<double>& diameters);

// Mass median (d50 by mass) of a set of diameters of equal density.
double mass_median_diameter(std::vector<double> diameters);

}  // namespace micpdem
