#include "calibration/optimiser.hpp"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <nlopt.hpp>
#include <random>

#include "core/csv.hpp"
#include "core/error.hpp"

namespace micpdem {

namespace {

std::string seeds_text(const std::vector<std::int64_t>& seeds) {
  std::string out;
  for (std::size_t i = 0; i < seeds.size(); ++i) out += fmt::format("{}{}", i ? " " : "", seeds[i]);
  return out;
}

// Uniform in [0, 1) from 53 bits: the same on every standard library (the distributions of
// <random> are not).
double unit_random(std::mt19937_64& g) { return static_cast<double>(g() >> 11) * 0x1.0p-53; }

std::string nlopt_result_text(nlopt::result r) {
  switch (r) {
    case nlopt::SUCCESS: return "success";
    case nlopt::STOPVAL_REACHED: return "objective limit reached";
    case nlopt::FTOL_REACHED: return "objective tolerance reached";
    case nlopt::XTOL_REACHED: return "parameter tolerance reached";
    case nlopt::MAXEVAL_REACHED: return "evaluation budget spent";
    case nlopt::MAXTIME_REACHED: return "time budget spent";
    case nlopt::ROUNDOFF_LIMITED: return "round-off limited";
    case nlopt::FORCED_STOP: return "stopped";
    default: return fmt::format("NLopt code {}", static_cast<int>(r));
  }
}

}  // namespace

std::string evaluation_log_header(const CalibrationPlan& plan) {
  std::string h = "index,phase";
  for (const FreeParameter& p : plan.parameters) h += "," + p.name;
  h += ",objective,status,seeds,wall_seconds";
  for (const Target& t : plan.targets) h += "," + t.name + "," + t.name + "_se";
  return h;
}

std::string evaluation_log_row(const CalibrationPlan& plan, const PointEvaluation& e) {
  // Parameters with 17 significant digits: read back, they are the same doubles, so that a rerun
  // recognises the points it asks again.
  std::string row = fmt::format("{},{}", e.index, e.phase);
  for (double v : e.parameters) row += fmt::format(",{:.17g}", v);
  row += e.ok ? fmt::format(",{:.17g},completed", e.objective) : std::string(",nan,failed");
  row += fmt::format(",{},{:.3f}", seeds_text(e.seeds), e.wall_seconds);
  for (std::size_t i = 0; i < plan.targets.size(); ++i) {
    if (e.ok) {
      row += fmt::format(",{:.17g},{:.17g}", e.targets[i].value, e.targets[i].standard_error);
    } else {
      row += ",,";
    }
  }
  return row;
}

std::vector<PointEvaluation> read_evaluation_log(const CalibrationPlan& plan,
                                                 const std::filesystem::path& file) {
  std::vector<PointEvaluation> out;
  std::ifstream in(file);
  if (!in) return out;
  const std::string header = evaluation_log_header(plan);
  std::string line;
  bool header_seen = false;
  const std::size_t n = plan.parameters.size(), m = plan.targets.size();
  const std::size_t cells_per_row = 2 + n + 4 + 2 * m;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (!header_seen) {
      if (line != header) {
        throw InputError(fmt::format(
            "{}: written for other parameters or targets (header '{}', this calibration's is "
            "'{}'): give another --out, or remove the file to start again",
            file.string(), line, header));
      }
      header_seen = true;
      continue;
    }
    if (in.eof()) break;  // no newline after it: a row cut short by a killed run
    const std::vector<std::string> cells = split_csv_line(line);
    if (cells.size() != cells_per_row) continue;
    PointEvaluation e;
    e.index = std::stoul(cells[0]);
    e.phase = cells[1];
    for (std::size_t k = 0; k < n; ++k) e.parameters.push_back(std::strtod(cells[2 + k].c_str(), nullptr));
    e.ok = cells[3 + n] == "completed";
    e.objective = std::strtod(cells[2 + n].c_str(), nullptr);
    std::istringstream seeds(cells[4 + n]);
    std::int64_t s;
    while (seeds >> s) e.seeds.push_back(s);
    e.wall_seconds = std::strtod(cells[5 + n].c_str(), nullptr);
    if (e.ok) {
      for (std::size_t i = 0; i < m; ++i) {
        e.targets.push_back({std::strtod(cells[6 + n + 2 * i].c_str(), nullptr),
                             std::strtod(cells[7 + n + 2 * i].c_str(), nullptr)});
      }
    } else {
      e.error = "failed (logged)";
    }
    out.push_back(std::move(e));
  }
  return out;
}

std::vector<std::vector<double>> latin_hypercube(std::size_t n, std::size_t d,
                                                 std::uint64_t seed) {
  std::mt19937_64 g(seed);
  std::vector<std::vector<double>> points(n, std::vector<double>(d));
  for (std::size_t k = 0; k < d; ++k) {
    std::vector<std::size_t> strata(n);
    for (std::size_t i = 0; i < n; ++i) strata[i] = i;
    for (std::size_t i = n; i > 1; --i) {  // Fisher-Yates with our own bounded draw
      const std::size_t j = static_cast<std::size_t>(unit_random(g) * static_cast<double>(i));
      std::swap(strata[i - 1], strata[std::min(j, i - 1)]);
    }
    for (std::size_t i = 0; i < n; ++i) {
      points[i][k] = (static_cast<double>(strata[i]) + unit_random(g)) / static_cast<double>(n);
    }
  }
  return points;
}

std::size_t planned_evaluations(const CalibrationPlan& plan) {
  return static_cast<std::size_t>(plan.settings.max_evaluations) + 2 * plan.parameters.size();
}

namespace {

class Driver {
 public:
  Driver(const CalibrationPlan& plan, const std::vector<PointEvaluation>& logged,
         const DriverCallbacks& callbacks)
      : plan_(plan), callbacks_(callbacks) {
    for (const PointEvaluation& e : logged) log_.emplace(e.parameters, e);
    outcome_.logged_evaluations = logged.size();
  }

  // Answers the requests from the log where it can, evaluates the rest in one batch.
  std::vector<PointEvaluation> evaluate(const std::vector<PointRequest>& requests) {
    std::vector<PointEvaluation> answers(requests.size());
    std::vector<PointRequest> missing;
    std::vector<std::size_t> where;
    for (std::size_t i = 0; i < requests.size(); ++i) {
      const auto it = log_.find(requests[i].parameters);
      if (it != log_.end()) {
        answers[i] = it->second;
        if (callbacks_.on_logged) callbacks_.on_logged(it->second);
      } else if (std::find_if(missing.begin(), missing.end(), [&](const PointRequest& r) {
                   return r.parameters == requests[i].parameters;
                 }) == missing.end()) {
        missing.push_back(requests[i]);
        where.push_back(i);
      } else {
        where.push_back(i);  // a repeat within the batch: filled below
      }
    }
    if (!missing.empty()) {
      const std::vector<PointEvaluation> fresh = callbacks_.evaluate(missing);
      outcome_.new_evaluations += fresh.size();
      for (const PointEvaluation& e : fresh) log_.emplace(e.parameters, e);
      for (std::size_t i = 0; i < requests.size(); ++i) {
        if (answers[i].parameters.empty()) answers[i] = log_.at(requests[i].parameters);
      }
    }
    for (const PointEvaluation& e : answers) {
      outcome_.evaluations.push_back(e);
      if (e.ok && e.phase != "sensitivity" &&
          (!outcome_.best || e.objective < outcome_.best->objective)) {
        outcome_.best = e;
      }
    }
    return answers;
  }

  // The value NLopt sees: a failed run counts as worse than every run so far (no infinity:
  // the local model would not survive it).
  double penalised(const PointEvaluation& e) const {
    if (e.ok) return e.objective;
    double worst = 1.0;
    for (const PointEvaluation& x : outcome_.evaluations) {
      if (x.ok) worst = std::max(worst, x.objective);
    }
    return 10.0 * worst;
  }

  std::vector<double> physical(const std::vector<double>& u) const {
    std::vector<double> p;
    for (std::size_t k = 0; k < u.size(); ++k) {
      p.push_back(parameter_value(plan_.parameters[k], std::clamp(u[k], 0.0, 1.0)));
    }
    return p;
  }
  std::vector<double> unit(const std::vector<double>& p) const {
    std::vector<double> u;
    for (std::size_t k = 0; k < p.size(); ++k) {
      u.push_back(std::clamp(parameter_unit(plan_.parameters[k], p[k]), 0.0, 1.0));
    }
    return u;
  }

  CalibrationOutcome run() {
    const CalibrationSettings& s = plan_.settings;
    const std::size_t d = plan_.parameters.size();
    std::vector<PointRequest> first;
    if (plan_.parameters.front().start) {
      PointRequest r{{}, "start"};
      for (const FreeParameter& p : plan_.parameters) r.parameters.push_back(*p.start);
      first.push_back(r);
    }
    const std::size_t budget = static_cast<std::size_t>(s.max_evaluations);
    const std::size_t design =
        std::min<std::size_t>(static_cast<std::size_t>(s.design_points), budget - first.size());
    for (const auto& u : latin_hypercube(design, d, s.design_seed)) {
      first.push_back({physical(u), "design"});
    }
    evaluate(first);
    outcome_.stop_reason = "evaluation budget spent";
    if (!outcome_.best) {
      outcome_.stop_reason = "no point of the start and design completed";
      return outcome_;
    }
    const std::size_t used = first.size();
    if (s.local_method != "none" && used < budget) {
      if (callbacks_.out_of_time && callbacks_.out_of_time()) {
        outcome_.stop_reason = "wall-time budget spent";
      } else {
        local(budget - used);
      }
    } else if (s.local_method == "none") {
      outcome_.stop_reason = "design done (local_method = \"none\")";
    }
    sensitivities();
    return outcome_;
  }

  void local(std::size_t budget) {
    const std::size_t d = plan_.parameters.size();
    const CalibrationSettings& s = plan_.settings;
    // BOBYQA needs n >= 2; with one parameter Sbplx is used.
    const nlopt::algorithm algorithm =
        s.local_method == "bobyqa" && d >= 2 ? nlopt::LN_BOBYQA : nlopt::LN_SBPLX;
    nlopt::opt opt(algorithm, static_cast<unsigned>(d));
    opt.set_lower_bounds(std::vector<double>(d, 0.0));
    opt.set_upper_bounds(std::vector<double>(d, 1.0));
    opt.set_xtol_abs(s.parameter_tolerance);
    opt.set_maxeval(static_cast<int>(budget));
    const PointEvaluation start = *outcome_.best;
    std::vector<double> x = unit(start.parameters);
    const std::vector<double> x0 = x;
    // A first step that stays inside the box (BOBYQA's trust region must fit in it).
    std::vector<double> step(d, s.initial_step);
    for (std::size_t k = 0; k < d; ++k) {
      const double room = std::max(x[k], 1.0 - x[k]);
      step[k] = std::min(step[k], std::max(room * 0.99, 1e-3));
    }
    opt.set_initial_step(step);
    struct Context {
      Driver* driver;
      const std::vector<double>* x0;
      const PointEvaluation* start;
    } context{this, &x0, &start};
    opt.set_min_objective(
        [](const std::vector<double>& u, std::vector<double>&, void* data) -> double {
          auto* c = static_cast<Context*>(data);
          if (c->driver->callbacks_.out_of_time && c->driver->callbacks_.out_of_time()) {
            c->driver->outcome_.stop_reason = "wall-time budget spent";
            throw nlopt::forced_stop();
          }
          // The start is the logged point itself, not its round trip through [0, 1].
          const std::vector<double> p =
              u == *c->x0 ? c->start->parameters : c->driver->physical(u);
          try {
            const PointEvaluation e = c->driver->evaluate({{p, "local"}}).front();
            return c->driver->penalised(e);
          } catch (const CalibrationInterrupted& i) {
            // NLopt would turn any other exception into its own failure: stop it, then rethrow.
            c->driver->interrupted_ = i;
            throw nlopt::forced_stop();
          }
        },
        &context);
    double minimum = 0;
    try {
      const nlopt::result r = opt.optimize(x, minimum);
      outcome_.local_result = nlopt_result_text(r);
      outcome_.stop_reason = outcome_.local_result;
    } catch (const nlopt::forced_stop&) {
      if (interrupted_) throw *interrupted_;
      outcome_.local_result = "stopped: wall-time budget spent";
    } catch (const nlopt::roundoff_limited&) {
      outcome_.local_result = "round-off limited";
      outcome_.stop_reason = outcome_.local_result;
    } catch (const std::exception& e) {
      outcome_.local_result = std::string("NLopt failed: ") + e.what();
      outcome_.stop_reason = outcome_.local_result;
    }
  }

  void sensitivities() {
    if (!outcome_.best) return;
    const std::size_t d = plan_.parameters.size(), m = plan_.targets.size();
    const PointEvaluation best = *outcome_.best;
    const std::vector<double> u = unit(best.parameters);
    std::vector<PointRequest> requests;
    for (std::size_t k = 0; k < d; ++k) {
      for (const double sign : {-1.0, 1.0}) {
        std::vector<double> v = u;
        v[k] = std::clamp(u[k] + sign * plan_.settings.sensitivity_step, 0.0, 1.0);
        std::vector<double> p = best.parameters;
        p[k] = parameter_value(plan_.parameters[k], v[k]);
        requests.push_back({p, "sensitivity"});
      }
    }
    const std::vector<PointEvaluation> answers = evaluate(requests);
    Eigen::MatrixXd jacobian_tolerance = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(m),
                                                               static_cast<Eigen::Index>(d));
    Eigen::MatrixXd jacobian_seed = jacobian_tolerance;
    bool all_ok = true, seeds_usable = best.seeds.size() > 1;
    for (std::size_t k = 0; k < d; ++k) {
      Sensitivity s;
      s.parameter = plan_.parameters[k].name;
      const PointEvaluation& lo = answers[2 * k];
      const PointEvaluation& hi = answers[2 * k + 1];
      s.step_lower = lo.parameters[k];
      s.step_upper = hi.parameters[k];
      s.ok = lo.ok && hi.ok && s.step_upper > s.step_lower;
      if (s.ok) {
        const double dp = s.step_upper - s.step_lower;
        const double p = best.parameters[k];
        for (std::size_t i = 0; i < m; ++i) {
          const double df = (hi.targets[i].value - lo.targets[i].value) / dp;
          s.d_target.push_back(df);
          const double f = best.targets[i].value;
          const bool curve = plan_.targets[i].kind == TargetKind::kCurve;
          s.elasticity.push_back(!curve && f != 0 && p != 0 ? df * p / f : std::nan(""));
          const Target& t = plan_.targets[i];
          const auto row = static_cast<Eigen::Index>(i), col = static_cast<Eigen::Index>(k);
          // A curve's RMS misfit has no signed residual to linearise: scalars only.
          if (t.kind == TargetKind::kCurve) continue;
          jacobian_tolerance(row, col) = std::sqrt(t.weight) * df / t.tolerance;
          const double se = best.targets[i].standard_error;
          if (se > 0) {
            jacobian_seed(row, col) = df / se;
          } else {
            seeds_usable = false;
          }
        }
        s.d_objective = (hi.objective - lo.objective) / dp;
      } else {
        all_ok = false;
      }
      outcome_.sensitivities.push_back(s);
    }
    outcome_.seed_standard_error.assign(d, std::nullopt);
    outcome_.tolerance_standard_error.assign(d, std::nullopt);
    if (!all_ok) return;
    const auto standard_errors = [&](const Eigen::MatrixXd& j,
                                     std::vector<std::optional<double>>& out) {
      const Eigen::MatrixXd information = j.transpose() * j;
      Eigen::FullPivLU<Eigen::MatrixXd> lu(information);
      if (lu.rank() < static_cast<Eigen::Index>(d)) return;
      const Eigen::MatrixXd covariance = lu.inverse();
      for (std::size_t k = 0; k < d; ++k) {
        const double v = covariance(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(k));
        if (v >= 0 && std::isfinite(v)) out[k] = std::sqrt(v);
      }
    };
    standard_errors(jacobian_tolerance, outcome_.tolerance_standard_error);
    if (seeds_usable) {
      // Curves carry no per-point standard error of their own value: seed rows of scalars only.
      Eigen::MatrixXd scalar_rows(0, static_cast<Eigen::Index>(d));
      for (std::size_t i = 0; i < m; ++i) {
        if (plan_.targets[i].kind == TargetKind::kCurve) continue;
        scalar_rows.conservativeResize(scalar_rows.rows() + 1, Eigen::NoChange);
        scalar_rows.row(scalar_rows.rows() - 1) = jacobian_seed.row(static_cast<Eigen::Index>(i));
      }
      standard_errors(scalar_rows, outcome_.seed_standard_error);
    }
  }

 private:
  const CalibrationPlan& plan_;
  const DriverCallbacks& callbacks_;
  std::map<std::vector<double>, PointEvaluation> log_;
  CalibrationOutcome outcome_;
  std::optional<CalibrationInterrupted> interrupted_;  // set by the local method's objective
};

}  // namespace

CalibrationOutcome run_calibration(const CalibrationPlan& plan,
                                   const std::vector<PointEvaluation>& logged,
                                   const DriverCallbacks& callbacks) {
  Driver driver(plan, logged, callbacks);
  return driver.run();
}

}  // namespace micpdem
