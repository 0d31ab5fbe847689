#include "calibration/features.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "core/csv.hpp"

namespace micpdem {

const std::vector<double>* ResultTable::column(const std::string& name) const {
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i] == name) return &columns[i];
  }
  return nullptr;
}

ResultTable read_result_table(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error(fmt::format("{} not found", file.string()));
  ResultTable t;
  std::string line;
  bool header = false;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    const std::vector<std::string> cells = split_csv_line(line);
    if (!header) {
      header = true;
      for (std::string c : cells) {
        const auto bracket = c.find(" [");
        if (bracket != std::string::npos) c = c.substr(0, bracket);
        t.names.push_back(c);
      }
      t.columns.resize(t.names.size());
      continue;
    }
    if (cells.size() != t.names.size()) continue;
    for (std::size_t i = 0; i < cells.size(); ++i) {
      t.columns[i].push_back(std::strtod(cells[i].c_str(), nullptr));
    }
  }
  if (!header || t.columns.empty() || t.columns.front().empty()) {
    throw std::runtime_error(fmt::format("{} has no data row", file.string()));
  }
  return t;
}

double summary_number(const nlohmann::json& summary, const std::string& path) {
  const nlohmann::json* node = &summary;
  std::istringstream in(path);
  std::string segment;
  while (std::getline(in, segment, '.')) {
    if (!node->is_object() || !node->contains(segment)) {
      throw std::runtime_error(fmt::format("summary.json has no '{}'", path));
    }
    node = &(*node)[segment];
  }
  if (node->is_boolean()) return node->get<bool>() ? 1.0 : 0.0;
  if (!node->is_number()) {
    throw std::runtime_error(fmt::format("summary.json '{}' is not a number", path));
  }
  return node->get<double>();
}

double interpolate(const std::vector<double>& x, const std::vector<double>& y, double at) {
  if (x.empty()) return std::nan("");
  if (at <= x.front()) return y.front();
  if (at >= x.back()) return y.back();
  const auto it = std::upper_bound(x.begin(), x.end(), at);
  const std::size_t i = static_cast<std::size_t>(it - x.begin());
  const double dx = x[i] - x[i - 1];
  if (dx <= 0) return y[i];
  const double f = (at - x[i - 1]) / dx;
  return y[i - 1] + f * (y[i] - y[i - 1]);
}

void rising_part(std::vector<double>& x, std::vector<double>& y) {
  // Keeps the points whose x exceeds every earlier one (a platen that paused or bounced back).
  std::vector<double> xs, ys;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (xs.empty() || x[i] > xs.back()) {
      xs.push_back(x[i]);
      ys.push_back(y[i]);
    }
  }
  x.swap(xs);
  y.swap(ys);
}

std::vector<double> resample_positions(double lower, double upper, int points) {
  std::vector<double> out;
  for (int i = 0; i < points; ++i) {
    out.push_back(lower + (upper - lower) * static_cast<double>(i) / (points - 1));
  }
  return out;
}

std::vector<double> run_target_values(const Target& target, const std::filesystem::path& run) {
  if (target.kind == TargetKind::kSummary) {
    std::ifstream in(run / "summary.json");
    if (!in) throw std::runtime_error("no summary.json");
    const nlohmann::json summary = nlohmann::json::parse(in);
    return {summary_number(summary, target.feature)};
  }
  const ResultTable table = read_result_table(run / target.csv);
  const std::vector<double>* xs = table.column(target.x_column);
  const std::vector<double>* ys = table.column(target.y_column);
  if (!xs || !ys) {
    std::string names;
    for (const std::string& n : table.names) names += (names.empty() ? "" : ", ") + n;
    throw std::runtime_error(fmt::format("{} has no column '{}' (its columns: {})", target.csv,
                                         xs ? target.y_column : target.x_column, names));
  }
  std::vector<double> x = *xs, y = *ys;
  rising_part(x, y);
  if (target.kind == TargetKind::kCurvePoint) return {interpolate(x, y, target.at)};
  std::vector<double> out;
  for (double at : resample_positions(target.range_lower, target.range_upper, target.points)) {
    out.push_back(interpolate(x, y, at));
  }
  return out;
}

namespace {

double curve_rms_misfit(const Target& target, const std::vector<double>& model) {
  const std::vector<double> at =
      resample_positions(target.range_lower, target.range_upper, target.points);
  double sum = 0;
  for (std::size_t i = 0; i < at.size(); ++i) {
    const double r = (model[i] - interpolate(target.data_x, target.data_y, at[i])) /
                     target.tolerance;
    sum += r * r;
  }
  return std::sqrt(sum / static_cast<double>(at.size()));
}

double standard_error(const std::vector<double>& v) {
  if (v.size() < 2) return 0;
  double mean = 0;
  for (double x : v) mean += x;
  mean /= static_cast<double>(v.size());
  double ss = 0;
  for (double x : v) ss += (x - mean) * (x - mean);
  return std::sqrt(ss / static_cast<double>(v.size() - 1)) / std::sqrt(static_cast<double>(v.size()));
}

}  // namespace

TargetResult combine_seeds(const Target& target, const std::vector<std::vector<double>>& per_seed) {
  TargetResult r;
  const double k = static_cast<double>(per_seed.size());
  if (target.kind != TargetKind::kCurve) {
    std::vector<double> v;
    for (const auto& s : per_seed) v.push_back(s.at(0));
    for (double x : v) r.value += x / k;
    r.standard_error = standard_error(v);
    return r;
  }
  std::vector<double> mean(per_seed.front().size(), 0.0);
  std::vector<double> misfits;
  for (const auto& s : per_seed) {
    for (std::size_t i = 0; i < mean.size(); ++i) mean[i] += s.at(i) / k;
    misfits.push_back(curve_rms_misfit(target, s));
  }
  r.value = curve_rms_misfit(target, mean);
  r.standard_error = standard_error(misfits);
  return r;
}

double target_misfit(const Target& target, double value) {
  if (target.kind == TargetKind::kCurve) return value;
  return (value - target.value) / target.tolerance;
}

double objective(const CalibrationPlan& plan, const std::vector<TargetResult>& targets) {
  double sum = 0, weights = 0;
  for (std::size_t i = 0; i < plan.targets.size(); ++i) {
    const double m = target_misfit(plan.targets[i], targets.at(i).value);
    sum += plan.targets[i].weight * m * m;
    weights += plan.targets[i].weight;
  }
  return weights > 0 ? sum / weights : 0.0;
}

}  // namespace micpdem
