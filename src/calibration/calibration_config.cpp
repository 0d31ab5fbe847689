#include "calibration/calibration_config.hpp"

#include <fmt/format.h>
#include <stdlib.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "calibration/evaluation_scenario.hpp"
#include "core/atomic_file.hpp"
#include "core/csv.hpp"
#include "core/error.hpp"
#include "core/temporary_folder.hpp"
#include "io/scenario.hpp"
#include "io/sweep.hpp"
#include "io/toml_reader.hpp"

namespace micpdem {

namespace {

bool valid_name(const std::string& name) {
  if (name.empty()) return false;
  for (char c : name) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.')) {
      return false;
    }
  }
  return true;
}

// Rows of numbers of an experimental curve: '#' comments and a header row skipped.
void read_curve_data(Target& t, const std::string& written, const std::string& file,
                     const std::string& where) {
  std::ifstream in(t.data);
  if (!in) {
    throw InputError(
        fmt::format("{}: {} key 'data' = \"{}\": file not found (a CSV of the "
                    "measured curve, relative to the calibration file)",
                    file, where, written));
  }
  std::string line;
  std::vector<std::pair<double, double>> rows;
  const int needed = std::max(t.data_x_column, t.data_y_column);
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    const std::vector<std::string> cells = split_csv_line(line);
    if (static_cast<int>(cells.size()) < needed) continue;
    char* end = nullptr;
    const std::string& xs = cells[static_cast<std::size_t>(t.data_x_column - 1)];
    const std::string& ys = cells[static_cast<std::size_t>(t.data_y_column - 1)];
    const double x = std::strtod(xs.c_str(), &end);
    if (end == xs.c_str() || *end != '\0') continue;  // a header row
    const double y = std::strtod(ys.c_str(), &end);
    if (end == ys.c_str() || *end != '\0') continue;
    rows.emplace_back(x * t.data_x_scale, y * t.data_y_scale);
  }
  if (rows.size() < 2) {
    throw InputError(fmt::format(
        "{}: {} key 'data' = \"{}\": {} numeric row(s) in columns {} and {}: a curve needs at "
        "least 2",
        file, where, written, rows.size(), t.data_x_column, t.data_y_column));
  }
  std::stable_sort(rows.begin(), rows.end());
  for (const auto& [x, y] : rows) {
    t.data_x.push_back(x);
    t.data_y.push_back(y);
  }
}

// Loads the scenario of one experiment at `values`; the error without the temporary file name.
std::string scenario_error(const CalibrationPlan& plan, std::size_t e,
                           const std::vector<double>& values, const TemporaryFolder& folder) {
  const std::filesystem::path case_folder = folder.path() / plan.experiments[e].name;
  toml::table t;
  try {
    t = evaluation_scenario(plan, e, values,
                            plan.settings.seeds.empty()
                                ? std::nullopt
                                : std::optional<std::int64_t>(plan.settings.seeds.front()),
                            case_folder, RunOutputs::kLean);
  } catch (const std::exception& ex) {
    return ex.what();
  }
  const std::filesystem::path file = case_folder / "scenario.toml";
  write_file_atomically(file, evaluation_scenario_text(t, ""));
  return scenario_load_error(file);
}

}  // namespace

double parameter_value(const FreeParameter& p, double u) {
  if (p.scale == ParameterScale::kLog) {
    return std::exp(std::log(p.lower) + u * (std::log(p.upper) - std::log(p.lower)));
  }
  return p.lower + u * (p.upper - p.lower);
}

double parameter_unit(const FreeParameter& p, double value) {
  if (p.scale == ParameterScale::kLog) {
    return (std::log(value) - std::log(p.lower)) / (std::log(p.upper) - std::log(p.lower));
  }
  return (value - p.lower) / (p.upper - p.lower);
}

std::size_t experiment_index(const CalibrationPlan& plan, const std::string& name) {
  for (std::size_t i = 0; i < plan.experiments.size(); ++i) {
    if (plan.experiments[i].name == name) return i;
  }
  return plan.experiments.size();
}

namespace {

bool every_parameter_has_a_start(const CalibrationPlan& plan) {
  return std::all_of(plan.parameters.begin(), plan.parameters.end(),
                     [](const FreeParameter& p) { return p.start.has_value(); });
}

// [calibration]: the name, the seeds, the design and the optimiser's settings.
void read_settings(const toml::table& root, const std::string& file, CalibrationSettings& s) {
  if (const toml::node* node = root.get("calibration")) {
    if (!node->is_table()) {
      throw InputError(fmt::format("{}: key 'calibration' = {}: must be a table [calibration]",
                                   file, describe(*node)));
    }
    TableReader r(*node->as_table(), file, "[calibration]");
    s.name = r.string("name", s.name, "must be a non-empty string");
    s.seed_key = r.string("seed_key", s.seed_key,
                          "must be the scenario key path of the seed, e.g. \"simulation.seed\"");
    if (const toml::node* seeds = r.get("seeds")) {
      const toml::array* a = seeds->as_array();
      const std::string valid = "must be an array of distinct integers >= 0, e.g. [1, 2, 3]";
      if (a == nullptr || a->empty()) r.fail("seeds", describe(*seeds), valid);
      std::set<std::int64_t> seen;
      for (const toml::node& e : *a) {
        auto i = e.as_integer();
        if (!i || i->get() < 0 || !seen.insert(i->get()).second) {
          r.fail("seeds", describe(*seeds), valid);
        }
        s.seeds.push_back(i->get());
      }
    }
    s.design_points = static_cast<int>(r.integer(
        "design_points", -1, 0, "must be an integer >= 0 (Latin hypercube points; 0: none)"));
    s.design_seed =
        static_cast<std::uint64_t>(r.integer("design_seed", 1, 0, "must be an integer >= 0"));
    s.local_method =
        r.choice<std::string_view>("local_method", s.local_method,
                                   {{"bobyqa", "bobyqa"}, {"sbplx", "sbplx"}, {"none", "none"}});
    s.max_evaluations = static_cast<int>(
        r.integer("max_evaluations", s.max_evaluations, 1, "must be an integer >= 1"));
    s.max_wall_seconds = r.number(
        "max_wall_seconds", 0.0, [](double v) { return v >= 0; },
        "must be a number of seconds >= 0 (0: no limit)");
    s.parameter_tolerance = r.number(
        "parameter_tolerance", s.parameter_tolerance, [](double v) { return v > 0 && v < 0.5; },
        "must be a step in the [0, 1] parameter space, > 0 and < 0.5");
    s.initial_step = r.number(
        "initial_step", s.initial_step, [](double v) { return v > 0 && v <= 0.5; },
        "must be a step in the [0, 1] parameter space, > 0 and <= 0.5");
    s.sensitivity_step = r.number(
        "sensitivity_step", s.sensitivity_step, [](double v) { return v > 0 && v <= 0.25; },
        "must be a step in the [0, 1] parameter space, > 0 and <= 0.25");
    s.keep_runs = r.boolean("keep_runs", true);
    r.finish();
  }
}

// Every [[experiment]]: a name and its base scenario, parsed, with paths made absolute.
void read_experiments(const toml::table& root, const std::string& file,
                      const std::filesystem::path& folder, CalibrationPlan& plan) {
  for (const toml::table* t : table_array(root, "experiment", file)) {
    const std::string where = fmt::format("[[experiment]] {}", plan.experiments.size());
    TableReader r(*t, file, where);
    Experiment e;
    e.name = r.required_string("name", "a name (letters, digits, _ - .), e.g. \"ucs20\"");
    if (!valid_name(e.name)) {
      r.fail("name", "\"" + e.name + "\"", "must be letters, digits, '_', '-' or '.'");
    }
    if (experiment_index(plan, e.name) < plan.experiments.size()) {
      r.fail("name", "\"" + e.name + "\"", "is given twice: name each experiment once");
    }
    const std::string scenario =
        r.required_string("scenario", "the base scenario file (.toml) of this experiment");
    e.scenario = (folder / scenario).lexically_normal();
    r.finish();
    if (!std::filesystem::is_regular_file(e.scenario)) {
      r.fail("scenario", "\"" + scenario + "\"",
             "file not found (a scenario file, relative to the calibration file)");
    }
    try {
      e.base = toml::parse_file(e.scenario.string());
    } catch (const toml::parse_error& ex) {
      r.fail("scenario", "\"" + scenario + "\"",
             fmt::format("not valid TOML at line {}: {}", ex.source().begin.line,
                         std::string(ex.description())));
    }
    if (e.base.contains("sweep")) {
      // A sweep over the seed alone (a stage's three-seed run) is replaced by the calibration's
      // seeds; any other swept key would be varied behind the optimiser's back.
      const toml::table* sweep = e.base["sweep"].as_table();
      const bool seeds_only = sweep != nullptr && sweep->size() == 1 &&
                              sweep->contains("simulation.seed") && !plan.settings.seeds.empty();
      if (!seeds_only) {
        r.fail("scenario", "\"" + scenario + "\"",
               "has a [sweep] table: give a plain scenario (the calibration varies it; a sweep "
               "over \"simulation.seed\" alone is allowed when [calibration] seeds is given)");
      }
      e.base.erase("sweep");
    }
    make_scenario_paths_absolute(e.base, e.scenario.parent_path());
    plan.experiments.push_back(std::move(e));
  }
  if (plan.experiments.empty()) {
    throw InputError(fmt::format(
        "{}: no [[experiment]]: add one with name and scenario (the base scenario it runs)", file));
  }
}

// Every [[parameter]]: the keys or table columns it sets, its bounds, scale and start; then the
// design's size, which depends on whether every parameter has a start.
void read_parameters(const toml::table& root, const std::string& file, CalibrationPlan& plan) {
  CalibrationSettings& s = plan.settings;
  std::set<std::string> names;
  for (const toml::table* t : table_array(root, "parameter", file)) {
    const std::string where = fmt::format("[[parameter]] {}", plan.parameters.size());
    TableReader r(*t, file, where);
    FreeParameter p;
    p.name = r.required_string("name", "a name (letters, digits, _ - .), e.g. \"cohesion\"");
    if (!valid_name(p.name)) {
      r.fail("name", "\"" + p.name + "\"", "must be letters, digits, '_', '-' or '.'");
    }
    if (!names.insert(p.name).second) {
      r.fail("name", "\"" + p.name + "\"", "is given twice: name each parameter once");
    }
    p.keys = r.strings("keys",
                       "must be a scenario key path or an array of them, e.g. "
                       "[\"bonds.normal_cohesion\", \"bonds.shear_cohesion\"]");
    const std::vector<std::string> columns =
        r.strings("table_columns",
                  "must be a column name of the level table or an array of them, e.g. "
                  "[\"normal_cohesion_pa\", \"shear_cohesion_pa\"]");
    const std::string table_key =
        r.string("table_key", "bonds.table", "must be the scenario key path naming the table");
    if (p.keys.empty() == columns.empty()) {
      throw InputError(fmt::format(
          "{}: {} must have either 'keys' (the value is set at these key paths) or "
          "'table_columns' (the value multiplies these columns of the table at 'table_key'), "
          "not {}",
          file, where, p.keys.empty() ? "neither" : "both"));
    }
    if (!columns.empty()) p.table = TableMultiplier{table_key, columns};
    p.experiments = r.strings("experiments", "must be an experiment name or an array of them");
    for (const std::string& e : p.experiments) {
      if (experiment_index(plan, e) == plan.experiments.size()) {
        r.fail_node("experiments", fmt::format("names no [[experiment]] ('{}')", e));
      }
    }
    p.scale = r.choice("scale", ParameterScale::kLinear,
                       {{"linear", ParameterScale::kLinear}, {"log", ParameterScale::kLog}});
    p.lower = r.required_number("lower", any_value, "the lower bound (a number)");
    p.upper = r.required_number("upper", any_value, "the upper bound (a number)");
    if (!(p.upper > p.lower)) {
      r.fail_node("upper", fmt::format("must be above lower = {}", p.lower));
    }
    if (p.scale == ParameterScale::kLog && p.lower <= 0) {
      r.fail_node("lower", "must be > 0 with scale = \"log\"");
    }
    if (p.table && p.lower <= 0) r.fail_node("lower", "must be > 0 for a table multiplier");
    if (r.has("start")) {
      p.start = r.number(
          "start", 0.0, [&](double v) { return v >= p.lower && v <= p.upper; },
          fmt::format("must be within the bounds [{}, {}]", p.lower, p.upper));
    }
    r.finish();
    plan.parameters.push_back(std::move(p));
  }
  if (plan.parameters.empty()) {
    throw InputError(fmt::format(
        "{}: no [[parameter]]: add one with name, keys (or table_columns), lower, upper", file));
  }
  const bool all_start = std::all_of(plan.parameters.begin(), plan.parameters.end(),
                                     [](const FreeParameter& p) { return p.start.has_value(); });
  const bool any_start = std::any_of(plan.parameters.begin(), plan.parameters.end(),
                                     [](const FreeParameter& p) { return p.start.has_value(); });
  if (any_start && !all_start) {
    for (const FreeParameter& p : plan.parameters) {
      if (!p.start) {
        throw InputError(fmt::format(
            "{}: [[parameter]] '{}' has no 'start' while others have one: give every parameter "
            "a start, or none",
            file, p.name));
      }
    }
  }
  if (s.design_points < 0) {
    // Default design: 2 (n + 1) points, or none when a start is given.
    s.design_points = all_start ? 0 : 2 * (static_cast<int>(plan.parameters.size()) + 1);
  }
  if (!all_start && s.design_points == 0) {
    throw InputError(fmt::format(
        "{}: [calibration] key 'design_points' = 0: without a 'start' for every parameter the "
        "design must have at least 1 point",
        file));
  }
}

// Every [[target]]: a summary feature, a curve point or a measured curve, with its tolerance.
void read_targets(const toml::table& root, const std::string& file,
                  const std::filesystem::path& folder, CalibrationPlan& plan) {
  std::set<std::string> names;
  for (const toml::table* t : table_array(root, "target", file)) {
    const std::string where = fmt::format("[[target]] {}", plan.targets.size());
    TableReader r(*t, file, where);
    Target g;
    g.experiment = r.string(
        "experiment", plan.experiments.size() == 1 ? plan.experiments.front().name : std::string(),
        "must name an [[experiment]]");
    if (g.experiment.empty()) {
      r.fail_missing("experiment", "the [[experiment]] whose results it reads");
    }
    if (experiment_index(plan, g.experiment) == plan.experiments.size()) {
      r.fail("experiment", "\"" + g.experiment + "\"", "names no [[experiment]]");
    }
    const bool has_feature = r.has("feature"), has_at = r.has("at"), has_data = r.has("data");
    if (has_feature + has_at + has_data != 1) {
      throw InputError(fmt::format(
          "{}: {} must have exactly one of 'feature' (a summary.json number), 'at' (a result "
          "CSV's y at one x) or 'data' (a measured curve)",
          file, where));
    }
    if (has_feature) {
      g.kind = TargetKind::kSummary;
      g.feature = r.string("feature", "",
                           "must be a dotted summary.json path, e.g. "
                           "\"compression.peak_stress\"");
    } else {
      g.kind = has_at ? TargetKind::kCurvePoint : TargetKind::kCurve;
      g.csv = r.required_string("csv", "the result CSV, e.g. \"triaxial.csv\"");
      g.x_column = r.required_string("x", "the CSV column of x, e.g. \"axial_strain\"");
      g.y_column = r.required_string("y", "the CSV column of y, e.g. \"volumetric_strain\"");
    }
    const std::string default_name =
        g.experiment + "." +
        (has_feature ? g.feature : (has_at ? fmt::format("{}@{}", g.y_column, 0) : g.y_column));
    if (has_at) g.at = r.number("at", 0.0, any_value, "the x at which y is taken (a number)");
    if (!has_data) {
      g.value = r.required_number("value", any_value, "the measured value (a number, SI)");
    }
    g.tolerance = r.required_number(
        "tolerance", positive,
        "the experimental scatter (> 0, in the unit of the value): misfit = (model - "
        "measured) / tolerance");
    g.weight = r.number(
        "weight", 1.0, [](double v) { return v >= 0; }, "must be a number >= 0");
    if (has_data) {
      const std::string written = r.string("data", "", "the measured curve's CSV");
      g.data = (folder / written).lexically_normal();
      g.data_x_column = static_cast<int>(r.integer("data_x_column", 1, 1, "a 1-based column"));
      g.data_y_column = static_cast<int>(r.integer("data_y_column", 2, 1, "a 1-based column"));
      g.data_x_scale = r.number(
          "data_x_scale", 1.0, [](double v) { return v != 0; },
          "must be a non-zero factor into the result CSV's x unit");
      g.data_y_scale = r.number(
          "data_y_scale", 1.0, [](double v) { return v != 0; },
          "must be a non-zero factor into the result CSV's y unit");
      g.points = static_cast<int>(r.integer("points", 40, 2, "must be an integer >= 2"));
      read_curve_data(g, written, file, where);
      const toml::node* range = r.get("range");
      if (range) {
        const toml::array* a = range->as_array();
        const std::string valid = "must be [x_min, x_max] with x_min < x_max";
        if (!a || a->size() != 2) r.fail("range", describe(*range), valid);
        const auto num = [&](const toml::node& n) {
          if (auto f = n.as_floating_point()) return f->get();
          if (auto i = n.as_integer()) return static_cast<double>(i->get());
          r.fail("range", describe(*range), valid);
        };
        g.range_lower = num(*a->get(0));
        g.range_upper = num(*a->get(1));
        if (!(g.range_lower < g.range_upper)) r.fail("range", describe(*range), valid);
      } else {
        g.range_lower = g.data_x.front();
        g.range_upper = g.data_x.back();
        if (!(g.range_lower < g.range_upper)) {
          throw InputError(
              fmt::format("{}: {} key 'data': the measured x values are all {}: "
                          "a curve needs a range of x",
                          file, where, g.range_lower));
        }
      }
    }
    g.name = r.string("name", default_name, "must be a non-empty name");
    if (has_at && !r.has("name")) g.name = fmt::format("{}.{}@{}", g.experiment, g.y_column, g.at);
    if (!valid_name(g.name) && g.name.find_first_of(", \"") != std::string::npos) {
      r.fail("name", "\"" + g.name + "\"", "must not hold commas, blanks or quotes");
    }
    if (!names.insert(g.name).second) {
      r.fail("name", "\"" + g.name + "\"", "is given twice: name each target once");
    }
    r.finish();
    plan.targets.push_back(std::move(g));
  }
  if (plan.targets.empty()) {
    throw InputError(fmt::format(
        "{}: no [[target]]: add one with feature (or at, or data), value and tolerance", file));
  }
}

// Every experiment's scenario must load with the parameters at both bounds (and at the start).
void check_corners(const CalibrationPlan& plan, const std::string& file) {
  const bool all_start = every_parameter_has_a_start(plan);
  TemporaryFolder temporary("micpdem-calibration");
  std::vector<std::vector<double>> corners(2);
  for (const FreeParameter& p : plan.parameters) {
    corners[0].push_back(p.lower);
    corners[1].push_back(p.upper);
  }
  if (all_start) {
    corners.emplace_back();
    for (const FreeParameter& p : plan.parameters) corners.back().push_back(*p.start);
  }
  const char* corner_names[] = {"lower bounds", "upper bounds", "start"};
  for (std::size_t e = 0; e < plan.experiments.size(); ++e) {
    for (std::size_t c = 0; c < corners.size(); ++c) {
      const std::string error = scenario_error(plan, e, corners[c], temporary);
      if (!error.empty()) {
        throw InputError(fmt::format(
            "{}: [[experiment]] '{}' (scenario {}) with the parameters at their {}: the scenario "
            "is then invalid: {}",
            file, plan.experiments[e].name, plan.experiments[e].scenario.filename().string(),
            corner_names[c], error));
      }
    }
  }
}

}  // namespace

CalibrationPlan load_calibration(const std::filesystem::path& path) {
  const std::string file = path.string();
  if (!std::filesystem::is_regular_file(path)) {
    throw InputError(fmt::format(
        "{}: calibration file not found (give the path to a .toml file with [calibration], "
        "[[experiment]], [[parameter]] and [[target]], see docs/calibration.md)",
        file));
  }
  const toml::table root = parse_toml_file(path);
  const std::filesystem::path folder = std::filesystem::absolute(path).parent_path();
  CalibrationPlan plan;
  plan.file = path;
  for (const auto& [key, node] : root) {
    const std::string k(key.str());
    if (k != "calibration" && k != "experiment" && k != "parameter" && k != "target") {
      throw InputError(fmt::format(
          "{}: unknown table or key '{}' = {}: valid are [calibration], [[experiment]], "
          "[[parameter]], [[target]]",
          file, k, describe(node)));
    }
  }

  plan.settings.name = path.stem().string();
  read_settings(root, file, plan.settings);
  read_experiments(root, file, folder, plan);
  read_parameters(root, file, plan);
  read_targets(root, file, folder, plan);
  check_corners(plan, file);
  return plan;
}

}  // namespace micpdem
