#include "sample/size_distribution.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <numbers>
#include <random>
#include <sstream>
#include <utility>

#include "core/csv.hpp"
#include "core/error.hpp"

namespace micpdem {

// Count weights, with n(d) dd ∝ d^-3 dF:
// - sieve segment [d1, d2], F linear in ln d: dF = c dln d with c = (F2 - F1) / ln(d2 / d1), so
//   integral(d^-3 dF) over [d1, x] = c (d1^-3 - x^-3) / 3. A fraction s of the segment's weight
//   is reached where x^-3 = (1 - s) d1^-3 + s d2^-3 (the inverse in closed form).
// - uniform [a, b], F linear in d: dF = dd / (b - a), integral over [a, x] = (a^-2 - x^-2) /
//   (2 (b - a)); a fraction s is reached where x^-2 = (1 - s) a^-2 + s b^-2.
// - mixture / mono: sum of f_i d_i^-3.

namespace {

std::string mm(double metres) {
  return fmt::format("{:.4g}", metres * 1e3);
}

// Unbiased draw in [0, bound) by rejection from the raw 64-bit output.
std::uint64_t bounded(std::mt19937_64& rng, std::uint64_t bound) {
  const std::uint64_t max = std::numeric_limits<std::uint64_t>::max();
  const std::uint64_t limit = max - max % bound;
  std::uint64_t draw;
  do {
    draw = rng();
  } while (draw >= limit);
  return draw % bound;
}

// Uniform in [0, 1) from the top 53 bits.
double uniform01(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

void shuffle(std::vector<double>& v, std::mt19937_64& rng) {
  for (std::size_t i = v.size(); i > 1; --i) std::swap(v[i - 1], v[bounded(rng, i)]);
}

bool positive_finite(double x) {
  return std::isfinite(x) && x > 0;
}

}  // namespace

void SizeDistribution::compute_count_weights() {
  count_cum_.assign(d_.size(), 0.0);
  switch (kind_) {
    case Kind::kMono:
      count_cum_[0] = std::pow(d_[0], -3);
      break;
    case Kind::kUniform: {
      const double a = d_[0], b = d_[1];
      count_cum_[1] = (1.0 / (a * a) - 1.0 / (b * b)) / (2.0 * (b - a));
      break;
    }
    case Kind::kMixture: {
      double sum = 0, previous = 0;
      for (std::size_t i = 0; i < d_.size(); ++i) {
        sum += (f_[i] - previous) * std::pow(d_[i], -3);
        previous = f_[i];
        count_cum_[i] = sum;
      }
      break;
    }
    case Kind::kSieve: {
      double sum = 0;
      for (std::size_t i = 0; i + 1 < d_.size(); ++i) {
        const double df = f_[i + 1] - f_[i];
        if (df > 0) {
          const double c = df / std::log(d_[i + 1] / d_[i]);
          sum += c * (std::pow(d_[i], -3) - std::pow(d_[i + 1], -3)) / 3.0;
        }
        count_cum_[i + 1] = sum;
      }
      break;
    }
  }
}

SizeDistribution SizeDistribution::mono(double diameter) {
  if (!positive_finite(diameter)) {
    throw InputError(
        fmt::format("mono-sized grading: diameter {} m: must be a finite number > 0", diameter));
  }
  SizeDistribution s;
  s.kind_ = Kind::kMono;
  s.d_ = {diameter};
  s.f_ = {1.0};
  s.compute_count_weights();
  return s;
}

SizeDistribution SizeDistribution::uniform(double d_min, double d_max) {
  if (!positive_finite(d_min) || !positive_finite(d_max) || !(d_min < d_max)) {
    throw InputError(fmt::format(
        "uniform grading: d_min {} m, d_max {} m: need finite 0 < d_min < d_max (equal: use a "
        "mono-sized grading)",
        d_min, d_max));
  }
  SizeDistribution s;
  s.kind_ = Kind::kUniform;
  s.d_ = {d_min, d_max};
  s.f_ = {0.0, 1.0};
  s.compute_count_weights();
  return s;
}

SizeDistribution SizeDistribution::mixture(std::vector<double> diameters,
                                           std::vector<double> mass_fractions) {
  if (diameters.empty() || diameters.size() != mass_fractions.size()) {
    throw InputError(fmt::format(
        "mixture grading: {} diameters and {} mass fractions: need as many of each, at least one",
        diameters.size(), mass_fractions.size()));
  }
  std::vector<std::pair<double, double>> sizes;
  double total = 0;
  for (std::size_t i = 0; i < diameters.size(); ++i) {
    if (!positive_finite(diameters[i])) {
      throw InputError(fmt::format(
          "mixture grading: diameter {} ({} m): must be a finite number > 0", i + 1, diameters[i]));
    }
    if (!positive_finite(mass_fractions[i])) {
      throw InputError(
          fmt::format("mixture grading: mass fraction {} ({}): must be a finite "
                      "number > 0 (leave out sizes without mass)",
                      i + 1, mass_fractions[i]));
    }
    sizes.emplace_back(diameters[i], mass_fractions[i]);
    total += mass_fractions[i];
  }
  std::stable_sort(sizes.begin(), sizes.end(),
                   [](const auto& x, const auto& y) { return x.first < y.first; });
  SizeDistribution s;
  s.kind_ = Kind::kMixture;
  double cumulative = 0;
  for (const auto& [d, f] : sizes) {
    cumulative += f;
    if (!s.d_.empty() && s.d_.back() == d) {
      s.f_.back() = cumulative / total;
    } else {
      s.d_.push_back(d);
      s.f_.push_back(cumulative / total);
    }
  }
  s.f_.back() = 1.0;
  s.compute_count_weights();
  return s;
}

SizeDistribution SizeDistribution::read_sieve_csv(const std::filesystem::path& file) {
  const std::string name = file.string();
  std::ifstream in(file);
  if (!in) throw InputError(fmt::format("{}: sieve curve not found or unreadable", name));
  std::vector<std::string> header;
  std::size_t c_sieve = 0, c_percent = 0;
  struct Row {
    double opening_mm, percent;
    std::size_t line;
  };
  std::vector<Row> rows;
  std::string line;
  std::size_t number = 0;
  while (std::getline(in, line)) {
    ++number;
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    const std::vector<std::string> cells = split_csv_line(line);
    if (header.empty()) {
      header = cells;
      auto column = [&](const std::string& wanted) {
        const auto it = std::find(header.begin(), header.end(), wanted);
        if (it == header.end()) {
          std::string present;
          for (const auto& h : header) present += (present.empty() ? "" : ", ") + h;
          throw InputError(fmt::format(
              "{}:{}: missing column '{}' (columns present: {}; need sieve_mm,percent_passing)",
              name, number, wanted, present));
        }
        return static_cast<std::size_t>(it - header.begin());
      };
      c_sieve = column("sieve_mm");
      c_percent = column("percent_passing");
      continue;
    }
    if (cells.size() != header.size()) {
      throw InputError(fmt::format("{}:{}: {} values for {} columns ({})", name, number,
                                   cells.size(), header.size(), line));
    }
    auto number_in = [&](std::size_t c, const char* unit) {
      char* end = nullptr;
      const double v = std::strtod(cells[c].c_str(), &end);
      if (cells[c].empty() || *end != '\0' || !std::isfinite(v)) {
        throw InputError(fmt::format("{}:{}: column '{}' value '{}': must be a finite number ({})",
                                     name, number, header[c], cells[c], unit));
      }
      return v;
    };
    const double opening = number_in(c_sieve, "mm");
    const double percent = number_in(c_percent, "%");
    if (!(opening > 0)) {
      throw InputError(
          fmt::format("{}:{}: column 'sieve_mm' value {}: must be a sieve opening > 0 "
                      "mm (leave out a pan row)",
                      name, number, opening));
    }
    if (percent < 0 || percent > 100) {
      throw InputError(
          fmt::format("{}:{}: column 'percent_passing' value {}: must be in [0, 100] %", name,
                      number, percent));
    }
    rows.push_back({opening, percent, number});
  }
  if (header.empty() || rows.empty()) {
    throw InputError(fmt::format(
        "{}: no header and data rows found (need a header sieve_mm,percent_passing and rows)",
        name));
  }
  std::stable_sort(rows.begin(), rows.end(),
                   [](const Row& a, const Row& b) { return a.opening_mm < b.opening_mm; });
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const Row& a = rows[i - 1];
    const Row& b = rows[i];
    if (b.opening_mm == a.opening_mm && b.percent != a.percent) {
      throw InputError(fmt::format(
          "{}:{}: column 'sieve_mm' value {}: opening repeated with a different percent passing "
          "({} % here, {} % at line {}); each opening must have one value",
          name, b.line, b.opening_mm, b.percent, a.percent, a.line));
    }
    if (b.percent < a.percent) {
      throw InputError(fmt::format(
          "{}:{}: column 'percent_passing' value {} at sieve_mm {}: must not decrease as the "
          "opening grows (line {} has {} % at {} mm)",
          name, b.line, b.percent, b.opening_mm, a.line, a.percent, a.opening_mm));
    }
  }
  const auto full =
      std::find_if(rows.begin(), rows.end(), [](const Row& r) { return r.percent == 100; });
  if (full == rows.end()) {
    throw InputError(fmt::format(
        "{}: column 'percent_passing' never reaches 100 (largest {} % at {} mm): the curve needs "
        "a sieve that passes 100 %",
        name, rows.back().percent, rows.back().opening_mm));
  }
  if (rows.front().percent == 100) {
    throw InputError(fmt::format(
        "{}: column 'percent_passing' is 100 on every row: the curve needs a sieve that passes "
        "less than 100 %",
        name));
  }
  // Trim: from the last row at the smallest percent to the first 100 % row; drop repeated
  // openings (same percent, checked above).
  std::size_t begin = 0;
  while (begin + 1 < rows.size() && rows[begin + 1].percent == rows.front().percent) ++begin;
  const auto end = static_cast<std::size_t>(full - rows.begin()) + 1;
  const double p0 = rows[begin].percent;
  SizeDistribution s;
  s.kind_ = Kind::kSieve;
  for (std::size_t i = begin; i < end; ++i) {
    if (!s.d_.empty() && s.d_.back() == rows[i].opening_mm * 1e-3) continue;
    s.d_.push_back(rows[i].opening_mm * 1e-3);
    s.f_.push_back((rows[i].percent - p0) / (100.0 - p0));
  }
  s.f_.front() = 0.0;
  s.f_.back() = 1.0;
  s.fines_left_out_ = p0 / 100.0;
  s.source_ = file.filename().string();
  s.file_points_ = rows.size();
  s.compute_count_weights();
  return s;
}

double SizeDistribution::fraction_passing(double d) const {
  switch (kind_) {
    case Kind::kMono:
    case Kind::kMixture: {
      // Compare actual (scaled) diameters so that F jumps exactly at the sampled diameters.
      double f = 0;
      for (std::size_t i = 0; i < d_.size() && scale_ * d_[i] <= d; ++i) f = f_[i];
      return f;
    }
    case Kind::kUniform: {
      if (d <= scale_ * d_[0]) return 0.0;
      if (d >= scale_ * d_[1]) return 1.0;
      const double t = (d / scale_ - d_[0]) / (d_[1] - d_[0]);
      return std::clamp(t, 0.0, 1.0);
    }
    case Kind::kSieve: {
      if (d <= scale_ * d_.front()) return 0.0;
      if (d >= scale_ * d_.back()) return 1.0;
      const double x = d / scale_;
      std::size_t i =
          static_cast<std::size_t>(std::upper_bound(d_.begin(), d_.end(), x) - d_.begin());
      i = std::clamp<std::size_t>(i, 1, d_.size() - 1);
      const double t = std::clamp(std::log(x / d_[i - 1]) / std::log(d_[i] / d_[i - 1]), 0.0, 1.0);
      return f_[i - 1] + t * (f_[i] - f_[i - 1]);
    }
  }
  return 0.0;
}

double SizeDistribution::diameter_at(double fraction) const {
  if (!(fraction >= 0 && fraction <= 1)) {
    throw InputError(fmt::format(
        "grading {}: fraction passing {}: must be in [0, 1] (0.5 for d_50)", describe(), fraction));
  }
  switch (kind_) {
    case Kind::kMono:
    case Kind::kMixture: {
      const auto it = std::lower_bound(f_.begin(), f_.end(), fraction);
      return scale_ * d_[static_cast<std::size_t>(it - f_.begin())];
    }
    case Kind::kUniform:
      return scale_ * (d_[0] + fraction * (d_[1] - d_[0]));
    case Kind::kSieve: {
      const auto j =
          static_cast<std::size_t>(std::lower_bound(f_.begin(), f_.end(), fraction) - f_.begin());
      if (j == 0) return scale_ * d_[0];
      // f_[j - 1] < fraction <= f_[j]: a rising segment.
      const double t = (fraction - f_[j - 1]) / (f_[j] - f_[j - 1]);
      return scale_ * (d_[j - 1] * std::exp(t * std::log(d_[j] / d_[j - 1])));
    }
  }
  return 0.0;
}

double SizeDistribution::d_min() const {
  return scale_ * d_.front();
}
double SizeDistribution::d_max() const {
  return scale_ * d_.back();
}

std::vector<double> SizeDistribution::curve_diameters() const {
  std::vector<double> out;
  for (double d : d_) out.push_back(scale_ * d);
  return out;
}

double SizeDistribution::mean_grain_volume() const {
  const double s3 = scale_ * scale_ * scale_;
  return std::numbers::pi / 6.0 / count_cum_.back() * s3;
}

SizeDistribution SizeDistribution::scaled(double factor) const {
  if (!positive_finite(factor)) {
    throw InputError(fmt::format("grading {}: scale factor {}: must be a finite number > 0",
                                 describe(), factor));
  }
  SizeDistribution s = *this;
  s.scale_ = scale_ * factor;
  return s;
}

double SizeDistribution::shape_inverse_count_cdf(double p) const {
  const double w = p * count_cum_.back();
  if (kind_ == Kind::kUniform) {
    const double s = std::clamp(p, 0.0, 1.0);
    const double a = d_[0], b = d_[1];
    const double x = 1.0 / std::sqrt((1 - s) / (a * a) + s / (b * b));
    return std::clamp(x, a, b);
  }
  // Sieve: the segment whose cumulative weight passes w (flat segments have none).
  auto idx = static_cast<std::size_t>(
      std::upper_bound(count_cum_.begin() + 1, count_cum_.end(), w) - count_cum_.begin());
  double s;
  if (idx == count_cum_.size()) {  // w at the very top (rounding): end of the last rising segment
    idx = count_cum_.size() - 1;
    while (idx > 1 && count_cum_[idx] == count_cum_[idx - 1]) --idx;
    s = 1.0;
  } else {
    s = (w - count_cum_[idx - 1]) / (count_cum_[idx] - count_cum_[idx - 1]);
  }
  s = std::clamp(s, 0.0, 1.0);
  const double d1 = d_[idx - 1], d2 = d_[idx];
  const double x = 1.0 / std::cbrt((1 - s) / (d1 * d1 * d1) + s / (d2 * d2 * d2));
  return std::clamp(x, d1, d2);
}

std::vector<double> SizeDistribution::sample_diameters(std::size_t count,
                                                       std::uint64_t seed) const {
  std::vector<double> out;
  out.reserve(count);
  std::mt19937_64 rng(seed);
  switch (kind_) {
    case Kind::kMono:
      out.assign(count, scale_ * d_[0]);
      return out;
    case Kind::kMixture: {
      // Count fractions, then exact numbers by largest remainder (ties to the smaller diameter).
      const std::size_t n = d_.size();
      std::vector<std::size_t> number(n);
      std::vector<std::pair<double, std::size_t>> remainder;
      std::size_t assigned = 0;
      double previous = 0;
      for (std::size_t i = 0; i < n; ++i) {
        const double q = (count_cum_[i] - previous) / count_cum_.back();
        previous = count_cum_[i];
        const double exact = q * static_cast<double>(count);
        number[i] = static_cast<std::size_t>(std::floor(exact));
        remainder.emplace_back(exact - std::floor(exact), i);
        assigned += number[i];
      }
      std::stable_sort(remainder.begin(), remainder.end(),
                       [](const auto& a, const auto& b) { return a.first > b.first; });
      for (std::size_t k = 0; assigned < count && k < remainder.size(); ++k, ++assigned) {
        ++number[remainder[k].second];
      }
      for (std::size_t i = 0; i < n; ++i) out.insert(out.end(), number[i], scale_ * d_[i]);
      out.resize(count, scale_ * d_.back());  // only if rounding left the total short
      break;
    }
    case Kind::kUniform:
    case Kind::kSieve:
      for (std::size_t k = 0; k < count; ++k) {
        const double p = (static_cast<double>(k) + uniform01(rng)) / static_cast<double>(count);
        out.push_back(scale_ * shape_inverse_count_cdf(p));
      }
      break;
  }
  shuffle(out, rng);
  return out;
}

std::string SizeDistribution::describe() const {
  std::string text;
  switch (kind_) {
    case Kind::kMono:
      text = fmt::format("mono-sized {} mm", mm(d_min()));
      break;
    case Kind::kUniform:
      text = fmt::format("uniform {}-{} mm by mass", mm(d_min()), mm(d_max()));
      break;
    case Kind::kMixture: {
      text = "mixture ";
      double previous = 0;
      for (std::size_t i = 0; i < d_.size(); ++i) {
        text += fmt::format("{}{} mm {:.4g} %", i == 0 ? "" : ", ", mm(scale_ * d_[i]),
                            100 * (f_[i] - previous));
        previous = f_[i];
      }
      text += " by mass";
      break;
    }
    case Kind::kSieve:
      text = fmt::format("sieve curve {} ({} points, log-linear): {}-{} mm, d50 {} mm by mass",
                         source_, d_.size(), mm(d_min()), mm(d_max()), mm(diameter_at(0.5)));
      if (fines_left_out_ > 0) {
        text +=
            fmt::format(", {:.4g} % finer than {} mm left out", 100 * fines_left_out_, mm(d_min()));
      }
      break;
  }
  if (scale_ != 1.0) text += fmt::format(" (grains scaled x{:.6g})", scale_);
  return text;
}

std::vector<double> achieved_passing(const std::vector<double>& diameters,
                                     const std::vector<double>& at) {
  std::vector<double> sorted = diameters;
  std::sort(sorted.begin(), sorted.end());
  std::vector<double> mass_below(sorted.size() + 1, 0.0);  // prefix sums, small grains first
  for (std::size_t i = 0; i < sorted.size(); ++i) {
    mass_below[i + 1] = mass_below[i] + sorted[i] * sorted[i] * sorted[i];
  }
  std::vector<double> out;
  out.reserve(at.size());
  for (double d : at) {
    if (sorted.empty()) {
      out.push_back(0.0);
      continue;
    }
    const auto n = static_cast<std::size_t>(std::upper_bound(sorted.begin(), sorted.end(), d) -
                                            sorted.begin());
    out.push_back(mass_below[n] / mass_below.back());
  }
  return out;
}

std::vector<double> grading_check_diameters(const SizeDistribution& target,
                                            std::size_t log_spaced) {
  std::vector<double> out = target.curve_diameters();
  const double lo = target.d_min(), hi = target.d_max();
  if (hi > lo) {
    for (std::size_t k = 0; k < log_spaced; ++k) {
      const double t =
          log_spaced > 1 ? static_cast<double>(k) / static_cast<double>(log_spaced - 1) : 0.5;
      out.push_back(k == 0 ? lo : k + 1 == log_spaced ? hi : lo * std::pow(hi / lo, t));
    }
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

double max_grading_deviation(const SizeDistribution& target, const std::vector<double>& diameters) {
  const std::vector<double> at = grading_check_diameters(target);
  const std::vector<double> achieved = achieved_passing(diameters, at);
  double worst = 0;
  for (std::size_t i = 0; i < at.size(); ++i) {
    worst = std::max(worst, std::abs(target.fraction_passing(at[i]) - achieved[i]));
  }
  return worst;
}

std::string grading_csv(const SizeDistribution& target, const std::vector<double>& diameters) {
  const std::vector<double> at = grading_check_diameters(target);
  const std::vector<double> achieved = achieved_passing(diameters, at);
  std::string text = "diameter [m],target_passing [%],achieved_passing [%]\n";
  for (std::size_t i = 0; i < at.size(); ++i) {
    text += fmt::format("{:.9g},{:.4f},{:.4f}\n", at[i], 100 * target.fraction_passing(at[i]),
                        100 * achieved[i]);
  }
  return text;
}

double mass_median_diameter(std::vector<double> d) {
  std::sort(d.begin(), d.end());
  double total = 0;
  for (double x : d) total += x * x * x;
  double cum = 0;
  for (double x : d) {
    cum += x * x * x;
    if (cum >= 0.5 * total) return x;
  }
  return d.empty() ? 0.0 : d.back();
}

}  // namespace micpdem
