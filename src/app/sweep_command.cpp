#include "app/sweep_command.hpp"

#include <fmt/format.h>

#include <chrono>
#include <deque>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <cmath>
#include <map>
#include <optional>
#include <set>

#include "core/atomic_file.hpp"
#include "app/child_runs.hpp"
#include "core/error.hpp"
#include "core/process.hpp"
#include "core/stop_signals.hpp"
#include "io/sweep.hpp"
#include "lab/plots.hpp"
#include "micpdem/version.hpp"

namespace micpdem {

namespace {

using json = nlohmann::json;

// Summary sections whose numbers are a case's headline results, in column order.
const std::vector<std::string> kHeadlineSections = {"heap", "compression", "triaxial", "slump"};
// The headline drawn in the sweep plot: the first of these that the cases have, else the first.
const std::vector<std::string> kPlottedHeadlines = {
    "heap.theta_deg", "slump.theta_deg", "compression.peak_stress", "triaxial.peak_deviator"};

struct CaseResult {
  std::string name;  // case_000
  std::filesystem::path folder;
  int exit_code = -1;
  double seconds = 0;  // wall time of the child process
  json summary;        // null when the case wrote none
  bool interrupted = false;  // not run, or stopped, by SIGINT / SIGTERM
  bool kept = false;         // --resume: completed in an earlier run of this sweep, not rerun
  bool completed() const {
    return exit_code == 0 && summary.is_object() && summary.value("status", "") == "completed";
  }
};

json to_json(const toml::node& v) {
  if (auto* s = v.as_string()) return s->get();
  if (auto* i = v.as_integer()) return i->get();
  if (auto* f = v.as_floating_point()) return f->get();
  if (auto* b = v.as_boolean()) return b->get();
  if (auto* a = v.as_array()) {
    json out = json::array();
    for (const toml::node& e : *a) out.push_back(to_json(e));
    return out;
  }
  return toml_value_text(v);
}

std::string cell(const json& v) {
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  if (v.is_number_integer()) return fmt::format("{}", v.get<std::int64_t>());
  if (v.is_number_unsigned()) return fmt::format("{}", v.get<std::uint64_t>());
  if (v.is_number()) return fmt::format("{}", v.get<double>());
  return "";
}

// The headline numbers of one case: every number (and yes/no) of the headline sections, as
// "section.key", plus steps and wall_seconds.
std::vector<std::pair<std::string, json>> headlines(const json& summary) {
  std::vector<std::pair<std::string, json>> out;
  if (!summary.is_object()) return out;
  for (const std::string& section : kHeadlineSections) {
    if (!summary.contains(section) || !summary[section].is_object()) continue;
    for (const auto& [key, value] : summary[section].items()) {
      if (value.is_number() || value.is_boolean()) out.emplace_back(section + "." + key, value);
    }
  }
  return out;
}

bool all_numbers(const toml::array& values) {
  for (const toml::node& v : values) {
    if (!v.is_integer() && !v.is_floating_point()) return false;
  }
  return true;
}

PlotScript sweep_plot(const SweepPlan& plan, const std::vector<std::string>& headline_columns,
                      std::size_t first_headline_column) {
  // Columns of sweep.csv: case, the swept keys, status, exit_code, steps, wall_seconds, headlines.
  std::string y_name;
  for (const std::string& preferred : kPlottedHeadlines) {
    if (std::find(headline_columns.begin(), headline_columns.end(), preferred) !=
        headline_columns.end()) {
      y_name = preferred;
      break;
    }
  }
  if (y_name.empty()) y_name = headline_columns.front();
  const std::size_t y =
      first_headline_column +
      static_cast<std::size_t>(std::find(headline_columns.begin(), headline_columns.end(), y_name) -
                               headline_columns.begin());
  const SweepParameter& first = plan.parameters.front();
  const bool numeric_x = all_numbers(first.values);
  PlotScript p;
  p.stem = "sweep";
  p.description = fmt::format("Sweep: {} vs {}", y_name, first.path);
  p.setup =
      fmt::format("c_x = 2  # column \"{}\"\nc_y = {}  # column \"{}\"\n", first.path, y, y_name);
  // A non-numeric first key (strings, arrays) is drawn at the position of its value in the list.
  std::string x_using = "column(c_x)", xtics;
  if (!numeric_x) {
    x_using.clear();
    for (std::size_t i = 0; i < first.values.size(); ++i) {
      const std::string v = gnuplot_string(csv_value_text(*first.values.get(i)));
      x_using += fmt::format("strcol(c_x) eq {} ? {} : ", v, i);
      xtics += fmt::format("{}{} {}", i ? ", " : "", v, i);
    }
    x_using += "NaN";
    xtics = "set xtics (" + xtics + ")\n";
  }
  // One line per value of the second key. With two keys the cases of one such value are every
  // n2-th row of sweep.csv (the second key varies fastest), so `every` picks them (gnuplot counts
  // the header as line 0) and the line joins them; with more keys the other keys vary along such a
  // line too, so points only.
  const std::string style =
      plan.parameters.size() <= 2 ? "with linespoints pt 7 lw 2" : "with points pt 7";
  p.body = fmt::format("set title {}\n",
                       gnuplot_string(plan.file.filename().string() +
                                      (plan.parameters.size() <= 2
                                           ? ": one point per completed case"
                                           : ": one point per completed case, all values of the "
                                             "keys after the second"))) +
           fmt::format("set xlabel {}\nset ylabel {}\n", gnuplot_string(first.path),
                       gnuplot_string(y_name + " (SI units, as in summary.json)")) +
           xtics +
           "set grid\nset key top left\nset offsets graph 0.05, graph 0.05, graph 0.05, graph "
           "0.05\nplot ";
  if (plan.parameters.size() == 1) {
    p.body += fmt::format("'sweep.csv' using ({}):(column(c_y)) {} title {}\n", x_using, style,
                          gnuplot_string(y_name));
  } else {
    const SweepParameter& second = plan.parameters[1];
    for (std::size_t i = 0; i < second.values.size(); ++i) {
      const std::string value = csv_value_text(*second.values.get(i));
      const std::string rows =
          plan.parameters.size() == 2
              ? fmt::format("every {}::{} using ({})", second.values.size(), i + 1, x_using)
              : fmt::format("using (strcol(3) eq {} ? ({}) : NaN)", gnuplot_string(value), x_using);
      p.body += fmt::format("{}'sweep.csv' {}:(column(c_y)) {} title {}", i ? ", \\\n     " : "",
                            rows, style, gnuplot_string(second.path + " = " + value));
    }
    p.body += "\n";
  }
  return p;
}

// With the seed and one numeric key swept: the plotted headline's mean over the seeds with error
// bars of one sample standard deviation (sweep_seeds.csv) against that key, every case a point
// (sweep.csv), so the trend is read against the scatter.
std::optional<PlotScript> seed_mean_plot(const SweepPlan& plan,
                                         const std::vector<std::string>& headline_columns,
                                         std::size_t first_headline_column, std::size_t seed_key) {
  if (plan.parameters.size() != 2) return std::nullopt;
  const std::size_t other = 1 - seed_key;
  if (!all_numbers(plan.parameters[other].values)) return std::nullopt;
  std::string y_name;
  for (const std::string& preferred : kPlottedHeadlines) {
    if (std::find(headline_columns.begin(), headline_columns.end(), preferred) !=
        headline_columns.end()) {
      y_name = preferred;
      break;
    }
  }
  if (y_name.empty()) y_name = headline_columns.front();
  const std::size_t index = static_cast<std::size_t>(
      std::find(headline_columns.begin(), headline_columns.end(), y_name) -
      headline_columns.begin());
  // sweep_seeds.csv: the other key, seeds_completed, then NAME_mean, NAME_sd per headline.
  const std::size_t mean = 3 + 2 * index, sd = mean + 1;
  const std::size_t case_x = 2 + other, case_y = first_headline_column + index;
  const std::string key = plan.parameters[other].path;
  PlotScript p;
  p.stem = "sweep_seeds";
  p.description = fmt::format("Sweep: {} over the seeds vs {}", y_name, key);
  p.setup = fmt::format(
      "c_x = 1  # sweep_seeds.csv column \"{0}\"\nc_mean = {1}  # \"{2}_mean\"\nc_sd = {3}  # "
      "\"{2}_sd\"\nc_case_x = {4}  # sweep.csv column \"{0}\"\nc_case_y = {5}  # \"{2}\"\n",
      key, mean, y_name, sd, case_x, case_y);
  p.body = fmt::format("set title {}\nset xlabel {}\nset ylabel {}\n",
                       gnuplot_string(plan.file.filename().string() +
                                      ": mean +- sd over the seeds, every case a point"),
                       gnuplot_string(key),
                       gnuplot_string(y_name + " (SI units, as in summary.json)")) +
           "set grid\nset key top left\nset offsets graph 0.05, graph 0.05, graph 0.05, graph "
           "0.05\n"
           "plot 'sweep.csv' using (column(c_case_x)):(column(c_case_y)) with points pt 6 "
           "lc rgb 'gray50' title 'each case', \\\n"
           "     'sweep_seeds.csv' using (column(c_x)):(column(c_mean)):(column(c_sd)) with "
           "yerrorlines pt 7 lw 2 title 'mean +- sd over the seeds'\n";
  return p;
}

// With the seed among the swept keys, the cases that differ only in their seed are one ensemble:
// the mean and standard deviation of each headline over its completed cases (sweep_seeds.csv).
std::string seed_statistics_csv(const SweepPlan& plan, const std::vector<CaseResult>& results,
                                const std::vector<std::string>& columns, std::size_t seed_key,
                                json& statistics) {
  std::map<std::vector<std::size_t>, std::vector<std::size_t>> groups;  // other indices -> cases
  std::vector<std::vector<std::size_t>> order;
  for (std::size_t c = 0; c < plan.cases.size(); ++c) {
    std::vector<std::size_t> key = plan.cases[c];
    key.erase(key.begin() + static_cast<std::ptrdiff_t>(seed_key));
    if (!groups.count(key)) order.push_back(key);
    groups[key].push_back(c);
  }
  std::string csv;
  for (std::size_t k = 0; k < plan.parameters.size(); ++k) {
    if (k != seed_key) csv += plan.parameters[k].path + ",";
  }
  csv += "seeds_completed";
  for (const std::string& name : columns) csv += "," + name + "_mean," + name + "_sd";
  csv += "\n";
  statistics = json::array();
  for (const auto& key : order) {
    json values = json::object();
    std::size_t j = 0;
    for (std::size_t k = 0; k < plan.parameters.size(); ++k) {
      if (k == seed_key) continue;
      const toml::node& v = *plan.parameters[k].values.get(key[j++]);
      csv += csv_value_text(v) + ",";
      values[plan.parameters[k].path] = to_json(v);
    }
    std::size_t completed = 0;
    for (std::size_t c : groups[key]) completed += results[c].completed();
    csv += std::to_string(completed);
    json mean = json::object(), sd = json::object();
    for (const std::string& name : columns) {
      std::vector<double> x;
      for (std::size_t c : groups[key]) {
        if (!results[c].completed()) continue;
        for (const auto& [n, v] : headlines(results[c].summary)) {
          if (n == name && v.is_number()) x.push_back(v.get<double>());
        }
      }
      double m = 0, ss = 0;
      for (double v : x) m += v / static_cast<double>(x.size());
      for (double v : x) ss += (v - m) * (v - m);
      const bool has_sd = x.size() > 1;
      const double deviation = has_sd ? std::sqrt(ss / static_cast<double>(x.size() - 1)) : 0.0;
      csv += x.empty() ? ",," : fmt::format(",{},{}", m, has_sd ? fmt::format("{}", deviation) : "");
      if (!x.empty()) {
        mean[name] = m;
        sd[name] = has_sd ? json(deviation) : json();
      }
    }
    csv += "\n";
    statistics.push_back({{"values", values}, {"seeds_completed", completed}, {"mean", mean},
                          {"standard_deviation", sd}});
  }
  return csv;
}


// --resume: the case folder holds the results of a completed run of exactly this case scenario
// by this micpdem build; they are read as if the case had just run.
bool keep_earlier_case(CaseResult& result, const std::string& scenario_text) {
  std::ifstream scenario(result.folder / "scenario.toml", std::ios::binary);
  if (!scenario) return false;
  const std::string written((std::istreambuf_iterator<char>(scenario)),
                            std::istreambuf_iterator<char>());
  if (written != scenario_text) return false;
  std::ifstream in(result.folder / "summary.json");
  if (!in) return false;
  json summary;
  try {
    summary = json::parse(in);
  } catch (const json::exception&) {
    return false;
  }
  if (!summary.is_object() || summary.value("status", "") != "completed" ||
      summary.value("version", "") != kVersion ||
      summary.value("git_revision", "") != kGitRevision) {
    return false;
  }
  result.summary = std::move(summary);
  result.exit_code = 0;
  result.seconds = result.summary.value("wall_seconds", 0.0);
  result.kept = true;
  return true;
}

// Runs every case as a child `micpdem run`, `jobs` at once, and fills in `results` (exit code,
// seconds, summary.json); SIGINT / SIGTERM: forwarded to the running cases, nothing more is
// started, the cases stopped or not run are marked "interrupted".
void run_cases(const SweepPlan& plan, const SweepOptions& options,
               const std::filesystem::path& self, std::vector<CaseResult>& results) {
  const std::size_t n = results.size();
  using clock = std::chrono::steady_clock;
  std::deque<std::size_t> waiting;
  for (std::size_t c = 0; c < n; ++c) {
    if (!results[c].kept) waiting.push_back(c);
  }
  std::vector<ChildProcess> running;
  std::vector<std::size_t> running_case;
  std::vector<clock::time_point> started;
  std::size_t finished = 0;
  const ForwardingStopSignals stop_signals;
  while (!waiting.empty() || !running.empty()) {
    if (stop_signal_received() != 0) {
      for (std::size_t c : waiting) results[c].interrupted = true;
      waiting.clear();
    }
    while (!waiting.empty() && running.size() < static_cast<std::size_t>(options.jobs)) {
      const std::size_t c = waiting.front();
      waiting.pop_front();
      std::vector<std::string> argv = {self.string(),
                                       "run",
                                       (results[c].folder / "scenario.toml").string(),
                                       "--out",
                                       results[c].folder.string(),
                                       "--quiet",
                                       // A rerun of the sweep replaces its cases' results.
                                       "--overwrite",
                                       "--threads",
                                       std::to_string(options.threads_per_job)};
      if (options.max_steps) {
        argv.push_back("--max-steps");
        argv.push_back(std::to_string(*options.max_steps));
      }
      try {
        running.push_back(start_process(argv, {}, results[c].folder / "log.txt"));
        register_child(running.back().pid);
        running_case.push_back(c);
        started.push_back(clock::now());
      } catch (const std::exception& e) {
        fmt::print(stderr, "error: {}: {}\n", results[c].name, e.what());
        results[c].exit_code = 1;
        ++finished;
      }
    }
    if (running.empty()) continue;
    const auto [i, code] = wait_for_any(running);
    unregister_child(running[i].pid);
    const std::size_t c = running_case[i];
    results[c].exit_code = code;
    results[c].interrupted = code != 0 && stop_signal_received() != 0;
    results[c].seconds = std::chrono::duration<double>(clock::now() - started[i]).count();
    running.erase(running.begin() + static_cast<std::ptrdiff_t>(i));
    running_case.erase(running_case.begin() + static_cast<std::ptrdiff_t>(i));
    started.erase(started.begin() + static_cast<std::ptrdiff_t>(i));
    std::ifstream in(results[c].folder / "summary.json");
    if (in) {
      try {
        results[c].summary = json::parse(in);
      } catch (const json::exception&) {
        results[c].summary = nullptr;
      }
    }
    ++finished;
    std::string values;
    for (std::size_t k = 0; k < plan.parameters.size(); ++k) {
      values += fmt::format("{}{} = {}", k ? ", " : "", plan.parameters[k].path,
                            toml_value_text(*plan.parameters[k].values.get(plan.cases[c][k])));
    }
    if (results[c].completed()) {
      fmt::print("  [{}/{}] {} ({}): completed in {:.1f} s\n", finished, n, results[c].name, values,
                 results[c].seconds);
    } else if (results[c].interrupted) {
      fmt::print(stderr, "  [{}/{}] {} ({}): interrupted (exit code {})\n", finished, n,
                 results[c].name, values, code);
    } else {
      fmt::print(stderr, "  [{}/{}] {} ({}): FAILED (exit code {}), see {}\n", finished, n,
                 results[c].name, values, code, (results[c].folder / "log.txt").string());
    }
  }
}

// Headline columns: the union over the cases, in case order, so that the table does not depend
// on which case finished first.
std::vector<std::string> headline_columns(const std::vector<CaseResult>& results) {
  std::vector<std::string> columns;
  std::set<std::string> known;
  for (const CaseResult& r : results) {
    for (const auto& [name, value] : headlines(r.summary)) {
      if (known.insert(name).second) columns.push_back(name);
    }
  }
  return columns;
}

// sweep.csv's text; `cases` gets sweep.json's rows, `failed` the count of cases not completed.
std::string sweep_csv(const SweepPlan& plan, const std::vector<CaseResult>& results,
                      const std::vector<std::string>& columns, json& cases, std::size_t& failed) {
  const std::size_t n = results.size();
  std::string csv = "case";
  for (const SweepParameter& p : plan.parameters) csv += "," + p.path;
  csv += ",status,exit_code,steps,wall_seconds";
  for (const std::string& c : columns) csv += "," + c;
  csv += "\n";
  cases = json::array();
  failed = 0;
  for (std::size_t c = 0; c < n; ++c) {
    const CaseResult& r = results[c];
    const bool ok = r.completed();
    failed += !ok;
    csv += r.name;
    json values = json::object();
    for (std::size_t k = 0; k < plan.parameters.size(); ++k) {
      const toml::node& v = *plan.parameters[k].values.get(plan.cases[c][k]);
      csv += "," + csv_value_text(v);
      values[plan.parameters[k].path] = to_json(v);
    }
    const json steps = r.summary.is_object() ? r.summary.value("steps", json()) : json();
    const json wall = r.summary.is_object() ? r.summary.value("wall_seconds", json()) : json();
    const std::string status = ok ? "completed" : r.interrupted ? "interrupted" : "failed";
    csv += fmt::format(",{},{},{},{}", status, r.exit_code, cell(steps), cell(wall));
    json headline = json::object();
    const auto h = headlines(r.summary);
    for (const std::string& name : columns) {
      const auto it =
          std::find_if(h.begin(), h.end(), [&](const auto& e) { return e.first == name; });
      csv += "," + (it == h.end() ? std::string() : cell(it->second));
      if (it != h.end()) headline[name] = it->second;
    }
    csv += "\n";
    cases.push_back({{"case", r.name},
                     {"folder", r.name},
                     {"values", values},
                     {"status", status},
                     {"exit_code", r.exit_code},
                     {"process_seconds", r.seconds},
                     {"steps", steps},
                     {"wall_seconds", wall},
                     {"headline", headline}});
  }
  return csv;
}

json sweep_parameters_json(const SweepPlan& plan) {
  json parameters = json::array();
  for (const SweepParameter& p : plan.parameters) {
    json values = json::array();
    for (const toml::node& v : p.values) values.push_back(to_json(v));
    parameters.push_back({{"key", p.path}, {"values", values}});
  }
  return parameters;
}

// sweep.png, sweep_seeds.png and the seed bands; returns the names written for the closing
// line. `seed_parameter`: the index of simulation.seed among the parameters, if swept.
std::string write_sweep_plots(const SweepPlan& plan, const std::filesystem::path& out,
                              const std::vector<std::string>& columns, bool seed_table,
                              std::size_t seed_parameter) {
  std::string plotted;
  if (!columns.empty()) {
    PlotReport report;
    try {
      render_plot(out, sweep_plot(plan, columns, 5 + plan.parameters.size() + 1), {},
                  report);
    } catch (const std::exception& e) {
      report.warnings.push_back(e.what());
    }
    if (report.gnuplot_missing) {
      report.warnings.push_back(
          "gnuplot not found (Debian package gnuplot-nox): wrote sweep.gp but no image");
    }
    if (!report.images.empty()) plotted = ", sweep.png";
    // The seed ensembles' curves: mean and min-max band (seed_band_*.png).
    if (seed_table) {
      try {
        const auto p = seed_mean_plot(
            plan, columns, 5 + plan.parameters.size() + 1,
            seed_parameter);
        if (p) {
          render_plot(out, *p, {}, report);
          plotted += ", sweep_seeds.png";
        }
      } catch (const std::exception& e) {
        report.warnings.push_back(e.what());
      }
      try {
        const PlotReport bands = write_seed_band_plots(out, {});
        for (const std::string& w : bands.warnings) report.warnings.push_back(w);
        if (!bands.scripts.empty()) plotted += ", seed_band_*.png";
      } catch (const std::exception& e) {
        report.warnings.push_back(e.what());
      }
    }
    for (const std::string& w : report.warnings) fmt::print(stderr, "warning: {}\n", w);
  }
  return plotted;
}

}  // namespace

int sweep_command(const SweepOptions& requested) {
  SweepOptions options = requested;  // with threads_per_job resolved
  SweepPlan plan;
  try {
    options.threads_per_job = checked_threads_per_job(options.jobs, options.threads_per_job);
    plan = load_sweep(options.scenario);
  } catch (const InputError& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 2;
  }
  std::filesystem::path self;
  if (std::optional<int> code = prepare_child_runs(options.out, self)) return *code;
  const std::size_t n = plan.cases.size();
  const int width = std::max<int>(3, static_cast<int>(std::to_string(n - 1).size()));
  std::vector<CaseResult> results(n);
  std::size_t kept = 0;
  try {
    for (std::size_t c = 0; c < n; ++c) {
      results[c].name = fmt::format("case_{:0{}}", c, width);
      results[c].folder = options.out / results[c].name;
      const std::string text = case_scenario_text(plan, c);
      if (options.resume && keep_earlier_case(results[c], text)) {
        ++kept;
        continue;
      }
      std::filesystem::create_directories(results[c].folder);
      write_file_atomically(results[c].folder / "scenario.toml", text);
    }
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: writing the cases in {}: {}\n", options.out.string(), e.what());
    return 1;
  }
  fmt::print("micpdem sweep: {} cases of {} in {} ({} at once, {} thread(s) each)\n", n,
             options.scenario.string(), options.out.string(), options.jobs,
             options.threads_per_job);
  if (options.resume) {
    fmt::print("  --resume: {} of {} cases kept from the earlier run, {} to run\n", kept, n,
               n - kept);
  }

  const auto sweep_start = std::chrono::steady_clock::now();
  run_cases(plan, options, self, results);
  const double sweep_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - sweep_start).count();

  const std::vector<std::string> columns = headline_columns(results);
  json cases;
  std::size_t failed = 0;
  const std::string csv = sweep_csv(plan, results, columns, cases, failed);
  json summary = {{"program", "micpdem sweep"},
                  {"scenario", options.scenario.string()},
                  {"parameters", sweep_parameters_json(plan)},
                  {"case_order",
                   "lexicographic in the value indices; the first key varies slowest"},
                  {"cases", cases},
                  {"completed", n - failed},
                  {"failed", failed},
                  {"jobs", options.jobs},
                  {"threads_per_job", options.threads_per_job},
                  {"seconds", sweep_seconds}};
  std::string seeds_csv;
  const auto seed_it =
      std::find_if(plan.parameters.begin(), plan.parameters.end(),
                   [](const SweepParameter& p) { return p.path == "simulation.seed"; });
  if (seed_it != plan.parameters.end() && !columns.empty()) {
    json statistics;
    seeds_csv = seed_statistics_csv(
        plan, results, columns, static_cast<std::size_t>(seed_it - plan.parameters.begin()),
        statistics);
    summary["seed_statistics"] = statistics;
  }
  try {
    write_file_atomically(options.out / "sweep.csv", csv);
    if (!seeds_csv.empty()) write_file_atomically(options.out / "sweep_seeds.csv", seeds_csv);
    write_file_atomically(options.out / "sweep.json", summary.dump(2) + "\n");
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: writing the sweep results in {}: {}\n", options.out.string(),
               e.what());
    return 1;
  }
  const std::string plotted =
      columns.empty() ? std::string()
                      : write_sweep_plots(plan, options.out, columns, !seeds_csv.empty(),
                                          static_cast<std::size_t>(seed_it - plan.parameters.begin()));
  fmt::print("results: {} (sweep.csv, sweep.json{}{}); {} of {} cases completed in {:.1f} s\n",
             options.out.string(), seeds_csv.empty() ? "" : ", sweep_seeds.csv", plotted,
             n - failed, n, sweep_seconds);
  if (const int signal_number = stop_signal_received()) {
    fmt::print(stderr,
               "interrupted by {}: {} of {} cases completed (the others are 'interrupted' in "
               "sweep.csv); run the same command again to run the sweep anew\n",
               stop_signal_name(signal_number), n - failed, n);
    return 128 + signal_number;
  }
  if (failed) {
    fmt::print(stderr, "error: {} of {} cases failed (status 'failed' in sweep.csv)\n", failed, n);
    return 1;
  }
  return 0;
}

}  // namespace micpdem
