#include "lab/plots.hpp"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>

#include "core/atomic_file.hpp"
#include "core/csv.hpp"
#include "core/error.hpp"
#include "core/process.hpp"
#include "lab/ensemble.hpp"
#include "micpdem/version.hpp"

namespace micpdem {

namespace {

using json = nlohmann::json;

bool is_comment_or_blank(const std::string& line) {
  const std::size_t first = line.find_first_not_of(" \t\r");
  return first == std::string::npos || line[first] == '#';
}

bool is_number(const std::string& cell) {
  if (cell.empty()) return false;
  char* end = nullptr;
  std::strtod(cell.c_str(), &end);
  return end != nullptr && *end == '\0';
}

// The header row (first non-comment line) and the number of data rows of a result CSV.
struct CsvShape {
  std::vector<std::string> header;
  std::size_t rows = 0;
};

std::optional<CsvShape> read_csv_shape(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) return std::nullopt;
  CsvShape shape;
  std::string line;
  bool have_header = false;
  while (std::getline(in, line)) {
    if (is_comment_or_blank(line)) continue;
    if (!have_header) {
      shape.header = split_csv_line(line);
      have_header = true;
    } else {
      ++shape.rows;
    }
  }
  if (!have_header) return std::nullopt;
  return shape;
}

// 1-based column number of `name` in `header`, 0 when absent.
int column_of(const std::vector<std::string>& header, const std::string& name) {
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (header[i] == name) return static_cast<int>(i) + 1;
  }
  return 0;
}

// Finds the named columns of a result CSV and writes them as gnuplot variables (one line each,
// the header name in a comment), so that the plot commands read by name and a user can re-point a
// variable. nullopt (with a warning) when the file has no data row or lacks a column.
std::optional<std::string> column_variables(
    const std::filesystem::path& file, const std::vector<std::pair<std::string, std::string>>& vars,
    PlotReport& report) {
  const std::optional<CsvShape> shape = read_csv_shape(file);
  if (!shape) {
    report.warnings.push_back(
        fmt::format("{}: cannot read a header row: not plotted", file.string()));
    return std::nullopt;
  }
  if (shape->rows == 0) {
    report.warnings.push_back(fmt::format("{}: no data rows: not plotted", file.string()));
    return std::nullopt;
  }
  std::string out;
  for (const auto& [variable, name] : vars) {
    const int column = column_of(shape->header, name);
    if (column == 0) {
      report.warnings.push_back(
          fmt::format("{}: no column '{}': not plotted", file.string(), name));
      return std::nullopt;
    }
    out += fmt::format("{} = {}  # column \"{}\"\n", variable, column, name);
  }
  return out;
}

// Whether a column holds a finite value > 0 (a log axis needs one).
bool any_positive(const std::filesystem::path& file, const std::string& name) {
  std::ifstream in(file);
  std::string line;
  int column = 0;
  while (std::getline(in, line)) {
    if (is_comment_or_blank(line)) continue;
    const std::vector<std::string> cells = split_csv_line(line);
    if (column == 0) {
      column = column_of(cells, name);
      if (column == 0) return false;
      continue;
    }
    if (static_cast<int>(cells.size()) < column) continue;
    const double v = std::strtod(cells[column - 1].c_str(), nullptr);
    if (std::isfinite(v) && v > 0) return true;
  }
  return false;
}

// The right axis with the broken-bond fraction, only when a bond broke: an unbonded sample would
// get an empty axis. `settings` come before the plot command, `clause` ends its list of curves.
struct BrokenBondAxis {
  std::string settings, clause;
};
BrokenBondAxis broken_bond_axis(const std::filesystem::path& csv) {
  if (!any_positive(csv, "broken_bond_fraction [-]")) {
    return {"unset y2tics\nunset y2label\nset ytics mirror\n", ""};
  }
  return {"set y2label 'broken bonds [%]'\nset ytics nomirror\nset y2tics\nset y2range [0:*]\n",
          ", \\\n     '' using (100*column(c_strain)):(100*column(c_broken)) axes x1y2 with lines "
          "lc rgb 'gray50' title 'broken bonds (right axis)'"};
}

std::optional<json> read_summary(const std::filesystem::path& result_dir) {
  std::ifstream in(result_dir / "summary.json");
  if (!in) return std::nullopt;
  try {
    return json::parse(in);
  } catch (const json::exception&) {
    return std::nullopt;
  }
}

std::string scenario_name(const std::optional<json>& summary) {
  if (summary && summary->contains("name") && (*summary)["name"].is_string()) {
    return (*summary)["name"].get<std::string>();
  }
  return "";
}

std::optional<double> number_in(const std::optional<json>& summary, const std::string& section,
                                const std::string& key) {
  if (!summary || !summary->contains(section)) return std::nullopt;
  const json& s = (*summary)[section];
  if (!s.is_object() || !s.contains(key) || !s[key].is_number()) return std::nullopt;
  return s[key].get<double>();
}

// The experiments over a stress-strain plot in % and kPa. They come first in the plot command,
// so that the model curves are drawn over them, and in half-transparent black with open markers,
// so that they do not hide the model. A peak table with several cementation levels (and
// confining pressures) shows only the rows of the result's level (summary.json
// cementation.level, triaxial.confining_pressure): the script tests each row against the
// variables result_level and result_confining_kpa that `setup` defines.
struct ExperimentClauses {
  std::string setup, clauses;  // clauses: each ends with ", \\\n     "
};
ExperimentClauses experiment_clauses(const PlotOptions& options, const std::optional<json>& summary,
                                     PlotReport& report) {
  ExperimentClauses out;
  std::optional<double> level, confining_kpa;
  if (summary && summary->contains("cementation") && (*summary)["cementation"].is_object()) {
    const json& l = (*summary)["cementation"].value("level", json());
    if (l.is_number()) level = l.get<double>();
  }
  if (const auto p = number_in(summary, "triaxial", "confining_pressure")) confining_kpa = *p / 1000;
  bool need_level = false, need_confining = false;
  int point_type = 4;
  for (const ExperimentData& e : options.experiments) {
    point_type += 2;
    const std::string file = gnuplot_string(e.file.string());
    const std::string name = e.file.filename().string();
    if (e.kind == ExperimentData::Kind::kCurve) {
      if (level && e.level && std::abs(*e.level - *level) > 0.5) continue;  // another level's
      out.clauses += fmt::format(
          "{} using (100*$1):($2/1000) with linespoints lc rgb '#80000000' pt {} ps 0.7 lw 1 "
          "title {}, \\\n     ",
          file, point_type, gnuplot_string(name + " (experiment)"));
      continue;
    }
    std::size_t matching = 0;
    for (std::size_t i = 0; i < e.row_levels.size(); ++i) {
      const bool by_level = e.label_column > 0 && level;
      const bool by_pressure = e.confining_column > 0 && confining_kpa;
      matching += experiment_row_matches(by_level ? e.row_levels[i] : NAN,
                                         by_pressure ? e.row_confining[i] * 1000 : NAN, level,
                                         confining_kpa ? std::optional(*confining_kpa * 1000)
                                                       : std::nullopt);
    }
    if (matching == 0) {
      report.warnings.push_back(fmt::format(
          "{}: no row at the result's cementation level {} % and confining pressure {} kPa: not "
          "drawn",
          e.file.string(), level ? fmt::format("{:g}", *level) : "-",
          confining_kpa ? fmt::format("{:g}", *confining_kpa) : "-"));
      continue;
    }
    std::string condition;
    if (e.label_column > 0 && level) {
      condition = fmt::format("abs(column({})-result_level)<=0.5", e.label_column);
      need_level = true;
    }
    if (e.confining_column > 0 && confining_kpa) {
      condition += fmt::format("{}abs(column({})-result_confining_kpa)<=0.01*result_confining_kpa",
                               condition.empty() ? "" : " && ", e.confining_column);
      need_confining = true;
    }
    const std::string x = condition.empty()
                              ? fmt::format("{}", e.strain_column)
                              : fmt::format("(({}) ? column({}) : NaN)", condition, e.strain_column);
    const std::string what = condition.empty() ? " (experimental peaks)"
                                               : " (experimental peak at this level)";
    out.clauses += fmt::format(
        "{} using {}:{} with points lc rgb '#60000000' pt {} ps 1.6 lw 1.5 title {}, \\\n     ",
        file, x, e.stress_column, point_type, gnuplot_string(name + what));
    if (e.label_column > 0) {
      out.clauses += fmt::format(
          "{} using {}:{}:(strcol({}).' %') with labels offset char 0,1 tc rgb 'gray40' notitle, "
          "\\\n     ",
          file, x, e.stress_column, e.label_column);
    }
  }
  if (need_level) {
    out.setup += fmt::format(
        "result_level = {:g}  # % (summary.json cementation.level): experiment rows at it\n",
        *level);
  }
  if (need_confining) {
    out.setup += fmt::format(
        "result_confining_kpa = {:g}  # summary.json triaxial.confining_pressure / 1000\n",
        *confining_kpa);
  }
  return out;
}

std::string title_line(const std::string& what, const std::string& name) {
  return fmt::format("set title {}\n", gnuplot_string(name.empty() ? what : what + ": " + name));
}

std::optional<PlotScript> compression_plot(const std::filesystem::path& dir,
                                           const std::optional<json>& summary,
                                           const PlotOptions& options, PlotReport& report) {
  const auto vars = column_variables(dir / "compression.csv",
                                     {{"c_strain", "axial_strain [-]"},
                                      {"c_stress", "axial_stress [Pa]"},
                                      {"c_corrected", "area_corrected_stress [Pa]"},
                                      {"c_love_weber", "love_weber_zz [Pa]"},
                                      {"c_broken", "broken_bond_fraction [-]"}},
                                     report);
  if (!vars) return std::nullopt;
  PlotScript p;
  p.stem = "compression";
  p.description = "Unconfined compression: stress and broken bonds vs axial strain";
  const ExperimentClauses lab = experiment_clauses(options, summary, report);
  p.setup = *vars + lab.setup;
  const BrokenBondAxis bonds = broken_bond_axis(dir / "compression.csv");
  p.body = title_line("Unconfined compression", scenario_name(summary)) +
           "set xlabel 'axial strain [%]'\n"
           "set ylabel 'axial stress [kPa]'\n" +
           bonds.settings +
           "set grid\n"
           "set key bottom right opaque box\n"
           "plot " + lab.clauses +
           "'compression.csv' using (100*column(c_strain)):(column(c_stress)/1000) "
           "with lines lw 2 title 'platen force / initial area', \\\n"
           "     '' using (100*column(c_strain)):(column(c_corrected)/1000) with lines dt 2 "
           "title 'area-corrected', \\\n"
           "     '' using (100*column(c_strain)):(column(c_love_weber)/1000) with lines "
           "title 'Love-Weber sigma_zz'" +
           bonds.clause + "\n";
  return p;
}

std::optional<PlotScript> triaxial_plot(const std::filesystem::path& dir,
                                        const std::optional<json>& summary,
                                        const PlotOptions& options, PlotReport& report) {
  const auto vars = column_variables(dir / "triaxial.csv",
                                     {{"c_strain", "axial_strain [-]"},
                                      {"c_volumetric", "volumetric_strain [-]"},
                                      {"c_deviator", "deviator_stress [Pa]"},
                                      {"c_lw_axial", "love_weber_zz [Pa]"},
                                      {"c_lw_lateral", "love_weber_lateral [Pa]"},
                                      {"c_broken", "broken_bond_fraction [-]"}},
                                     report);
  if (!vars) return std::nullopt;
  std::string what = "Triaxial compression";
  if (const auto p3 = number_in(summary, "triaxial", "confining_pressure")) {
    what += fmt::format(" at {:g} kPa", *p3 / 1000);
  }
  PlotScript p;
  p.stem = "triaxial";
  p.description = "Triaxial compression: deviator and volumetric strain vs axial strain";
  const ExperimentClauses lab = experiment_clauses(options, summary, report);
  p.setup = *vars + lab.setup;
  const BrokenBondAxis bonds = broken_bond_axis(dir / "triaxial.csv");
  // Both panels share the strain axis: the lower one reuses the range of the upper one.
  p.body = "set multiplot layout 2,1\n" + title_line(what, scenario_name(summary)) +
           "set xrange [*:*] writeback\n"
           "set lmargin 12\n"
           "set rmargin 10\n"
           "set xlabel 'axial strain [%]'\n"
           "set ylabel 'deviator stress [kPa]'\n" +
           bonds.settings +
           "set grid\n"
           "set key bottom right opaque box\n"
           "plot " + lab.clauses +
           "'triaxial.csv' using (100*column(c_strain)):(column(c_deviator)/1000) "
           "with lines lw 2 title 'deviator (platen - membrane)', \\\n"
           "     '' using (100*column(c_strain)):((column(c_lw_axial)-column(c_lw_lateral))/1000) "
           "with lines dt 2 title 'Love-Weber deviator'" +
           bonds.clause +
           "\n"
           "unset title\n"
           "unset y2tics\n"
           "unset y2label\n"
           "set ytics mirror\n"
           "set ylabel 'volumetric strain [%] (compression +)'\n"
           "set xrange restore\n"
           "plot 'triaxial.csv' using (100*column(c_strain)):(100*column(c_volumetric)) "
           "with lines lw 2 title 'volumetric strain'\n"
           "unset multiplot\n";
  return p;
}

std::optional<PlotScript> profile_plot(const std::filesystem::path& dir, const std::string& test,
                                       const std::optional<json>& summary, PlotReport& report) {
  const std::string file = test + "_profile.csv";
  const auto vars = column_variables(
      dir / file,
      {{"c_x", "radius [m]"}, {"c_height", "height [m]"}, {"c_fitted", "fitted_height [m]"}},
      report);
  if (!vars) return std::nullopt;
  std::string what = test == "heap" ? "Heap profile" : "Slump profile";
  // A heap is described by the cubic's theta and eta (the study's measures); a slump by its
  // repose angle, the slope of the flank that the slump test is about.
  if (test == "heap") {
    const auto theta = number_in(summary, test, "theta_deg");
    const auto eta = number_in(summary, test, "eta");
    if (theta && eta) what += fmt::format(" (theta = {:.1f} deg, eta = {:.3f})", *theta, *eta);
  } else if (const auto repose = number_in(summary, test, "repose_angle_deg")) {
    what += fmt::format(" (repose angle = {:.1f} deg)", *repose);
  }
  // A few grains roll far from the heap; show the heap, not them (to 1.5 x the fitted base).
  std::string range;
  if (const auto l = number_in(summary, test, "base_half_width"); l && *l > 0) {
    range = test == "heap" ? fmt::format("set xrange [0:{:.6g}]\n", 1500 * *l)
                           : fmt::format("set xrange [{:.6g}:{:.6g}]\n", -1500 * *l, 1500 * *l);
  }
  PlotScript p;
  p.stem = test + "_profile";
  p.description = what + ": surface points and the fitted cubic";
  p.setup = *vars;
  const std::string xlabel =
      test == "heap" ? "radius from the mould axis [mm]" : "x along the box [mm]";
  // Equal scales on both axes, so that the slopes on the page are the slopes of the heap.
  p.body = title_line(what, scenario_name(summary)) + "set size ratio -1\n" + range +
           fmt::format("set xlabel {}\n", gnuplot_string(xlabel)) +
           "set ylabel 'height above the floor [mm]'\n"
           "set grid\n"
           "set key top right opaque box\n"
           "plot '" +
           file +
           "' using (1000*column(c_x)):(1000*column(c_height)) with points pt 7 ps 0.8 "
           "title 'surface', \\\n"
           "     '' using (1000*column(c_x)):(1000*column(c_fitted)) with lines lw 2 "
           "title 'fitted cubic'\n";
  return p;
}

// The bulging profile: the radius of each height slice at the start of loading and at the end.
// triaxial_radius_profile.csv: the membrane's slices (start of shearing); damage_radius_profile.csv
// ([damage], UCS or triaxial): the median outer radius of the outer grains per slice. The title
// gives the summary's mid-height and end radius changes that condense it.
std::optional<PlotScript> radius_profile_plot(const std::filesystem::path& dir,
                                              const std::string& file,
                                              const std::optional<json>& summary,
                                              PlotReport& report) {
  const bool membrane = file == "triaxial_radius_profile.csv";
  const std::string start = membrane ? "radius_at_shear_start [m]" : "radius_at_load_start [m]";
  const auto vars = column_variables(
      dir / file,
      {{"c_height", "height_fraction [-]"}, {"c_start", start}, {"c_end", "radius_at_end [m]"}},
      report);
  if (!vars) return std::nullopt;
  std::string what = membrane ? "Bulging profile (membrane)" : "Bulging profile (outer grains)";
  std::optional<double> mid, ends;
  if (membrane) {
    mid = number_in(summary, "triaxial", "mid_height_radius_change");
    ends = number_in(summary, "triaxial", "end_radius_change");
  } else if (summary && summary->contains("damage") && (*summary)["damage"].is_object()) {
    const json final_metrics = (*summary)["damage"].value("final", json::object());
    const json m = final_metrics.value("mid_height_radial_growth", json());
    const json e = final_metrics.value("end_radial_growth", json());
    if (m.is_number() && e.is_number()) {
      mid = m.get<double>();
      ends = e.get<double>();
    }
  }
  if (mid && ends) {
    what += fmt::format(" (radius change: mid-height {:+.2f} %, ends {:+.2f} %)", 100 * *mid,
                        100 * *ends);
  }
  PlotScript p;
  p.stem = std::filesystem::path(file).stem().string();
  p.description = "Slice radius vs height at the start of loading and at the end";
  p.setup = *vars;
  // An empty slice has radius 0 (membrane) or NaN (grains): left out rather than drawn.
  p.body = title_line(what, scenario_name(summary)) +
           "set xlabel 'radius of the slice [mm]'\n"
           "set ylabel 'height / sample height [-]'\n"
           "set yrange [0:1]\n"
           "set grid\n"
           "set key top right opaque box\n"
           "plot '" + file + "' using (column(c_start) > 0 ? "
           "1000*column(c_start) : NaN):(column(c_height)) with linespoints pt 6 lw 1.5 dt 2 "
           "title '" + (membrane ? "start of shearing" : "start of loading") + "', \\\n"
           "     '' using (column(c_end) > 0 ? 1000*column(c_end) : NaN):(column(c_height)) "
           "with linespoints pt 7 lw 2 title 'end'\n";
  return p;
}

// The sample's grain size distribution by mass (grading.csv): the scenario's target grading
// (the sieve curve when the sample reads one) and what the generated packing achieved.
std::optional<PlotScript> grading_plot(const std::filesystem::path& dir,
                                       const std::optional<json>& summary, PlotReport& report) {
  const auto vars = column_variables(dir / "grading.csv",
                                     {{"c_d", "diameter [m]"},
                                      {"c_target", "target_passing [%]"},
                                      {"c_achieved", "achieved_passing [%]"}},
                                     report);
  if (!vars) return std::nullopt;
  std::string what = "Grading curve";
  const auto d50 = number_in(summary, "sample", "d50");
  const auto deviation = number_in(summary, "sample", "max_grading_deviation_percent_passing");
  if (d50 && deviation) {
    what += fmt::format(" (d50 = {:.3g} mm, within {:.2g} % passing of the target)", 1000 * *d50,
                        *deviation);
  }
  PlotScript p;
  p.stem = "grading";
  p.description = "Sample: grain size distribution by mass, target and achieved";
  p.setup = *vars;
  p.body = title_line(what, scenario_name(summary)) +
           "set xlabel 'grain diameter [mm]'\n"
           "set ylabel 'passing by mass [%]'\n"
           "set logscale x\n"
           "set autoscale xfix\n"  // the sample's sizes, not whole decades
           "set yrange [0:100]\n"
           "set grid xtics mxtics ytics\n"
           "set key top left opaque box\n"
           "plot 'grading.csv' using (1000*column(c_d)):(column(c_target)) with lines lw 2 "
           "title 'target (the scenario grading)', \\\n"
           "     '' using (1000*column(c_d)):(column(c_achieved)) with linespoints pt 7 ps 0.8 "
           "title 'achieved (generated sample)'\n";
  return p;
}

std::optional<PlotScript> history_plot(const std::filesystem::path& dir,
                                       const std::optional<json>& summary, PlotReport& report) {
  const auto vars = column_variables(dir / "history.csv",
                                     {{"c_time", "time [s]"},
                                      {"c_kinetic", "kinetic_energy [J]"},
                                      {"c_unbalanced", "unbalanced_force_ratio [-]"}},
                                     report);
  if (!vars) return std::nullopt;
  PlotScript p;
  p.stem = "history";
  p.description = "Kinetic energy and unbalanced-force ratio vs time";
  p.setup = *vars;
  // Zeros (a system at rest) and NaN (no contacts yet) cannot be drawn on a log scale: gnuplot
  // leaves those points out, and fails on a curve without any point, so such a curve is dropped.
  const bool kinetic = any_positive(dir / "history.csv", "kinetic_energy [J]");
  const bool unbalanced = any_positive(dir / "history.csv", "unbalanced_force_ratio [-]");
  if (!kinetic && !unbalanced) {
    report.warnings.push_back(
        fmt::format("{}: no positive kinetic energy or unbalanced-force ratio: not plotted",
                    (dir / "history.csv").string()));
    return std::nullopt;
  }
  std::string curves;
  if (kinetic) {
    curves +=
        "'history.csv' using (column(c_time)):(column(c_kinetic)) with lines lw 2 "
        "title 'kinetic energy (left axis)'";
  }
  if (unbalanced) {
    curves += std::string(kinetic ? ", \\\n     " : "") +
              "'history.csv' using (column(c_time)):(column(c_unbalanced)) axes x1y2 with lines "
              "title 'unbalanced force ratio (right axis)'";
  }
  p.body = title_line("Run history", scenario_name(summary)) +
           "set xlabel 'time [s]'\n"
           "set ylabel 'kinetic energy [J]'\n"
           "set y2label 'unbalanced force ratio [-]'\n"
           "set logscale y\n"
           "set logscale y2\n"
           "set format y '%.0e'\n"
           "set format y2 '%.0e'\n"
           "set ytics nomirror\n"
           "set y2tics\n"
           "set grid\n"
           "set key top right\n"
           "plot " +
           curves + "\n";
  return p;
}

}  // namespace

std::string gnuplot_string(const std::string& text) {
  std::string out = "'";
  for (char c : text) {
    if (c == '\'') out += '\'';
    out += c;
  }
  return out + "'";
}

ExperimentData read_experiment(const std::filesystem::path& file) {
  const std::string valid =
      "must be a CSV of axial strain [-], stress [Pa] rows ('#' comments allowed), or a table "
      "with the columns peak_stress_kpa and strain_at_peak_percent";
  std::ifstream in(file);
  if (!in) throw InputError(fmt::format("{}: experiment file not found: {}", file.string(), valid));
  ExperimentData e;
  e.file = std::filesystem::absolute(file).lexically_normal();
  std::string line;
  bool first = true;
  std::size_t line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    if (is_comment_or_blank(line)) continue;
    const std::vector<std::string> cells = split_csv_line(line);
    if (first) {
      first = false;
      const int stress = column_of(cells, "peak_stress_kpa");
      const int strain = column_of(cells, "strain_at_peak_percent");
      if (stress > 0 && strain > 0) {
        e.kind = ExperimentData::Kind::kPeaks;
        e.stress_column = stress;
        e.strain_column = strain;
        e.label_column = column_of(cells, "cementation_percent");
        e.confining_column = column_of(cells, "confining_kpa");
        e.has_header = true;
        continue;
      }
      if (cells.size() < 2 || !is_number(cells[0]) || !is_number(cells[1])) {
        e.has_header = true;
        continue;
      }
    }
    const auto cell_ok = [&](int column) {
      return static_cast<int>(cells.size()) >= column && is_number(cells[column - 1]);
    };
    if (!cell_ok(e.strain_column) || !cell_ok(e.stress_column)) {
      throw InputError(fmt::format("{}:{}: row '{}' is not numeric in columns {} and {}: {}",
                                   file.string(), line_number, line, e.strain_column,
                                   e.stress_column, valid));
    }
    ++e.rows;
    if (e.kind == ExperimentData::Kind::kPeaks) {
      const auto value = [&](int column) {
        return column > 0 && cell_ok(column) ? std::strtod(cells[column - 1].c_str(), nullptr)
                                              : NAN;
      };
      e.row_levels.push_back(value(e.label_column));
      e.row_confining.push_back(value(e.confining_column));
    }
  }
  if (e.kind == ExperimentData::Kind::kCurve) e.level = curve_file_level(file);
  if (e.rows == 0) {
    throw InputError(fmt::format("{}: no data rows: {}", file.string(), valid));
  }
  return e;
}

std::string gnuplot_script_text(const PlotScript& plot, const PlotOptions& options) {
  std::string formats = options.svg ? "png svg" : "png";
  std::string out = fmt::format(
      "# {}\n"
      "# Written by micpdem {} ({}). Edit and run again in this folder: gnuplot {}.gp\n"
      "# (writes {}.png{}). Quantities in the CSV files are SI; the axes show kPa, %, mm.\n"
      "if (!exists(\"output_stem\")) output_stem = {}\n"
      "set datafile separator comma\n",
      plot.description, kVersion, kGitRevision, plot.stem, plot.stem,
      options.svg ? fmt::format(" and {}.svg", plot.stem) : "", gnuplot_string(plot.stem));
  out += plot.setup;
  out += fmt::format(
      "do for [format in \"{}\"] {{\n"
      "if (format eq \"png\") {{ set terminal pngcairo size {},{} noenhanced font \",11\" }}\n"
      "if (format eq \"svg\") {{ set terminal svg size {},{} dynamic noenhanced font \",11\" }}\n"
      "set output output_stem.\".\".format\n",
      formats, options.width, options.height, options.width, options.height);
  out += plot.body;
  out += "unset output\n}\n";
  return out;
}

void render_plot(const std::filesystem::path& folder, const PlotScript& plot,
                 const PlotOptions& options, PlotReport& report) {
  const std::filesystem::path script = folder / (plot.stem + ".gp");
  write_file_atomically(script, gnuplot_script_text(plot, options));
  report.scripts.push_back(script);
  const std::optional<std::filesystem::path> gnuplot = find_executable(options.gnuplot);
  if (!gnuplot) {
    report.gnuplot_missing = true;
    return;
  }
  // Images go to hidden temporary names first and are renamed when gnuplot has finished, so a
  // reader never sees half a PNG.
  const std::string partial = "." + plot.stem + ".partial";
  const std::filesystem::path log = folder / ("." + plot.stem + ".gnuplot.log");
  std::vector<std::string> formats = {"png"};
  if (options.svg) formats.push_back("svg");
  int code = 0;
  try {
    code = wait_for(
        start_process({gnuplot->string(), "-e", "output_stem='" + partial + "'", plot.stem + ".gp"},
                      folder, log));
  } catch (const std::exception& e) {
    report.warnings.push_back(fmt::format("{}: cannot run gnuplot: {}", script.string(), e.what()));
    return;
  }
  std::string last_line;
  {
    std::ifstream in(log);
    std::string line;
    while (std::getline(in, line)) {
      if (!is_comment_or_blank(line)) last_line = line;
    }
  }
  std::error_code ec;
  std::filesystem::remove(log, ec);
  for (const std::string& format : formats) {
    const std::filesystem::path made = folder / (partial + "." + format);
    const std::filesystem::path image = folder / (plot.stem + "." + format);
    if (code == 0 && std::filesystem::is_regular_file(made) &&
        std::filesystem::file_size(made) > 0) {
      std::filesystem::rename(made, image);
      report.images.push_back(image);
    } else {
      std::filesystem::remove(made, ec);
    }
  }
  if (code != 0) {
    report.warnings.push_back(
        fmt::format("gnuplot failed on {} (exit code {}): {}", script.string(), code, last_line));
  }
}

std::vector<PlotScript> result_plot_scripts(const std::filesystem::path& result_dir,
                                            const PlotOptions& options, PlotReport& report) {
  const std::optional<json> summary = read_summary(result_dir);
  std::vector<PlotScript> plots;
  const auto add = [&](std::optional<PlotScript> p) {
    if (p) plots.push_back(std::move(*p));
  };
  const auto exists = [&](const char* name) {
    return std::filesystem::is_regular_file(result_dir / name);
  };
  if (exists("compression.csv")) add(compression_plot(result_dir, summary, options, report));
  if (exists("triaxial.csv")) add(triaxial_plot(result_dir, summary, options, report));
  if (exists("heap_profile.csv")) add(profile_plot(result_dir, "heap", summary, report));
  if (exists("slump_profile.csv")) add(profile_plot(result_dir, "slump", summary, report));
  for (const char* file : {"triaxial_radius_profile.csv", "damage_radius_profile.csv"}) {
    if (exists(file)) add(radius_profile_plot(result_dir, file, summary, report));
  }
  if (exists("grading.csv")) add(grading_plot(result_dir, summary, report));
  if (exists("history.csv")) add(history_plot(result_dir, summary, report));
  return plots;
}

PlotReport write_result_plots(const std::filesystem::path& result_dir, const PlotOptions& options) {
  PlotReport report;
  for (const PlotScript& p : result_plot_scripts(result_dir, options, report)) {
    render_plot(result_dir, p, options, report);
  }
  if (report.gnuplot_missing) {
    report.warnings.push_back(
        fmt::format("gnuplot not found ('{}'; Debian package gnuplot-nox): wrote {} plot "
                    "script(s) in {} but no images; run them there with gnuplot",
                    options.gnuplot, report.scripts.size(), result_dir.string()));
  }
  return report;
}

namespace {

const char* kBandColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b"};

// One plot of the bands of `ensembles` for one curve: seed_band_STEM.csv (one block per ensemble,
// blocks apart by two blank lines, so gnuplot's `index` picks them) and its script.
std::optional<PlotScript> seed_band_plot(const std::filesystem::path& folder,
                                         const std::vector<Ensemble>& ensembles,
                                         const EnsembleCurve& curve, const PlotOptions& options,
                                         PlotReport& report) {
  std::string csv = fmt::format(
      "# Seed bands of {} ({} vs {}, SI units): the runs of each ensemble resampled on the {} "
      "range every run reached; mean, sample standard deviation, min, max over the runs\n"
      "# columns: {} [SI], mean, sd, min, max\n",
      curve.file, curve.y_column, curve.x_column, curve.x_column, curve.x_column);
  std::string clauses;
  std::size_t block = 0;
  std::optional<json> first_summary;
  for (std::size_t k = 0; k < ensembles.size(); ++k) {
    const Ensemble& e = ensembles[k];
    std::vector<XYCurve> curves;
    for (const std::filesystem::path& run : e.runs) {
      if (auto c = read_xy_columns(run / curve.file, curve.x_column, curve.y_column)) {
        curves.push_back(std::move(*c));
      }
    }
    if (curves.size() < 2 || curves.size() != e.runs.size()) continue;
    const CurveBand band = curve_band(curves);
    if (band.x.empty()) continue;
    if (!first_summary) first_summary = read_summary(e.runs.front());
    std::string seeds;
    for (std::int64_t seed : e.seeds) seeds += (seeds.empty() ? "" : " ") + std::to_string(seed);
    csv += fmt::format("{}# ensemble {}: {} (seeds {})\n", block ? "\n\n" : "", block, e.label,
                       seeds);
    for (std::size_t i = 0; i < band.x.size(); ++i) {
      csv += fmt::format("{:.9g},{:.9g},{:.9g},{:.9g},{:.9g}\n", band.x[i], band.mean[i],
                         std::isfinite(band.sd[i]) ? band.sd[i] : 0.0, band.min[i], band.max[i]);
    }
    const std::string colour = kBandColours[block % 6];
    const std::string x = fmt::format("({:g}*$1)", curve.x_scale);
    const auto y = [&](int column) { return fmt::format("({:g}*${})", curve.y_scale, column); };
    clauses += fmt::format(
        "{}'seed_band_{}.csv' index {} using {}:{}:{} with filledcurves fc rgb '{}' fs "
        "transparent solid 0.25 noborder title {}, \\\n"
        "     '' index {} using {}:{} with lines lw 2.5 lc rgb '{}' title {}",
        block ? ", \\\n     " : "", curve.stem, block, x, y(4), y(5), colour,
        gnuplot_string(fmt::format("{}: min-max of {} seeds", e.label, curves.size())), block, x,
        y(2), colour, gnuplot_string(e.label + ": mean"));
    ++block;
  }
  if (block == 0) return std::nullopt;
  write_file_atomically(folder / ("seed_band_" + curve.stem + ".csv"), csv);
  PlotScript p;
  p.stem = "seed_band_" + curve.stem;
  p.description = "Seed band of " + curve.title + ": mean and min-max envelope over the seeds";
  ExperimentClauses lab;
  if (curve.stress) lab = experiment_clauses(options, first_summary, report);
  p.setup = lab.setup;
  const bool profile = curve.stem == "heap" || curve.stem == "slump";
  p.body = fmt::format("set title {}\n", gnuplot_string("Seed band: " + curve.title +
                                                          " (mean, shaded: min-max over the seeds)")) +
           (profile ? "set size ratio -1\n" : "") +
           fmt::format("set xlabel {}\nset ylabel {}\n", gnuplot_string(curve.x_label),
                       gnuplot_string(curve.y_label)) +
           "set grid\nset key bottom right opaque box\nplot " + lab.clauses + clauses + "\n";
  return p;
}

}  // namespace

PlotReport write_seed_band_plots(const std::filesystem::path& folder, const PlotOptions& options) {
  PlotReport report;
  // A sweep draws all its ensembles in one plot per curve, in the sweep folder; a calibration one
  // plot per experiment, in best/EXPERIMENT/ next to its seed runs.
  std::vector<std::pair<std::filesystem::path, std::vector<Ensemble>>> plots;
  if (std::filesystem::is_regular_file(folder / "sweep.json")) {
    std::vector<Ensemble> e = sweep_seed_ensembles(folder);
    if (!e.empty()) plots.emplace_back(folder, std::move(e));
  } else if (std::filesystem::is_regular_file(folder / "calibration.json")) {
    for (Ensemble& e : calibration_seed_ensembles(folder)) {
      const std::filesystem::path where = e.runs.front().parent_path();
      plots.emplace_back(where, std::vector<Ensemble>{std::move(e)});
    }
  }
  for (const auto& [where, ensembles] : plots) {
    for (const EnsembleCurve& curve : ensemble_curves()) {
      if (auto p = seed_band_plot(where, ensembles, curve, options, report)) {
        render_plot(where, *p, options, report);
      }
    }
  }
  if (report.gnuplot_missing) {
    report.warnings.push_back(
        fmt::format("gnuplot not found ('{}'; Debian package gnuplot-nox): wrote {} seed band "
                    "script(s) but no images",
                    options.gnuplot, report.scripts.size()));
  }
  return report;
}

}  // namespace micpdem
