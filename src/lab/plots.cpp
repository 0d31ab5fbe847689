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

// The plot clauses that draw the experiments over a stress-strain plot in % and kPa.
std::string experiment_clauses(const PlotOptions& options) {
  std::string out;
  // Experiments in black (simulations in colour), told apart by their point shapes.
  int point_type = 4;
  for (const ExperimentData& e : options.experiments) {
    point_type += 2;
    const std::string file = gnuplot_string(e.file.string());
    const std::string name = e.file.filename().string();
    if (e.kind == ExperimentData::Kind::kCurve) {
      out += fmt::format(
          ", \\\n     {} using (100*$1):($2/1000) with linespoints lc rgb 'black' pt {} ps 0.7 "
          "lw 1.5 title {}",
          file, point_type, gnuplot_string(name + " (experiment)"));
    } else {
      out +=
          fmt::format(", \\\n     {} using {}:{} with points lc rgb 'black' pt {} ps 1.6 title {}",
                      file, e.strain_column, e.stress_column, point_type + 1,
                      gnuplot_string(name + " (experimental peaks)"));
      if (e.label_column > 0) {
        out += fmt::format(
            ", \\\n     {} using {}:{}:(strcol({}).' %') with labels offset char 0,1 notitle", file,
            e.strain_column, e.stress_column, e.label_column);
      }
    }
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
  p.setup = *vars;
  const BrokenBondAxis bonds = broken_bond_axis(dir / "compression.csv");
  p.body = title_line("Unconfined compression", scenario_name(summary)) +
           "set xlabel 'axial strain [%]'\n"
           "set ylabel 'axial stress [kPa]'\n" +
           bonds.settings +
           "set grid\n"
           "set key bottom right opaque box\n"
           "plot 'compression.csv' using (100*column(c_strain)):(column(c_stress)/1000) "
           "with lines lw 2 title 'platen force / initial area', \\\n"
           "     '' using (100*column(c_strain)):(column(c_corrected)/1000) with lines dt 2 "
           "title 'area-corrected', \\\n"
           "     '' using (100*column(c_strain)):(column(c_love_weber)/1000) with lines "
           "title 'Love-Weber sigma_zz'" +
           bonds.clause + experiment_clauses(options) + "\n";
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
  p.setup = *vars;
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
           "plot 'triaxial.csv' using (100*column(c_strain)):(column(c_deviator)/1000) "
           "with lines lw 2 title 'deviator (platen - membrane)', \\\n"
           "     '' using (100*column(c_strain)):((column(c_lw_axial)-column(c_lw_lateral))/1000) "
           "with lines dt 2 title 'Love-Weber deviator'" +
           bonds.clause + experiment_clauses(options) +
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
  const auto theta = number_in(summary, test, "theta_deg");
  const auto eta = number_in(summary, test, "eta");
  if (theta && eta) what += fmt::format(" (theta = {:.1f} deg, eta = {:.3f})", *theta, *eta);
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
  }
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

}  // namespace micpdem
