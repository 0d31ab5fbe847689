#include "unitcell/pipeline.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "bonds/cementation.hpp"
#include "core/atomic_file.hpp"
#include "core/csv.hpp"
#include "core/process.hpp"
#include "micpdem/version.hpp"

namespace micpdem::unitcell {

const LoadCaseResult* LevelResult::find(LoadCase c) const {
  for (const auto& r : cases) {
    if (r.load_case == c) return &r;
  }
  return nullptr;
}

std::vector<LevelResult> run_levels(const UnitCellConfig& config,
                                    const std::function<void(const std::string&)>& progress) {
  // The caller's thread count, read before Gmsh's initialisation sets the process's to its own.
  const int threads = std::max(1, omp_get_max_threads());
  const std::vector<MaterialParameters> materials = {config.grain, config.grain, config.cement};
  // Meshing first, one level after the other (Gmsh is a process-wide singleton)...
  std::vector<LevelResult> out;
  std::vector<UnitCell> cells;
  for (double level : config.levels) {
    LevelResult r;
    r.level = level;
    r.bridge_radius_ratio = bridge_radius_ratio(level, config.mapping, config.gap_ratio);
    CellGeometry g{config.grain_radius, config.gap_ratio, r.bridge_radius_ratio};
    cells.push_back(make_unit_cell(g, config.mesh, config.coupling_offset_ratio));
    r.nodes = cells.back().mesh.nodes.size();
    r.elements = cells.back().mesh.elements.size();
    r.mesh_seconds = cells.back().mesh_seconds;
    r.cement_volume = region_volume(cells.back().mesh, kCement);
    r.cases.resize(config.cases.size());
    out.push_back(std::move(r));
  }
  // ... then the load cases of all levels concurrently, one per thread, the largest levels first
  // (dynamic schedule). Each case is solved on one thread (nested OpenMP regions are inactive:
  // one active level, OpenMP's default, which app/process_settings.hpp makes sure of), so every
  // result has the same bits at any thread count (docs/unitcell.md "Threads").
  std::vector<std::pair<std::size_t, std::size_t>> tasks;  // (level, case)
  for (std::size_t l = out.size(); l-- > 0;) {
    for (std::size_t c = 0; c < config.cases.size(); ++c) tasks.emplace_back(l, c);
  }
  std::exception_ptr failure;
  const int task_count = static_cast<int>(tasks.size());
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
  for (int t = 0; t < task_count; ++t) {
    const auto [l, c] = tasks[t];
    const LoadCase load_case = config.cases[c];
    try {
      LoadCaseResult lc = run_load_case(cells[l], materials, load_case, config.load);
      const LevelResult& r = out[l];
      const std::string line = fmt::format(
          "level {:g} % (a/R = {:.3f}): {} k = {:.4g}, peak = {:.4g}, {} increments, {} "
          "Newton iterations, {:.1f} s{}",
          r.level, r.bridge_radius_ratio, to_string(load_case), lc.stiffness, lc.peak,
          lc.curve.size() - 2, lc.newton_iterations, lc.seconds,
          !lc.reached_end
              ? (lc.peak_found
                     ? std::string(" (stopped on the falling branch: Newton did not converge)")
                     : std::string(
                           " (stopped early: Newton did not converge; peak is a lower bound)"))
          : lc.peak_found || load_case == LoadCase::kCompression  // compression: elastic limit
              ? ""
              : fmt::format(" (no peak: still rising at the end, slope {:.2f} k; a lower bound)",
                            lc.end_tangent_ratio));
      out[l].cases[c] = std::move(lc);
#pragma omp critical(unitcell_progress)
      if (progress) progress(line);
    } catch (...) {
#pragma omp critical(unitcell_failure)
      if (!failure) failure = std::current_exception();
    }
  }
  if (failure) std::rethrow_exception(failure);
  return out;
}

namespace {

// treatment_days is not a bond parameter and BondTable does not keep it: read it here.
double interpolate_column(const std::filesystem::path& file, const std::string& name,
                          double level) {
  std::ifstream in(file);
  std::string line;
  std::vector<std::string> header;
  std::vector<std::pair<double, double>> points;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    const auto cells = split_csv_line(line);
    if (header.empty()) {
      header = cells;
      continue;
    }
    const auto l = std::find(header.begin(), header.end(), "cementation_percent");
    const auto c = std::find(header.begin(), header.end(), name);
    if (l == header.end() || c == header.end()) return 0.0;
    points.emplace_back(std::atof(cells[l - header.begin()].c_str()),
                        std::atof(cells[c - header.begin()].c_str()));
  }
  if (points.empty()) return 0.0;
  if (level <= points.front().first) return points.front().second;
  for (std::size_t i = 1; i < points.size(); ++i) {
    if (level <= points[i].first) {
      const double t = (level - points[i - 1].first) / (points[i].first - points[i - 1].first);
      return points[i - 1].second + t * (points[i].second - points[i - 1].second);
    }
  }
  return points.back().second;
}

}  // namespace

std::vector<BondRow> bond_rows(const UnitCellConfig& config,
                               const std::vector<LevelResult>& results) {
  const BondTable friction = BondTable::read_csv(config.friction_table);
  const double r = config.grain_radius;
  std::vector<BondRow> rows;
  for (const LevelResult& lr : results) {
    BondRow b;
    b.level = lr.level;
    b.bridge_radius_ratio = lr.bridge_radius_ratio;
    const BondTableRow f = friction.at(lr.level, LevelInterpolation::kLinear);
    b.sliding_friction_coeff = f.sliding_friction_coeff;
    b.friction_angle_deg = f.friction_angle_deg;
    b.rolling_resistance_coeff = f.rolling_resistance;
    b.treatment_days = interpolate_column(config.friction_table, "treatment_days", lr.level);
    if (const auto* t = lr.find(LoadCase::kTension)) {
      b.normal_stiffness = t->stiffness;
      b.normal_cohesion = t->peak / (r * r);
    }
    if (const auto* c = lr.find(LoadCase::kCompression)) {
      if (b.normal_stiffness == 0) b.normal_stiffness = c->stiffness;
      b.compressive_elastic_limit = c->elastic_limit;
    }
    b.elastic_modulus = b.normal_stiffness / r;  // 2 E R1 R2 / (R1 + R2) = E R
    if (const auto* s = lr.find(LoadCase::kShear)) {
      b.shear_stiffness = s->stiffness;
      b.shear_cohesion = s->peak / (r * r);
    }
    if (const auto* m = lr.find(LoadCase::kBending)) {
      if (b.shear_stiffness > 0)
        b.rolling_stiffness_coeff = m->stiffness / (b.shear_stiffness * r * r);
      b.plastic_moment = m->peak;
      b.rolling_cohesion = m->peak / (r * r * r);
    }
    if (const auto* t = lr.find(LoadCase::kTwist)) {
      if (b.shear_stiffness > 0)
        b.twist_stiffness_coeff = t->stiffness / (b.shear_stiffness * r * r);
      b.twist_strength = t->peak;
      b.twist_cohesion = t->peak / (r * r * r);
    }
    rows.push_back(b);
  }
  return rows;
}

std::string bond_table_csv(const std::vector<BondRow>& rows, const std::string& header_comment) {
  std::string s = header_comment;
  s += "cementation_percent,treatment_days,normal_cohesion_pa,shear_cohesion_pa,"
       "sliding_friction_coeff,friction_angle_deg,elastic_modulus_pa,normal_stiffness_n_per_m,"
       "shear_stiffness_n_per_m,rolling_resistance_coeff,rolling_stiffness_coeff,"
       "twist_stiffness_coeff,plastic_moment_n_m,rolling_cohesion_pa,twist_strength_n_m,"
       "twist_cohesion_pa,compressive_elastic_limit_n,bridge_radius_ratio\n";
  for (const BondRow& b : rows) {
    s += fmt::format(
        "{:g},{:.4g},{:.6g},{:.6g},{:.4g},{:.4g},{:.6g},{:.6g},{:.6g},{:.4g},{:.6g},"
        "{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g}\n",
        b.level, b.treatment_days, b.normal_cohesion, b.shear_cohesion, b.sliding_friction_coeff,
        b.friction_angle_deg, b.elastic_modulus, b.normal_stiffness, b.shear_stiffness,
        b.rolling_resistance_coeff, b.rolling_stiffness_coeff, b.twist_stiffness_coeff,
        b.plastic_moment, b.rolling_cohesion, b.twist_strength, b.twist_cohesion,
        b.compressive_elastic_limit, b.bridge_radius_ratio);
  }
  return s;
}

namespace {
const char* case_unit(LoadCase c) {
  return (c == LoadCase::kBending || c == LoadCase::kTwist) ? "rad, N m" : "m, N";
}

// curves.csv: one block per (level, case).
std::string curves_csv(const std::vector<LevelResult>& results) {
  std::string curves =
      "# force/moment-displacement/rotation curves of grain 2 (grain 1 fixed); displacement in m "
      "(tension, compression, shear) or rad (bending, twist) and force in N or moment in N m "
      "about the contact point; normal_force_n is held at 0 in shear, bending and twist\n"
      "level_percent,case,displacement,force,normal_force_n,normal_displacement_m,"
      "newton_iterations,plastic_gauss_points\n";
  for (const auto& lr : results) {
    for (const auto& c : lr.cases) {
      for (const auto& p : c.curve) {
        curves += fmt::format("{:g},{},{:.9g},{:.9g},{:.9g},{:.9g},{},{}\n", lr.level,
                              to_string(c.load_case), p.displacement, p.force, p.normal_force,
                              p.normal_displacement, p.iterations, p.plastic_points);
      }
    }
  }

  return curves;
}

std::string fe_results_csv(const std::vector<LevelResult>& results) {
  std::string fe =
      "level_percent,bridge_radius_ratio,cement_volume_m3,nodes,elements,case,"
      "free_dofs,stiffness,peak,peak_displacement,elastic_limit_n,reached_end,"
      "end_tangent_ratio,peak_found,newton_iterations,factorizations,seconds,assembly_seconds,"
      "solve_seconds,dissipation_controlled,dissipated_energy_j\n";
  for (const auto& lr : results) {
    for (const auto& c : lr.cases) {
      fe += fmt::format(
          "{:g},{:.6g},{:.6g},{},{},{},{},{:.9g},{:.9g},{:.6g},{:.6g},{},{:.4f},{},{},{},{:.2f},"
          "{:.2f},{:.2f},{},{:.6g}\n",
          lr.level, lr.bridge_radius_ratio, lr.cement_volume, lr.nodes, lr.elements,
          to_string(c.load_case), c.free_dofs, c.stiffness, c.peak, c.peak_displacement,
          c.elastic_limit, c.reached_end ? 1 : 0, c.end_tangent_ratio, c.peak_found ? 1 : 0,
          c.newton_iterations, c.factorizations, c.seconds, c.assembly_seconds, c.solve_seconds,
          c.dissipation_controlled ? 1 : 0, c.dissipated_energy);
    }
  }

  return fe;
}

// bond_params.csv, with a comment naming the strengths that are lower bounds.
std::string bond_params_csv(const UnitCellConfig& config, const std::vector<LevelResult>& results,
                            const std::vector<BondRow>& rows) {
  // Strengths without a peak (still rising where the curve ended, or Newton stopped) are lower
  // bounds; the table says which, so that nobody reads them as failure loads.
  std::string lower_bounds;
  for (LoadCase c : {LoadCase::kTension, LoadCase::kShear, LoadCase::kBending, LoadCase::kTwist}) {
    std::string levels;
    for (const auto& lr : results) {
      const LoadCaseResult* r = lr.find(c);
      if (r && !r->peak_found)
        levels += fmt::format("{}{:g}", levels.empty() ? "" : ", ", lr.level);
    }
    if (!levels.empty()) {
      lower_bounds +=
          fmt::format("{}{} at {} %", lower_bounds.empty() ? "" : "; ", to_string(c), levels);
    }
  }
  if (!lower_bounds.empty()) {
    lower_bounds =
        " Lower bounds, no peak reached (force still rising at the end of the curve, or "
        "Newton stopped): " +
        lower_bounds + ".";
  }
  const std::string comment = fmt::format(
      "# DEM bond parameters from the micpdem unit cell ({}), R = {:g} m, g/R = {:g}, level "
      "mapping {} (bridging fraction {:g}), cement E = {:g} Pa. Cohesions per min(R1,R2)^2, "
      "elastic_modulus = k_n / R; friction, rolling resistance and treatment days copied from "
      "{}.{}\n",
      config.file.filename().string(), config.grain_radius, config.gap_ratio,
      to_string(config.mapping.mapping), config.mapping.bridging_fraction,
      config.cement.young_modulus, config.friction_table.filename().string(), lower_bounds);
  return bond_table_csv(rows, comment);

}

// Whether every FE-derived column rises with the level.
nlohmann::json monotonic_columns(const std::vector<BondRow>& rows) {
  nlohmann::json monotonic = nlohmann::json::object();
  auto check = [&](const char* name, auto get) {
    bool rising = true;
    for (std::size_t i = 1; i < rows.size(); ++i)
      rising = rising && get(rows[i]) > get(rows[i - 1]);
    monotonic[name] = rising;
  };
  check("normal_cohesion_pa", [](const BondRow& b) { return b.normal_cohesion; });
  check("shear_cohesion_pa", [](const BondRow& b) { return b.shear_cohesion; });
  check("elastic_modulus_pa", [](const BondRow& b) { return b.elastic_modulus; });
  check("shear_stiffness_n_per_m", [](const BondRow& b) { return b.shear_stiffness; });
  check("plastic_moment_n_m", [](const BondRow& b) { return b.plastic_moment; });
  check("twist_strength_n_m", [](const BondRow& b) { return b.twist_strength; });
  check("compressive_elastic_limit_n",
        [](const BondRow& b) { return b.compressive_elastic_limit; });

  return monotonic;
}

// plot.gp and, with gnuplot, one PNG per load case (every level on it); true when drawn.
bool write_plots(const UnitCellConfig& config, const std::vector<LevelResult>& results,
                 const std::filesystem::path& out,
                 const std::function<void(const std::string&)>& warn) {
  // plot.gp names the final PNGs (a user may edit and rerun it); the run draws into .part files
  // and renames them, so that a PNG only ever appears complete.
  std::string gp =
      "# gnuplot script written by micpdem unitcell; run: gnuplot plot.gp\n"
      "set datafile separator ','\nset terminal pngcairo size 900,600\n"
      "set key left top\nset grid\n";
  for (LoadCase c : config.cases) {
    const std::string name = to_string(c);
    gp += fmt::format("set output 'curves_{}.png@PART@'\nset title '{} (grain 2 driven, {})'\n",
                      name, name, case_unit(c));
    gp += (c == LoadCase::kBending || c == LoadCase::kTwist)
              ? "set xlabel 'rotation (rad)'\nset ylabel 'moment (N m)'\n"
              : "set xlabel 'displacement (m)'\nset ylabel 'force (N)'\n";
    gp += "plot ";
    for (std::size_t i = 0; i < results.size(); ++i) {
      gp += fmt::format(
          "{}'curves.csv' using (($1=={:g} && strcol(2) eq '{}') ? $3 : 1/0):4 with linespoints "
          "title '{:g} %'",
          i ? ", " : "", results[i].level, name, results[i].level);
    }
    gp += "\n";
  }
  auto with_part = [&gp](const std::string& part) {
    std::string text = gp;
    for (std::size_t at = text.find("@PART@"); at != std::string::npos; at = text.find("@PART@")) {
      text.replace(at, 6, part);
    }
    return text;
  };
  write_file_atomically(out / "plot.gp", with_part(""));
  bool plotted = false;
  if (find_executable("gnuplot")) {
    write_file_atomically(out / "plot.gp.part", with_part(".part"));
    plotted = wait_for(start_process({"gnuplot", "plot.gp.part"}, out, "/dev/null")) == 0;
    std::filesystem::remove(out / "plot.gp.part");
    for (LoadCase c : config.cases) {
      const std::string png = "curves_" + to_string(c) + ".png";
      std::error_code ec;
      if (plotted) {
        std::filesystem::rename(out / (png + ".part"), out / png, ec);
      } else {
        std::filesystem::remove(out / (png + ".part"), ec);
      }
    }
    if (!plotted && warn) warn("gnuplot failed on plot.gp: no PNG plots written");
  } else if (warn) {
    warn("gnuplot not found: plot.gp written, no PNG plots (apt-get install gnuplot-nox)");
  }

  return plotted;
}

nlohmann::json unitcell_summary(const UnitCellConfig& config,
                                const std::vector<LevelResult>& results, double total_seconds,
                                bool plotted, const nlohmann::json& monotonic) {
  nlohmann::json summary;
  summary["version"] = kVersion;
  summary["revision"] = kGitRevision;
  summary["config"] = config.file.string();
  summary["grain_radius_m"] = config.grain_radius;
  summary["gap_ratio"] = config.gap_ratio;
  summary["coupling_offset_ratio"] = config.coupling_offset_ratio;
  summary["level_mapping"] = to_string(config.mapping.mapping);
  summary["bridging_fraction"] = config.mapping.bridging_fraction;
  summary["cement_young_modulus_pa"] = config.cement.young_modulus;
  summary["tension_softening"] = config.cement.tension_softening;
  summary["softening_integration"] = config.cement.explicit_softening ? "explicit" : "implicit";
  summary["tensile_ultimate_strain"] = config.cement.tensile_ultimate_strain;
  summary["softening_reference_length_m"] = config.cement.softening_reference_length;
  summary["softening_regularisation"] =
      config.cement.nonlocal_length > 0 ? "gradient" : "crack_band";
  summary["gradient_length_m"] = config.cement.nonlocal_length;
  summary["nonlocal_weight"] = config.cement.nonlocal_weight;
  summary["mesh"] = {{"size_max", config.mesh.size_max},
                     {"size_min", config.mesh.size_min},
                     {"neck_factor", config.mesh.neck_factor},
                     {"rim_size", config.mesh.rim_size},
                     {"growth", config.mesh.growth},
                     {"bridge_size_ratio", config.mesh.bridge_size_ratio}};
  summary["total_seconds"] = total_seconds;
  summary["plots_written"] = plotted;
  summary["monotonic_in_level"] = monotonic;
  nlohmann::json levels = nlohmann::json::array();
  for (std::size_t i = 0; i < results.size(); ++i) {
    const auto& lr = results[i];
    nlohmann::json l = {{"level_percent", lr.level},
                        {"bridge_radius_ratio", lr.bridge_radius_ratio},
                        {"cement_volume_m3", lr.cement_volume},
                        {"nodes", lr.nodes},
                        {"elements", lr.elements},
                        {"mesh_seconds", lr.mesh_seconds}};
    for (const auto& c : lr.cases) {
      l[to_string(c.load_case)] = {{"stiffness", c.stiffness},
                                   {"peak", c.peak},
                                   {"elastic_limit", c.elastic_limit},
                                   {"reached_end", c.reached_end},
                                   {"end_tangent_ratio", c.end_tangent_ratio},
                                   {"peak_found", c.peak_found},
                                   {"dissipation_controlled", c.dissipation_controlled},
                                   {"dissipated_energy_j", c.dissipated_energy},
                                   {"free_dofs", c.free_dofs},
                                   {"newton_iterations", c.newton_iterations},
                                   {"factorizations", c.factorizations},
                                   {"seconds", c.seconds}};
    }
    levels.push_back(l);
  }
  summary["levels"] = levels;
  return summary;
}

}  // namespace

void write_outputs(const UnitCellConfig& config, const std::vector<LevelResult>& results,
                   const std::filesystem::path& out, double total_seconds,
                   const std::function<void(const std::string&)>& warn) {
  std::filesystem::create_directories(out);
  write_file_atomically(out / "curves.csv", curves_csv(results));
  write_file_atomically(out / "fe_results.csv", fe_results_csv(results));
  const std::vector<BondRow> rows = bond_rows(config, results);
  write_file_atomically(out / "bond_params.csv", bond_params_csv(config, results, rows));
  const nlohmann::json monotonic = monotonic_columns(rows);
  const bool plotted = write_plots(config, results, out, warn);
  write_file_atomically(out / "summary.json",
                        unitcell_summary(config, results, total_seconds, plotted, monotonic)
                                .dump(2) +
                            "\n");
}
}  // namespace micpdem::unitcell
