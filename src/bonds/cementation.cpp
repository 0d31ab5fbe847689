#include "bonds/cementation.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <random>
#include <sstream>

#include "core/csv.hpp"
#include "core/error.hpp"

namespace micpdem {

namespace {

// A small CSV reader for numeric tables with a header row; '#' lines are comments. Written here
// because the tables are tiny and a dependency for this would be heavier than the code.
struct NumericCsv {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  std::vector<std::size_t> line_of_row;
};

NumericCsv read_numeric_csv(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw InputError(fmt::format("{}: table not found or unreadable", file.string()));
  NumericCsv csv;
  std::string line;
  std::size_t number = 0;
  while (std::getline(in, line)) {
    ++number;
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    const std::vector<std::string> cells = split_csv_line(line);
    if (csv.header.empty()) {
      csv.header = cells;
      continue;
    }
    if (cells.size() != csv.header.size()) {
      throw InputError(fmt::format("{}:{}: {} values for {} columns ({})", file.string(), number,
                                   cells.size(), csv.header.size(), line));
    }
    std::vector<double> values;
    for (std::size_t c = 0; c < cells.size(); ++c) {
      char* end = nullptr;
      const double v = std::strtod(cells[c].c_str(), &end);
      if (cells[c].empty() || *end != '\0' || !std::isfinite(v)) {
        throw InputError(fmt::format("{}:{}: column '{}' value '{}': must be a finite number",
                                     file.string(), number, csv.header[c], cells[c]));
      }
      values.push_back(v);
    }
    csv.rows.push_back(values);
    csv.line_of_row.push_back(number);
  }
  if (csv.header.empty() || csv.rows.empty()) {
    throw InputError(fmt::format("{}: no header and data rows found", file.string()));
  }
  return csv;
}

std::size_t column(const NumericCsv& csv, const std::filesystem::path& file,
                   const std::string& name) {
  const auto it = std::find(csv.header.begin(), csv.header.end(), name);
  if (it == csv.header.end()) {
    std::string present;
    for (const auto& h : csv.header) present += (present.empty() ? "" : ", ") + h;
    throw InputError(
        fmt::format("{}: missing column '{}' (columns present: {})", file.string(), name, present));
  }
  return static_cast<std::size_t>(it - csv.header.begin());
}

}  // namespace

BondTable BondTable::read_csv(const std::filesystem::path& file) {
  const NumericCsv csv = read_numeric_csv(file);
  const std::size_t c_level = column(csv, file, "cementation_percent");
  const std::size_t c_cn = column(csv, file, "normal_cohesion_pa");
  const std::size_t c_cs = column(csv, file, "shear_cohesion_pa");
  const std::size_t c_mu = column(csv, file, "sliding_friction_coeff");
  const std::size_t c_phi = column(csv, file, "friction_angle_deg");
  const std::size_t c_e = column(csv, file, "elastic_modulus_pa");
  const std::size_t c_kn = column(csv, file, "normal_stiffness_n_per_m");
  const std::size_t c_ks = column(csv, file, "shear_stiffness_n_per_m");
  const std::size_t c_roll = column(csv, file, "rolling_resistance_coeff");
  const auto twist_it = std::find(csv.header.begin(), csv.header.end(), "twist_resistance_coeff");
  const bool has_twist = twist_it != csv.header.end();
  const auto c_twist = static_cast<std::size_t>(twist_it - csv.header.begin());
  // Optional columns (the unit cell's table): absent -> npos, the row keeps NaN.
  auto optional_column = [&](const char* name) {
    const auto it = std::find(csv.header.begin(), csv.header.end(), name);
    return it == csv.header.end() ? std::string::npos
                                  : static_cast<std::size_t>(it - csv.header.begin());
  };
  const std::size_t c_kr = optional_column("rolling_stiffness_coeff");
  const std::size_t c_ktw = optional_column("twist_stiffness_coeff");
  const std::size_t c_cr = optional_column("rolling_cohesion_pa");
  const std::size_t c_ctw = optional_column("twist_cohesion_pa");
  BondTable table;
  for (std::size_t r = 0; r < csv.rows.size(); ++r) {
    const auto& v = csv.rows[r];
    const std::size_t line = csv.line_of_row[r];
    auto check = [&](std::size_t c, bool ok, const char* valid) {
      if (!ok) {
        throw InputError(fmt::format("{}:{}: column '{}' value {}: {}", file.string(), line,
                                     csv.header[c], v[c], valid));
      }
    };
    check(c_level, v[c_level] >= 0 && v[c_level] <= 100, "must be a level in [0, 100] %");
    check(c_cn, v[c_cn] >= 0, "must be >= 0 (Pa)");
    check(c_cs, v[c_cs] >= 0, "must be >= 0 (Pa)");
    check(c_mu, v[c_mu] >= 0, "must be >= 0");
    check(c_phi, v[c_phi] >= 0 && v[c_phi] < 90, "must be in [0, 90) degrees");
    check(c_e, v[c_e] > 0, "must be > 0 (Pa)");
    check(c_kn, v[c_kn] > 0, "must be > 0 (N/m)");
    check(c_ks, v[c_ks] >= 0, "must be >= 0 (N/m)");
    check(c_roll, v[c_roll] >= 0, "must be >= 0");
    if (has_twist) check(c_twist, v[c_twist] >= 0, "must be >= 0");
    for (const std::size_t c : {c_kr, c_ktw, c_cr, c_ctw}) {
      if (c != std::string::npos) check(c, v[c] >= 0, "must be >= 0");
    }
    if (!table.rows_.empty() && v[c_level] <= table.rows_.back().level) {
      check(c_level, false, "levels must increase strictly from row to row");
    }
    BondTableRow row;
    row.level = v[c_level];
    row.normal_cohesion = v[c_cn];
    row.shear_cohesion = v[c_cs];
    row.sliding_friction_coeff = v[c_mu];
    row.friction_angle_deg = v[c_phi];
    row.elastic_modulus = v[c_e];
    row.stiffness_ratio = v[c_ks] / v[c_kn];
    row.rolling_resistance = v[c_roll];
    if (has_twist) row.twist_resistance = v[c_twist];
    if (c_kr != std::string::npos) row.rolling_stiffness_coeff = v[c_kr];
    if (c_ktw != std::string::npos) row.twist_stiffness_coeff = v[c_ktw];
    if (c_cr != std::string::npos) row.rolling_cohesion = v[c_cr];
    if (c_ctw != std::string::npos) row.twist_cohesion = v[c_ctw];
    table.rows_.push_back(row);
  }
  return table;
}

BondTableRow BondTable::at(double level, LevelInterpolation interpolation) const {
  if (level <= rows_.front().level) return rows_.front();
  if (level >= rows_.back().level) return rows_.back();
  const auto upper = std::upper_bound(rows_.begin(), rows_.end(), level,
                                      [](double l, const BondTableRow& r) { return l < r.level; });
  const BondTableRow& b = *upper;
  const BondTableRow& a = *(upper - 1);
  const double t = (level - a.level) / (b.level - a.level);
  auto lerp = [&](double x, double y) {
    // Cohesions and moduli span orders of magnitude between levels: logarithmic interpolation
    // follows them geometrically (only where both ends are positive).
    if (interpolation == LevelInterpolation::kLogarithmic && x > 0 && y > 0) {
      return std::exp(std::log(x) + t * (std::log(y) - std::log(x)));
    }
    return x + t * (y - x);
  };
  BondTableRow out;
  out.level = level;
  out.normal_cohesion = lerp(a.normal_cohesion, b.normal_cohesion);
  out.shear_cohesion = lerp(a.shear_cohesion, b.shear_cohesion);
  out.elastic_modulus = lerp(a.elastic_modulus, b.elastic_modulus);
  // Ratios, coefficients and angles interpolate linearly.
  out.sliding_friction_coeff =
      a.sliding_friction_coeff + t * (b.sliding_friction_coeff - a.sliding_friction_coeff);
  out.friction_angle_deg = a.friction_angle_deg + t * (b.friction_angle_deg - a.friction_angle_deg);
  out.stiffness_ratio = a.stiffness_ratio + t * (b.stiffness_ratio - a.stiffness_ratio);
  out.rolling_resistance = a.rolling_resistance + t * (b.rolling_resistance - a.rolling_resistance);
  out.twist_resistance = std::isfinite(a.twist_resistance) && std::isfinite(b.twist_resistance)
                             ? a.twist_resistance + t * (b.twist_resistance - a.twist_resistance)
                             : std::numeric_limits<double>::infinity();
  // Optional columns are present in every row or in none (one table); NaN stays NaN.
  out.rolling_stiffness_coeff =
      a.rolling_stiffness_coeff + t * (b.rolling_stiffness_coeff - a.rolling_stiffness_coeff);
  out.twist_stiffness_coeff =
      a.twist_stiffness_coeff + t * (b.twist_stiffness_coeff - a.twist_stiffness_coeff);
  out.rolling_cohesion = lerp(a.rolling_cohesion, b.rolling_cohesion);
  out.twist_cohesion = lerp(a.twist_cohesion, b.twist_cohesion);
  return out;
}

const std::vector<std::string>& BondTable::scalable_columns() {
  static const std::vector<std::string> names = {
      "normal_cohesion_pa",      "shear_cohesion_pa",     "elastic_modulus_pa",
      "rolling_resistance_coeff", "twist_resistance_coeff", "rolling_stiffness_coeff",
      "twist_stiffness_coeff",   "rolling_cohesion_pa",   "twist_cohesion_pa"};
  return names;
}

namespace {
double BondTableRow::*scalable_member(const std::string& name) {
  if (name == "normal_cohesion_pa") return &BondTableRow::normal_cohesion;
  if (name == "shear_cohesion_pa") return &BondTableRow::shear_cohesion;
  if (name == "elastic_modulus_pa") return &BondTableRow::elastic_modulus;
  if (name == "rolling_resistance_coeff") return &BondTableRow::rolling_resistance;
  if (name == "twist_resistance_coeff") return &BondTableRow::twist_resistance;
  if (name == "rolling_stiffness_coeff") return &BondTableRow::rolling_stiffness_coeff;
  if (name == "twist_stiffness_coeff") return &BondTableRow::twist_stiffness_coeff;
  if (name == "rolling_cohesion_pa") return &BondTableRow::rolling_cohesion;
  if (name == "twist_cohesion_pa") return &BondTableRow::twist_cohesion;
  throw InputError(fmt::format("'{}' is not a column that can be scaled (valid: {})", name,
                               fmt::join(BondTable::scalable_columns(), ", ")));
}
}  // namespace

BondTable BondTable::scaled(const std::vector<std::pair<std::string, double>>& multipliers,
                            const std::vector<std::pair<std::string, double>>& level_exponents) const {
  BondTable out = *this;
  // The stiffnesses follow the modulus (k_n = 2 E_c R1 R2 / (R1 + R2)), their ratio is kept;
  // a column the table does not have (NaN) is an error, an elastic twist (+inf) stays as it is.
  const auto member_of = [&](const std::string& name) {
    double BondTableRow::*member = scalable_member(name);
    if (std::all_of(out.rows_.begin(), out.rows_.end(),
                    [&](const BondTableRow& row) { return std::isnan(row.*member); })) {
      throw InputError(fmt::format("'{}': the table has no such column to scale", name));
    }
    return member;
  };
  for (const auto& [name, factor] : multipliers) {
    double BondTableRow::*member = member_of(name);
    if (!(std::isfinite(factor) && factor > 0)) {
      throw InputError(fmt::format("'{}' = {}: the multiplier must be a number > 0", name, factor));
    }
    for (BondTableRow& row : out.rows_) row.*member *= factor;
  }
  for (const auto& [name, exponent] : level_exponents) {
    double BondTableRow::*member = member_of(name);
    if (!std::isfinite(exponent)) {
      throw InputError(fmt::format("'{}' = {}: the level exponent must be a finite number", name,
                                   exponent));
    }
    if (exponent == 0.0) continue;
    for (BondTableRow& row : out.rows_) {
      if (row.level <= 0.0) {
        throw InputError(fmt::format(
            "'{}' = {}: a level exponent needs every row's level > 0 (the table has a row at {} %)",
            name, exponent, row.level));
      }
      row.*member *= std::pow(row.level / kScaleReferenceLevel, exponent);
    }
  }
  return out;
}

std::vector<CementationGroup> read_graded_model(const std::filesystem::path& file,
                                                int model_number) {
  const NumericCsv csv = read_numeric_csv(file);
  const std::size_t c_model = column(csv, file, "model");
  std::vector<std::size_t> groups;
  for (int g = 1;; ++g) {
    const std::string name = fmt::format("group{}_percent", g);
    if (std::find(csv.header.begin(), csv.header.end(), name) == csv.header.end()) break;
    groups.push_back(column(csv, file, name));
  }
  if (groups.empty()) {
    throw InputError(
        fmt::format("{}: no 'group1_percent', 'group2_percent', ... columns", file.string()));
  }
  std::string models;
  for (std::size_t r = 0; r < csv.rows.size(); ++r) {
    const auto& v = csv.rows[r];
    models += (models.empty() ? "" : ", ") + fmt::format("{}", v[c_model]);
    if (v[c_model] != model_number) continue;
    std::vector<CementationGroup> out;
    for (std::size_t c : groups) {
      if (v[c] < 0 || v[c] > 100) {
        throw InputError(fmt::format("{}:{}: column '{}' value {}: must be a level in [0, 100] %",
                                     file.string(), csv.line_of_row[r], csv.header[c], v[c]));
      }
      out.push_back({1.0 / static_cast<double>(groups.size()), v[c]});
    }
    return out;
  }
  throw InputError(fmt::format("{}: no model {} (models in the table: {})", file.string(),
                               model_number, models));
}

std::vector<double> assign_grain_levels(std::size_t grain_count,
                                        const std::vector<CementationGroup>& groups,
                                        double rest_level, std::uint64_t seed) {
  // Exact group sizes by largest-remainder rounding of fraction * count.
  std::vector<std::size_t> size(groups.size());
  std::vector<std::pair<double, std::size_t>> remainder;
  std::size_t assigned = 0;
  double total_fraction = 0;
  for (std::size_t g = 0; g < groups.size(); ++g) {
    const double exact = groups[g].fraction * static_cast<double>(grain_count);
    size[g] = static_cast<std::size_t>(std::floor(exact));
    remainder.emplace_back(exact - std::floor(exact), g);
    assigned += size[g];
    total_fraction += groups[g].fraction;
  }
  const auto target = static_cast<std::size_t>(
      std::llround(std::min(total_fraction, 1.0) * static_cast<double>(grain_count)));
  std::stable_sort(remainder.begin(), remainder.end(),
                   [](const auto& a, const auto& b) { return a.first > b.first; });
  for (std::size_t k = 0; assigned < target && k < remainder.size(); ++k, ++assigned) {
    ++size[remainder[k].second];
  }
  // Fisher-Yates with an unbiased bounded draw from mt19937_64 (whose output sequence is fixed by
  // the standard), so the assignment is the same on every platform for a seed.
  std::vector<std::size_t> order(grain_count);
  for (std::size_t i = 0; i < grain_count; ++i) order[i] = i;
  std::mt19937_64 rng(seed);
  for (std::size_t i = grain_count; i > 1; --i) {
    const std::uint64_t bound = i;
    const std::uint64_t limit = std::numeric_limits<std::uint64_t>::max() -
                                std::numeric_limits<std::uint64_t>::max() % bound;
    std::uint64_t draw;
    do {
      draw = rng();
    } while (draw >= limit);
    std::swap(order[i - 1], order[draw % bound]);
  }
  std::vector<double> level(grain_count, rest_level);
  std::size_t next = 0;
  for (std::size_t g = 0; g < groups.size(); ++g) {
    for (std::size_t k = 0; k < size[g]; ++k) level[order[next++]] = groups[g].level;
  }
  return level;
}

}  // namespace micpdem
