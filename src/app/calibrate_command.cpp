#include "app/calibrate_command.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <deque>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "calibration/calibration_config.hpp"
#include "calibration/evaluation_scenario.hpp"
#include "calibration/features.hpp"
#include "calibration/optimiser.hpp"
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
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

// One `micpdem run` of one experiment at one seed.
struct RunTask {
  std::size_t request = 0;  // index into the batch
  std::size_t experiment = 0;
  std::size_t seed_slot = 0;
  std::filesystem::path folder;
};

// Runs `tasks` as child processes, `jobs` at a time; `finished(task, exit code, seconds)` is
// called as each ends. After SIGINT / SIGTERM (forwarded to the running children) nothing more is
// started: the tasks not started get no call.
void run_tasks(const std::vector<RunTask>& tasks, const std::filesystem::path& self, int jobs,
               int threads,
               const std::function<void(const RunTask&, int, double)>& finished) {
  std::deque<std::size_t> waiting;
  for (std::size_t i = 0; i < tasks.size(); ++i) waiting.push_back(i);
  std::vector<ChildProcess> running;
  std::vector<std::size_t> running_task;
  std::vector<Clock::time_point> started;
  while (!waiting.empty() || !running.empty()) {
    if (stop_signal_received() != 0) waiting.clear();
    while (!waiting.empty() && running.size() < static_cast<std::size_t>(jobs)) {
      const RunTask& t = tasks[waiting.front()];
      // prepare() made the folder afresh; --overwrite keeps a rerun of a cut-short evaluation
      // working even if a run's files were left there.
      const std::vector<std::string> argv = {self.string(),
                                             "run",
                                             (t.folder / "scenario.toml").string(),
                                             "--out",
                                             t.folder.string(),
                                             "--quiet",
                                             "--overwrite",
                                             "--threads",
                                             std::to_string(threads)};
      try {
        running.push_back(start_process(argv, {}, t.folder / "log.txt"));
        register_child(running.back().pid);
        running_task.push_back(waiting.front());
        started.push_back(Clock::now());
      } catch (const std::exception&) {
        finished(t, 127, 0.0);
      }
      waiting.pop_front();
    }
    if (running.empty()) continue;
    const auto [i, code] = wait_for_any(running);
    unregister_child(running[i].pid);
    const std::size_t task = running_task[i];
    const double seconds = seconds_since(started[i]);
    running.erase(running.begin() + static_cast<std::ptrdiff_t>(i));
    running_task.erase(running_task.begin() + static_cast<std::ptrdiff_t>(i));
    started.erase(started.begin() + static_cast<std::ptrdiff_t>(i));
    finished(tasks[task], code, seconds);
  }
}

std::string format_duration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  if (seconds < 90) return fmt::format("{:.0f} s", seconds);
  if (seconds < 5400) return fmt::format("{:.1f} min", seconds / 60);
  return fmt::format("{:.1f} h", seconds / 3600);
}

std::string values_text(const CalibrationPlan& plan, const std::vector<double>& values) {
  std::string out;
  for (std::size_t k = 0; k < values.size(); ++k) {
    out += fmt::format("{}{} = {:.5g}", k ? ", " : "", plan.parameters[k].name, values[k]);
  }
  return out;
}

std::optional<double> summary_state_hash_equal(const std::filesystem::path& a,
                                               const std::filesystem::path& b) {
  std::ifstream fa(a / "summary.json"), fb(b / "summary.json");
  if (!fa || !fb) return std::nullopt;
  try {
    const json ja = json::parse(fa), jb = json::parse(fb);
    return ja.value("state_hash", json()) == jb.value("state_hash", json()) ? 1.0 : 0.0;
  } catch (const json::exception&) {
    return std::nullopt;
  }
}

class Calibration {
 public:
  Calibration(const CalibrationPlan& plan, const CalibrateOptions& options,
              std::filesystem::path self)
      : plan_(plan), options_(options), self_(std::move(self)) {}

  std::vector<std::int64_t> seeds() const {
    if (!plan_.settings.seeds.empty()) return plan_.settings.seeds;
    // The scenario's own seed (of the first experiment; each experiment keeps its own).
    const auto seed = plan_.experiments.front().base.at_path(plan_.settings.seed_key).value<std::int64_t>();
    return {seed.value_or(1)};
  }

  std::filesystem::path run_folder(const std::filesystem::path& root, std::size_t experiment,
                                   std::size_t seed_slot) const {
    std::filesystem::path f = root / plan_.experiments[experiment].name;
    if (plan_.settings.seeds.size() > 1) f /= fmt::format("seed_{}", plan_.settings.seeds[seed_slot]);
    return f;
  }

  // Writes the scenarios of `request` under `root`; returns its run tasks.
  std::vector<RunTask> prepare(const std::vector<double>& values, std::size_t request,
                               const std::filesystem::path& root, RunOutputs outputs,
                               const std::string& header) const {
    std::vector<RunTask> tasks;
    const std::size_t k = plan_.settings.seeds.empty() ? 1 : plan_.settings.seeds.size();
    for (std::size_t e = 0; e < plan_.experiments.size(); ++e) {
      for (std::size_t s = 0; s < k; ++s) {
        RunTask t{request, e, s, run_folder(root, e, s)};
        std::error_code ec;
        std::filesystem::remove_all(t.folder, ec);  // a run cut short by a killed calibration
        std::filesystem::create_directories(t.folder);
        const std::optional<std::int64_t> seed =
            plan_.settings.seeds.empty() ? std::nullopt
                                         : std::optional<std::int64_t>(plan_.settings.seeds[s]);
        const toml::table scenario = evaluation_scenario(plan_, e, values, seed, t.folder, outputs);
        write_file_atomically(t.folder / "scenario.toml",
                              evaluation_scenario_text(scenario, header));
        tasks.push_back(t);
      }
    }
    return tasks;
  }

  std::vector<PointEvaluation> evaluate(const std::vector<PointRequest>& requests) {
    const std::size_t k = plan_.settings.seeds.empty() ? 1 : plan_.settings.seeds.size();
    const std::size_t m = plan_.targets.size();
    std::vector<PointEvaluation> out(requests.size());
    // per request, per target, per seed: the run's values
    std::vector<std::vector<std::vector<std::vector<double>>>> values(
        requests.size(), std::vector<std::vector<std::vector<double>>>(
                             m, std::vector<std::vector<double>>(k)));
    std::vector<std::size_t> remaining(requests.size(), plan_.experiments.size() * k);
    // Runs stopped by SIGINT / SIGTERM: their evaluation is not finished and not logged.
    std::vector<bool> interrupted(requests.size(), false);
    std::vector<RunTask> tasks;
    for (std::size_t r = 0; r < requests.size(); ++r) {
      PointEvaluation& e = out[r];
      e.index = take_index();
      e.phase = requests[r].phase;
      e.parameters = requests[r].parameters;
      e.seeds = seeds();
      e.ok = true;
      const std::filesystem::path root =
          options_.out / "evaluations" / fmt::format("eval_{:04}", e.index);
      const std::string header = fmt::format(
          "# Evaluation {} ({}) of the calibration {}: {}\n# Written by micpdem calibrate; run "
          "it alone with: micpdem run scenario.toml --out DIR\n\n",
          e.index, e.phase, plan_.file.filename().string(), values_text(plan_, e.parameters));
      try {
        for (const RunTask& t : prepare(e.parameters, r, root, RunOutputs::kLean, header)) {
          tasks.push_back(t);
        }
      } catch (const std::exception& ex) {
        e.ok = false;
        e.error = ex.what();
        remaining[r] = 0;
        finish(e, values[r]);
      }
    }
    const auto started = Clock::now();
    std::vector<Clock::time_point> first_start(requests.size(), started);
    run_tasks(tasks, self_, options_.jobs, options_.threads_per_job,
              [&](const RunTask& t, int code, double seconds) {
                PointEvaluation& e = out[t.request];
                e.wall_seconds += seconds;
                if (code != 0 && stop_signal_received() != 0) {
                  interrupted[t.request] = true;
                } else if (code != 0) {
                  e.ok = false;
                  e.error = fmt::format("{} exited with code {} (see {})",
                                        plan_.experiments[t.experiment].name, code,
                                        (t.folder / "log.txt").string());
                } else if (e.ok) {
                  for (std::size_t i = 0; i < m; ++i) {
                    if (plan_.targets[i].experiment != plan_.experiments[t.experiment].name) {
                      continue;
                    }
                    try {
                      values[t.request][i][t.seed_slot] =
                          run_target_values(plan_.targets[i], t.folder);
                    } catch (const std::exception& ex) {
                      e.ok = false;
                      e.error = fmt::format("target '{}': {} (in {})", plan_.targets[i].name,
                                            ex.what(), t.folder.string());
                    }
                  }
                }
                if (--remaining[t.request] == 0 && !interrupted[t.request]) {
                  finish(e, values[t.request]);
                }
              });
    const int signal_number = stop_signal_received();
    if (!plan_.settings.keep_runs) {
      for (std::size_t r = 0; r < out.size(); ++r) {
        const PointEvaluation& e = out[r];
        if (e.index == 0) continue;  // kept: a reference run
        if (signal_number != 0 && (interrupted[r] || remaining[r] != 0)) continue;  // not logged
        std::error_code ec;
        std::filesystem::remove_all(
            options_.out / "evaluations" / fmt::format("eval_{:04}", e.index), ec);
      }
    }
    if (signal_number != 0) throw CalibrationInterrupted{signal_number};
    return out;
  }

  // A point is complete: features, objective, a row in evaluations.csv, a progress line.
  void finish(PointEvaluation& e, const std::vector<std::vector<std::vector<double>>>& values) {
    if (e.ok) {
      for (std::size_t i = 0; i < plan_.targets.size(); ++i) {
        e.targets.push_back(combine_seeds(plan_.targets[i], values[i]));
      }
      e.objective = objective(plan_, e.targets);
      if (!std::isfinite(e.objective)) {
        e.ok = false;
        e.error = "the objective is not finite (a feature is NaN)";
        e.targets.clear();
      }
    }
    std::ofstream log(options_.out / "evaluations.csv", std::ios::app);
    log << evaluation_log_row(plan_, e) << "\n";
    log.flush();
    ++fresh_;
    fresh_seconds_ = seconds_since(start_);
    report(e, false);
  }

  void report(const PointEvaluation& e, bool logged) {
    ++done_;
    if (e.ok && e.phase != "sensitivity" && (!best_ || e.objective < *best_)) best_ = e.objective;
    if (options_.quiet) return;
    const std::size_t planned = std::max(planned_evaluations(plan_), done_);
    const double per_point = fresh_ ? fresh_seconds_ / static_cast<double>(fresh_) : NAN;
    const std::string eta =
        logged ? "from evaluations.csv"
               : "ETA " + format_duration(per_point * static_cast<double>(planned - done_)) +
                     " (at most)";
    const std::string result =
        e.ok ? fmt::format("objective {:.4g}", e.objective) : "FAILED: " + e.error;
    fmt::print("  evaluation {} of {} ({}): {}: {}; best {}; {}\n", done_, planned, e.phase,
               values_text(plan_, e.parameters), result,
               best_ ? fmt::format("{:.4g}", *best_) : std::string("none"), eta);
    std::fflush(stdout);
  }

  // Indices of the logged evaluations. A new one takes the lowest free index, so that a resumed
  // calibration numbers a point as the uninterrupted one did even when a later point of its batch
  // finished before the interruption.
  void set_used_indices(std::set<std::size_t> used) { used_ = std::move(used); }
  std::size_t take_index() {
    std::size_t i = 0;
    while (used_.count(i)) ++i;
    used_.insert(i);
    return i;
  }
  Clock::time_point start_ = Clock::now();

 private:
  const CalibrationPlan& plan_;
  const CalibrateOptions& options_;
  std::filesystem::path self_;
  std::set<std::size_t> used_;
  std::size_t done_ = 0, fresh_ = 0;
  double fresh_seconds_ = 0;
  std::optional<double> best_;
};

json target_json(const CalibrationPlan& plan, std::size_t i, const TargetResult& r) {
  const Target& t = plan.targets[i];
  json j = {{"name", t.name}, {"experiment", t.experiment}, {"tolerance", t.tolerance},
            {"weight", t.weight}};
  const double misfit = target_misfit(t, r.value);
  j["misfit_in_tolerances"] = misfit;
  if (t.kind == TargetKind::kCurve) {
    j["kind"] = "curve";
    j["csv"] = t.csv;
    j["x"] = t.x_column;
    j["y"] = t.y_column;
    j["data"] = t.data.string();
    j["range"] = {t.range_lower, t.range_upper};
    j["points"] = t.points;
    j["rms_misfit_in_tolerances"] = r.value;
    j["rms_misfit_standard_error"] = r.standard_error;
  } else {
    j["kind"] = t.kind == TargetKind::kSummary ? "feature" : "curve_point";
    if (t.kind == TargetKind::kSummary) {
      j["feature"] = t.feature;
    } else {
      j["csv"] = t.csv;
      j["x"] = t.x_column;
      j["y"] = t.y_column;
      j["at"] = t.at;
    }
    j["measured"] = t.value;
    j["model"] = r.value;
    j["model_standard_error"] = r.standard_error;
    j["relative_error"] = t.value != 0 ? json((r.value - t.value) / t.value) : json();
  }
  return j;
}

json number_or_null(double v) { return std::isfinite(v) ? json(v) : json(); }

PlotScript convergence_plot(const std::string& name) {
  PlotScript p;
  p.stem = "convergence";
  p.description = "Calibration: objective of every evaluation and the best so far";
  p.body = fmt::format(
      "set title {}\nset xlabel 'evaluation'\nset ylabel 'objective (mean squared misfit in "
      "tolerances)'\nset logscale y\nset grid\nset key top right\n"
      "plot 'convergence.csv' using 1:3 with points pt 7 ps 0.8 title 'evaluation', \\\n"
      "     'convergence.csv' using 1:4 with steps lw 2 title 'best so far'\n",
      gnuplot_string("Calibration " + name + ": convergence"));
  return p;
}

PlotScript fit_plot(const std::string& name) {
  PlotScript p;
  p.stem = "fit";
  p.description = "Calibration: model / measured for every scalar target at the best point";
  p.body = fmt::format(
      "set title {}\nset ylabel 'model / measured'\nset grid ytics\nset xtics rotate by -30\n"
      "set offsets 0.5, 0.5, 0.1, 0.1\nset key top right\n"
      "plot 'fit.csv' using 0:(1):(column(5)) with yerrorbars pt 0 lw 2 title 'measured +- "
      "tolerance', \\\n     '' using 0:4:xtic(1) with points pt 7 ps 1.5 title 'model'\n",
      gnuplot_string("Calibration " + name + ": fit at the best point"));
  return p;
}


// best/: the scenarios at the best values, run with the outputs their base scenarios ask for.
// False when a run failed (said in `warnings`); throws when the scenarios cannot be written.
bool run_best_point(Calibration& calibration, const CalibrationPlan& plan,
                    const CalibrateOptions& options, const std::filesystem::path& self,
                    const PointEvaluation& best, std::vector<std::string>& warnings) {
  const std::filesystem::path best_root = options.out / "best";
  const std::vector<RunTask> tasks = calibration.prepare(
      best.parameters, 0, best_root, RunOutputs::kAsScenario,
      fmt::format("# The best point of the calibration {} (evaluation {}): {}\n# Written by "
                  "micpdem calibrate; run it alone with: micpdem run scenario.toml --out DIR\n\n",
                  plan.file.filename().string(), best.index, values_text(plan, best.parameters)));
  if (!options.quiet) fmt::print("running the best point in {}\n", best_root.string());
  bool best_runs_ok = true;
  run_tasks(tasks, self, options.jobs, options.threads_per_job,
            [&](const RunTask& t, int code, double) {
              if (code != 0) {
                best_runs_ok = false;
                warnings.push_back(fmt::format("the best point's run {} failed (exit code {})",
                                               t.folder.string(), code));
                return;
              }
              const std::filesystem::path evaluated =
                  calibration.run_folder(options.out / "evaluations" /
                                             fmt::format("eval_{:04}", best.index),
                                         t.experiment, t.seed_slot);
              const auto same = summary_state_hash_equal(t.folder, evaluated);
              if (same && *same == 0.0) {
                warnings.push_back(fmt::format(
                    "{}: the final state differs from the evaluation's ({}): outputs should not "
                    "change a run",
                    t.folder.string(), evaluated.string()));
              }
            });
  return best_runs_ok;
}

// Measured curves over the best runs' stress-strain plots, in the result CSV's units.
void plot_measured_curves(const Calibration& calibration, const CalibrationPlan& plan,
                          const std::filesystem::path& best_root,
                          std::vector<std::string>& warnings) {
  for (const Target& t : plan.targets) {
    if (t.kind != TargetKind::kCurve) continue;
    const std::size_t e = experiment_index(plan, t.experiment);
    std::string csv = fmt::format("# {} ({}), in the units of {} ({} vs {})\n{},{}\n",
                                  t.name, t.data.filename().string(), t.csv, t.y_column,
                                  t.x_column, t.x_column, t.y_column);
    for (std::size_t i = 0; i < t.data_x.size(); ++i) {
      csv += fmt::format("{:.9g},{:.9g}\n", t.data_x[i], t.data_y[i]);
    }
    const std::size_t k = plan.settings.seeds.empty() ? 1 : plan.settings.seeds.size();
    for (std::size_t s = 0; s < k; ++s) {
      const std::filesystem::path folder = calibration.run_folder(best_root, e, s);
      try {
        const std::filesystem::path file = folder / ("measured_" + t.name + ".csv");
        write_file_atomically(file, csv);
        PlotOptions plot_options;
        plot_options.experiments.push_back(read_experiment(std::filesystem::absolute(file)));
        const PlotReport r = write_result_plots(folder, plot_options);
        for (const std::string& w : r.warnings) warnings.push_back(w);
      } catch (const std::exception& ex) {
        warnings.push_back(fmt::format("{}: {}", folder.string(), ex.what()));
      }
    }
  }
}

json parameters_json(const CalibrationPlan& plan, const CalibrationOutcome& outcome,
                     const PointEvaluation& best) {
  json parameters = json::array();
  for (std::size_t k = 0; k < plan.parameters.size(); ++k) {
    const FreeParameter& p = plan.parameters[k];
    json j = {{"name", p.name},
              {"lower", p.lower},
              {"upper", p.upper},
              {"scale", p.scale == ParameterScale::kLog ? "log" : "linear"},
              {"best", best.parameters[k]}};
    if (p.table) {
      j["table_key"] = p.table->key;
      j["table_columns"] = p.table->columns;
    } else {
      j["keys"] = p.keys;
    }
    if (!p.experiments.empty()) j["experiments"] = p.experiments;
    if (p.start) j["start"] = *p.start;
    const auto se = [&](const std::vector<std::optional<double>>& v) {
      return k < v.size() && v[k] ? json(*v[k]) : json();
    };
    j["standard_error_from_seeds"] = se(outcome.seed_standard_error);
    j["standard_error_from_tolerances"] = se(outcome.tolerance_standard_error);
    parameters.push_back(j);
  }
  return parameters;
}

json sensitivities_json(const CalibrationPlan& plan, const CalibrationOutcome& outcome) {
  json sensitivities = json::array();
  for (const Sensitivity& s : outcome.sensitivities) {
    json d = json::object(), el = json::object();
    for (std::size_t i = 0; i < s.d_target.size(); ++i) {
      d[plan.targets[i].name] = number_or_null(s.d_target[i]);
      el[plan.targets[i].name] = number_or_null(s.elasticity[i]);
    }
    sensitivities.push_back({{"parameter", s.parameter},
                             {"completed", s.ok},
                             {"values", {s.step_lower, s.step_upper}},
                             {"d_target_d_parameter", d},
                             {"elasticity", el},
                             {"d_objective_d_parameter", number_or_null(s.d_objective)}});
  }
  return sensitivities;
}

// calibration.json
json calibration_json(const CalibrationPlan& plan, const CalibrateOptions& options,
                      const CalibrationOutcome& outcome, const PointEvaluation& best,
                      bool best_runs_ok, double seconds) {
  json targets = json::array();
  for (std::size_t i = 0; i < plan.targets.size(); ++i) {
    targets.push_back(target_json(plan, i, best.targets[i]));
  }
  std::size_t failed = 0;
  for (const PointEvaluation& e : outcome.evaluations) failed += !e.ok;
  const json result = {
      {"program", "micpdem calibrate"},
      {"version", kVersion},
      {"git_revision", kGitRevision},
      {"calibration", std::filesystem::absolute(plan.file).lexically_normal().string()},
      {"name", plan.settings.name},
      {"experiments",
       [&] {
         json a = json::array();
         for (const Experiment& e : plan.experiments) {
           a.push_back({{"name", e.name}, {"scenario", e.scenario.string()}});
         }
         return a;
       }()},
      {"seeds", plan.settings.seeds},
      {"objective_definition",
       "sum of weight x misfit^2 / sum of weights; misfit = (model - measured) / tolerance, for "
       "a curve the RMS of that over its resampled points"},
      {"best",
       {{"evaluation", best.index},
        {"folder", fmt::format("evaluations/eval_{:04}", best.index)},
        {"objective", best.objective},
        {"phase", best.phase}}},
      {"parameters", parameters_json(plan, outcome, best)},
      {"targets", targets},
      {"sensitivities", sensitivities_json(plan, outcome)},
      {"sensitivity_step_in_unit_space", plan.settings.sensitivity_step},
      {"evaluations",
       {{"asked", outcome.evaluations.size()},
        {"run_now", outcome.new_evaluations},
        {"in_log_before", outcome.logged_evaluations},
        {"failed", failed}}},
      {"local_method", plan.settings.local_method},
      {"local_result", outcome.local_result},
      {"stop_reason", outcome.stop_reason},
      {"best_runs_completed", best_runs_ok},
      {"jobs", options.jobs},
      {"threads_per_job", options.threads_per_job},
      {"seconds", seconds}};
  return result;
}

// The objective of every evaluation in the order asked, and the best so far.
std::string convergence_csv(const CalibrationOutcome& outcome) {
  std::string convergence =
      "# objective of every evaluation in the order asked, and the best so far (design, local)\n"
      "order,evaluation,objective,best_so_far,phase\n";
  double best_so_far = INFINITY;
  for (std::size_t i = 0; i < outcome.evaluations.size(); ++i) {
    const PointEvaluation& e = outcome.evaluations[i];
    if (e.ok && e.phase != "sensitivity") best_so_far = std::min(best_so_far, e.objective);
    convergence += fmt::format("{},{},{},{},{}\n", i + 1, e.index,
                               e.ok ? fmt::format("{:.9g}", e.objective) : std::string("NaN"),
                               std::isfinite(best_so_far) ? fmt::format("{:.9g}", best_so_far)
                                                          : std::string("NaN"),
                               e.phase);
  }
  return convergence;
}

// The scalar targets at the best point; `any_scalar` says whether there was one.
std::string fit_csv(const CalibrationPlan& plan, const PointEvaluation& best, bool& any_scalar) {
  std::string fit = "# scalar targets at the best point: model / measured, tolerance / measured\n"
                    "target,measured,model,model_over_measured,tolerance_over_measured\n";
  any_scalar = false;
  for (std::size_t i = 0; i < plan.targets.size(); ++i) {
    const Target& t = plan.targets[i];
    if (t.kind == TargetKind::kCurve || t.value == 0) continue;
    any_scalar = true;
    fit += fmt::format("{},{:.9g},{:.9g},{:.9g},{:.9g}\n", t.name, t.value, best.targets[i].value,
                       best.targets[i].value / t.value, t.tolerance / std::abs(t.value));
  }
  return fit;
}

// convergence.png, fit.png and the best point's seed bands; problems go to `warnings`.
void write_calibration_plots(const CalibrationPlan& plan, const std::filesystem::path& out,
                             std::size_t seeds_per_point, bool any_scalar,
                             std::vector<std::string>& warnings) {
  PlotReport plots;
  try {
    render_plot(out, convergence_plot(plan.settings.name), {}, plots);
    if (any_scalar) render_plot(out, fit_plot(plan.settings.name), {}, plots);
    // The best point's seed runs as one curve with its band (best/EXPERIMENT/seed_band_*.png).
    if (seeds_per_point > 1) {
      const PlotReport bands = write_seed_band_plots(out, {});
      for (const std::string& w : bands.warnings) plots.warnings.push_back(w);
      plots.gnuplot_missing = plots.gnuplot_missing || bands.gnuplot_missing;
    }
  } catch (const std::exception& e) {
    plots.warnings.push_back(e.what());
  }
  if (plots.gnuplot_missing) {
    plots.warnings.push_back("gnuplot not found (Debian package gnuplot-nox): no plot images");
  }
  for (const std::string& w : plots.warnings) warnings.push_back(w);
}

void print_best_point(const CalibrationPlan& plan, const CalibrationOutcome& outcome,
                      const PointEvaluation& best) {
  for (std::size_t k = 0; k < plan.parameters.size(); ++k) {
    const auto se = [&](const std::vector<std::optional<double>>& v) {
      return k < v.size() && v[k] ? fmt::format("{:.3g}", *v[k]) : std::string("-");
    };
    fmt::print("  {} = {:.6g}  (standard error: {} from the seeds, {} from the tolerances)\n",
               plan.parameters[k].name, best.parameters[k], se(outcome.seed_standard_error),
               se(outcome.tolerance_standard_error));
  }
  for (std::size_t i = 0; i < plan.targets.size(); ++i) {
    const Target& t = plan.targets[i];
    if (t.kind == TargetKind::kCurve) {
      fmt::print("  {}: RMS misfit {:.3g} tolerances\n", t.name, best.targets[i].value);
    } else {
      fmt::print("  {}: model {:.5g} +- {:.2g}, measured {:.5g} +- {:.2g} ({:+.1f} %)\n", t.name,
                 best.targets[i].value, best.targets[i].standard_error, t.value, t.tolerance,
                 t.value != 0 ? 100.0 * (best.targets[i].value - t.value) / t.value : 0.0);
    }
  }
}

}  // namespace

int calibrate_command(const CalibrateOptions& requested) {
  CalibrateOptions options = requested;  // with threads_per_job resolved
  CalibrationPlan plan;
  std::vector<PointEvaluation> logged;
  const std::filesystem::path log_file = options.out / "evaluations.csv";
  try {
    options.threads_per_job = checked_threads_per_job(options.jobs, options.threads_per_job);
    plan = load_calibration(options.calibration);
    logged = read_evaluation_log(plan, log_file);
  } catch (const InputError& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 2;
  }
  std::filesystem::path self;
  if (std::optional<int> code = prepare_child_runs(options.out, self)) return *code;
  if (!std::filesystem::exists(log_file)) {
    write_file_atomically(log_file,
                          fmt::format("# micpdem calibrate: one row per parameter point of {}, "
                                      "appended as it ends (docs/calibration.md)\n{}\n",
                                      plan.file.filename().string(),
                                      evaluation_log_header(plan)));
  }
  const std::size_t seeds_per_point = plan.settings.seeds.empty() ? 1 : plan.settings.seeds.size();
  fmt::print(
      "micpdem calibrate: {} ({} parameter(s), {} target(s), {} experiment(s) x {} seed(s) per "
      "evaluation; up to {} evaluations) in {} ({} run(s) at once, {} thread(s) each){}\n",
      options.calibration.string(), plan.parameters.size(), plan.targets.size(),
      plan.experiments.size(), seeds_per_point, planned_evaluations(plan), options.out.string(),
      options.jobs, options.threads_per_job,
      logged.empty() ? "" : fmt::format("; {} evaluation(s) in evaluations.csv", logged.size()));

  Calibration calibration(plan, options, self);
  std::set<std::size_t> used;
  for (const PointEvaluation& e : logged) used.insert(e.index);
  calibration.set_used_indices(used);
  // SIGINT / SIGTERM: forwarded to the runs; finished evaluations stay in evaluations.csv, and
  // the same command resumes from there.
  const ForwardingStopSignals stop_signals;
  const auto interrupted = [&](int signal_number, const std::string& where) {
    std::size_t rows = 0;
    try {
      rows = read_evaluation_log(plan, log_file).size();
    } catch (const std::exception&) {
    }
    fmt::print(stderr,
               "interrupted by {} {}: {} finished evaluation(s) are in {}; run the same command "
               "again to resume from them: micpdem calibrate {} --out {} --jobs {}\n",
               stop_signal_name(signal_number), where, rows, log_file.string(),
               options.calibration.string(), options.out.string(), options.jobs);
    return 128 + signal_number;
  };
  const auto start = Clock::now();
  DriverCallbacks callbacks;
  callbacks.evaluate = [&](const std::vector<PointRequest>& r) { return calibration.evaluate(r); };
  callbacks.on_logged = [&](const PointEvaluation& e) { calibration.report(e, true); };
  callbacks.out_of_time = [&]() {
    return plan.settings.max_wall_seconds > 0 &&
           seconds_since(start) > plan.settings.max_wall_seconds;
  };
  CalibrationOutcome outcome;
  try {
    outcome = run_calibration(plan, logged, callbacks);
  } catch (const CalibrationInterrupted& i) {
    return interrupted(i.signal_number, "during the evaluations");
  }
  if (!outcome.best) {
    fmt::print(stderr, "error: no evaluation completed ({}); see {}\n", outcome.stop_reason,
               log_file.string());
    return 1;
  }
  const PointEvaluation& best = *outcome.best;
  fmt::print("best: evaluation {} ({}): objective {:.4g}; {}\n", best.index,
             values_text(plan, best.parameters), best.objective, outcome.stop_reason);
  std::vector<std::string> warnings;
  bool best_runs_ok = false;
  try {
    best_runs_ok = run_best_point(calibration, plan, options, self, best, warnings);
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: writing {}: {}\n", (options.out / "best").string(), e.what());
    return 1;
  }
  if (const int signal_number = stop_signal_received()) {
    return interrupted(signal_number, "while running the best point (every evaluation is logged)");
  }
  plot_measured_curves(calibration, plan, options.out / "best", warnings);
  bool any_scalar = false;
  const std::string convergence = convergence_csv(outcome);
  const std::string fit = fit_csv(plan, best, any_scalar);
  try {
    write_file_atomically(
        options.out / "calibration.json",
        calibration_json(plan, options, outcome, best, best_runs_ok, seconds_since(start)).dump(2) +
            "\n");
    write_file_atomically(options.out / "convergence.csv", convergence);
    write_file_atomically(options.out / "fit.csv", fit);
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: writing the results in {}: {}\n", options.out.string(), e.what());
    return 1;
  }
  write_calibration_plots(plan, options.out, seeds_per_point, any_scalar, warnings);
  for (const std::string& w : warnings) fmt::print(stderr, "warning: {}\n", w);
  print_best_point(plan, outcome, best);
  fmt::print("results: {} (calibration.json, evaluations.csv, best/, convergence.png{}); {} "
             "evaluations ({} run now) in {}\n",
             options.out.string(), any_scalar ? ", fit.png" : "", outcome.evaluations.size(),
             outcome.new_evaluations, format_duration(seconds_since(start)));
  return 0;
}

}  // namespace micpdem
