#include "lab/ensemble.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "core/csv.hpp"

namespace micpdem {

namespace {

using json = nlohmann::json;
namespace fs = std::filesystem;

std::optional<json> read_json_file(const fs::path& file) {
  std::ifstream in(file);
  if (!in) return std::nullopt;
  try {
    return json::parse(in);
  } catch (const json::exception&) {
    return std::nullopt;
  }
}

bool completed(const fs::path& run) {
  const auto s = read_json_file(run / "summary.json");
  return s && s->value("status", "") == "completed";
}

std::int64_t seed_of(const fs::path& run) {
  const auto s = read_json_file(run / "summary.json");
  if (!s || !(*s).contains("seed") || !(*s)["seed"].is_number_integer()) return -1;
  return (*s)["seed"].get<std::int64_t>();
}

// Value of a sorted curve at x (linear interpolation; x inside its range).
double interpolate(const XYCurve& c, double x) {
  const auto it = std::lower_bound(c.x.begin(), c.x.end(), x);
  if (it == c.x.begin()) return c.y.front();
  if (it == c.x.end()) return c.y.back();
  const std::size_t i = static_cast<std::size_t>(it - c.x.begin());
  const double x0 = c.x[i - 1], x1 = c.x[i];
  if (x1 == x0) return c.y[i];
  return c.y[i - 1] + (c.y[i] - c.y[i - 1]) * (x - x0) / (x1 - x0);
}

}  // namespace

Statistics statistics_of(const std::vector<double>& values) {
  Statistics s;
  std::vector<double> v;
  for (double x : values) {
    if (std::isfinite(x)) v.push_back(x);
  }
  s.n = v.size();
  if (v.empty()) {
    s.mean = s.sd = s.min = s.max = NAN;
    return s;
  }
  double sum = 0;
  for (double x : v) sum += x;
  s.mean = sum / static_cast<double>(v.size());
  double ss = 0;
  for (double x : v) ss += (x - s.mean) * (x - s.mean);
  s.sd = v.size() > 1 ? std::sqrt(ss / static_cast<double>(v.size() - 1)) : NAN;
  s.min = *std::min_element(v.begin(), v.end());
  s.max = *std::max_element(v.begin(), v.end());
  return s;
}

CurveBand curve_band(const std::vector<XYCurve>& curves, std::size_t points) {
  CurveBand band;
  if (curves.empty() || points < 2) return band;
  std::vector<XYCurve> sorted;
  double lo = -INFINITY, hi = INFINITY;
  for (const XYCurve& c : curves) {
    std::vector<std::pair<double, double>> p;
    for (std::size_t i = 0; i < std::min(c.x.size(), c.y.size()); ++i) {
      if (std::isfinite(c.x[i]) && std::isfinite(c.y[i])) p.emplace_back(c.x[i], c.y[i]);
    }
    if (p.size() < 2) return band;
    std::stable_sort(p.begin(), p.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    XYCurve s;
    for (const auto& [x, y] : p) {
      s.x.push_back(x);
      s.y.push_back(y);
    }
    lo = std::max(lo, s.x.front());
    hi = std::min(hi, s.x.back());
    sorted.push_back(std::move(s));
  }
  if (!(hi > lo)) return band;
  band.members = sorted.size();
  std::vector<double> at(sorted.size());
  for (std::size_t k = 0; k < points; ++k) {
    const double x = lo + (hi - lo) * static_cast<double>(k) / static_cast<double>(points - 1);
    for (std::size_t m = 0; m < sorted.size(); ++m) at[m] = interpolate(sorted[m], x);
    const Statistics s = statistics_of(at);
    band.x.push_back(x);
    band.mean.push_back(s.mean);
    band.sd.push_back(s.sd);
    band.min.push_back(s.min);
    band.max.push_back(s.max);
  }
  return band;
}

std::optional<XYCurve> read_xy_columns(const fs::path& csv, const std::string& x,
                                       const std::string& y) {
  std::ifstream in(csv);
  if (!in) return std::nullopt;
  std::string line;
  int cx = -1, cy = -1;
  XYCurve c;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    const std::vector<std::string> cells = split_csv_line(line);
    if (cx < 0) {
      for (std::size_t i = 0; i < cells.size(); ++i) {
        const std::string name = cells[i].substr(0, cells[i].find(" ["));
        if (name == x) cx = static_cast<int>(i);
        if (name == y) cy = static_cast<int>(i);
      }
      if (cx < 0 || cy < 0) return std::nullopt;
      continue;
    }
    if (static_cast<int>(cells.size()) <= std::max(cx, cy)) continue;
    c.x.push_back(std::strtod(cells[static_cast<std::size_t>(cx)].c_str(), nullptr));
    c.y.push_back(std::strtod(cells[static_cast<std::size_t>(cy)].c_str(), nullptr));
  }
  if (cx < 0) return std::nullopt;
  return c;
}

const std::vector<EnsembleCurve>& ensemble_curves() {
  static const std::vector<EnsembleCurve> curves = {
      {"compression", "compression.csv", "axial_strain", "axial_stress",
       "unconfined compression", "axial strain [%]", "axial stress [kPa]", 100, 1e-3, true},
      {"triaxial", "triaxial.csv", "axial_strain", "deviator_stress", "triaxial deviator",
       "axial strain [%]", "deviator stress [kPa]", 100, 1e-3, true},
      {"triaxial_volumetric", "triaxial.csv", "axial_strain", "volumetric_strain",
       "volumetric strain", "axial strain [%]", "volumetric strain [%] (compression > 0)", 100,
       100, false},
      {"heap", "heap_profile.csv", "radius", "height", "heap profile", "radius [mm]",
       "height [mm]", 1e3, 1e3, false},
      {"slump", "slump_profile.csv", "radius", "height", "slump profile",
       "x along the box [mm]", "height [mm]", 1e3, 1e3, false},
  };
  return curves;
}

std::vector<Ensemble> sweep_seed_ensembles(const fs::path& sweep_dir) {
  std::vector<Ensemble> out;
  const auto sweep = read_json_file(sweep_dir / "sweep.json");
  if (!sweep) return out;
  std::vector<std::string> keys;
  bool has_seed = false;
  for (const json& p : sweep->value("parameters", json::array())) {
    const std::string key = p.value("key", "");
    if (key == "simulation.seed") {
      has_seed = true;
    } else {
      keys.push_back(key);
    }
  }
  if (!has_seed) return out;
  std::map<std::string, std::size_t> index;  // the other keys' values -> ensemble
  for (const json& c : sweep->value("cases", json::array())) {
    if (c.value("status", "") != "completed") continue;
    const json values = c.value("values", json::object());
    std::string label;
    for (const std::string& k : keys) {
      label += fmt::format("{}{} = {}", label.empty() ? "" : ", ", k,
                           values.contains(k) ? values[k].dump() : std::string("?"));
    }
    if (label.empty()) label = "all cases";
    if (!index.count(label)) {
      index[label] = out.size();
      out.push_back({label, {}, {}});
    }
    Ensemble& e = out[index[label]];
    e.runs.push_back(sweep_dir / c.value("folder", c.value("case", "")));
    const json seed = values.value("simulation.seed", json());
    e.seeds.push_back(seed.is_number_integer() ? seed.get<std::int64_t>() : -1);
  }
  std::erase_if(out, [](const Ensemble& e) { return e.runs.size() < 2; });
  return out;
}

std::vector<Ensemble> calibration_seed_ensembles(const fs::path& calibration_dir) {
  std::vector<Ensemble> out;
  std::error_code ec;
  std::vector<fs::path> experiments;
  for (const auto& entry : fs::directory_iterator(calibration_dir / "best", ec)) {
    if (entry.is_directory()) experiments.push_back(entry.path());
  }
  std::sort(experiments.begin(), experiments.end());
  for (const fs::path& experiment : experiments) {
    Ensemble e{experiment.filename().string(), {}, {}};
    std::vector<fs::path> runs;
    for (const auto& entry : fs::directory_iterator(experiment, ec)) {
      const std::string name = entry.path().filename().string();
      if (entry.is_directory() && name.rfind("seed_", 0) == 0 && completed(entry.path())) {
        runs.push_back(entry.path());
      }
    }
    std::sort(runs.begin(), runs.end());
    for (const fs::path& r : runs) {
      e.runs.push_back(r);
      e.seeds.push_back(seed_of(r));
    }
    if (e.runs.size() >= 2) out.push_back(std::move(e));
  }
  return out;
}

std::vector<Ensemble> result_seed_ensembles(const std::vector<fs::path>& folders) {
  std::vector<Ensemble> out;
  std::map<std::string, std::size_t> index;
  for (const fs::path& f : folders) {
    const auto s = read_json_file(f / "summary.json");
    if (!s || s->value("status", "") != "completed") continue;
    const std::string hash = s->value("scenario_without_seed_hash", "");
    if (hash.empty()) continue;
    if (!index.count(hash)) {
      index[hash] = out.size();
      out.push_back({s->value("name", f.filename().string()), {}, {}});
    }
    Ensemble& e = out[index[hash]];
    const std::int64_t seed = seed_of(f);
    // The same run given twice (or two runs at one seed) is not a second sample.
    if (std::find(e.seeds.begin(), e.seeds.end(), seed) != e.seeds.end()) continue;
    e.runs.push_back(f);
    e.seeds.push_back(seed);
  }
  std::erase_if(out, [](const Ensemble& e) { return e.runs.size() < 2; });
  return out;
}

std::optional<double> result_cementation_level(const fs::path& result_dir) {
  const auto s = read_json_file(result_dir / "summary.json");
  if (!s || !s->contains("cementation") || !(*s)["cementation"].is_object()) return std::nullopt;
  const json& level = (*s)["cementation"].value("level", json());
  if (!level.is_number()) return std::nullopt;
  return level.get<double>();
}

std::optional<double> result_confining_pressure(const fs::path& result_dir) {
  const auto s = read_json_file(result_dir / "summary.json");
  if (!s || !s->contains("triaxial") || !(*s)["triaxial"].is_object()) return std::nullopt;
  const json& p = (*s)["triaxial"].value("confining_pressure", json());
  if (!p.is_number()) return std::nullopt;
  return p.get<double>();
}

bool experiment_row_matches(double row_level, double row_confining, std::optional<double> level,
                            std::optional<double> confining) {
  if (level && std::isfinite(row_level) && std::abs(row_level - *level) > 0.5) return false;
  if (confining && std::isfinite(row_confining) &&
      std::abs(row_confining - *confining) > 0.01 * std::max(std::abs(*confining), 1.0)) {
    return false;
  }
  return true;
}

std::optional<double> curve_file_level(const fs::path& file) {
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line)) {
    const std::size_t first = line.find_first_not_of(" \t");
    if (first == std::string::npos) continue;
    if (line[first] != '#') break;  // only the comment lines before the data
    const std::size_t at = line.find("cementation_percent");
    if (at == std::string::npos) continue;
    const std::size_t sep = line.find_first_of(":=", at);
    if (sep == std::string::npos) continue;
    char* end = nullptr;
    const double v = std::strtod(line.c_str() + sep + 1, &end);
    if (end != line.c_str() + sep + 1 && std::isfinite(v)) return v;
  }
  return std::nullopt;
}

}  // namespace micpdem
