#include "report/html_report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <ctime>
#include <fstream>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <sstream>

#include "core/csv.hpp"
#include "core/error.hpp"
#include "micpdem/version.hpp"
#include "lab/ensemble.hpp"
#include "report/svg_plot.hpp"

namespace micpdem {

namespace {

using json = nlohmann::json;
namespace fs = std::filesystem;

const char* kColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b"};

// A CSV by column name (units in brackets dropped), numbers only; '#' lines skipped.
struct Table {
  std::vector<std::string> names;
  std::vector<std::vector<double>> columns;
  std::vector<std::vector<std::string>> text;  // the raw cells, by row
  const std::vector<double>* column(const std::string& name) const {
    for (std::size_t i = 0; i < names.size(); ++i) {
      if (names[i] == name) return &columns[i];
    }
    return nullptr;
  }
};

std::optional<Table> read_table(const fs::path& file) {
  std::ifstream in(file);
  if (!in) return std::nullopt;
  Table t;
  std::string line;
  bool header = false;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> cells = split_csv_line(line);
    if (!header) {
      header = true;
      char* end = nullptr;
      std::strtod(cells[0].c_str(), &end);
      const bool numeric = end != cells[0].c_str() && *end == '\0';
      for (std::size_t i = 0; i < cells.size(); ++i) {
        std::string c = numeric ? fmt::format("column_{}", i + 1) : cells[i];
        const auto bracket = c.find(" [");
        if (bracket != std::string::npos) c = c.substr(0, bracket);
        t.names.push_back(c);
      }
      t.columns.resize(t.names.size());
      if (!numeric) continue;
    }
    if (cells.size() != t.names.size()) continue;
    for (std::size_t i = 0; i < cells.size(); ++i) {
      char* end = nullptr;
      const double v = std::strtod(cells[i].c_str(), &end);
      t.columns[i].push_back(end != cells[i].c_str() ? v : NAN);
    }
    t.text.push_back(cells);
  }
  if (!header) return std::nullopt;
  return t;
}

std::optional<json> read_json(const fs::path& file) {
  std::ifstream in(file);
  if (!in) return std::nullopt;
  try {
    return json::parse(in);
  } catch (const json::exception&) {
    return std::nullopt;
  }
}

std::string esc(const std::string& s) { return html_escape(s); }

std::string number(double v) {
  if (!std::isfinite(v)) return "-";
  if (v == 0) return "0";
  const double a = std::abs(v);
  if (a >= 1e6 || a < 1e-3) return fmt::format("{:.4g}", v);
  return fmt::format("{:.5g}", v);
}

std::string json_text(const json& v) {
  if (v.is_null()) return "-";
  if (v.is_string()) return v.get<std::string>();
  if (v.is_boolean()) return v.get<bool>() ? "yes" : "no";
  if (v.is_number()) return number(v.get<double>());
  return v.dump();
}

std::string relative_error(double model, double measured) {
  if (!std::isfinite(model) || !std::isfinite(measured) || measured == 0) return "-";
  return fmt::format("{:+.1f} %", 100.0 * (model - measured) / measured);
}

// The laboratory data given with --experiment (or written by calibrate next to a best run).
struct LabData {
  enum class Kind { kCurve, kPeaks, kHeap };
  Kind kind = Kind::kCurve;
  fs::path file;
  Table table;
  std::optional<double> curve_level;  // a curve's "# cementation_percent = L" comment
};

LabData read_lab_data(const fs::path& file) {
  const std::optional<Table> t = read_table(file);
  if (!t || t->names.size() < 2 || t->columns.front().empty()) {
    throw InputError(fmt::format(
        "--experiment {}: not found or no data row (give a CSV: a curve of two numeric columns, "
        "a table with peak_stress_kpa and strain_at_peak_percent, or one with exp_theta_deg and "
        "exp_eta)",
        file.string()));
  }
  LabData d;
  d.file = file;
  d.table = *t;
  if (t->column("peak_stress_kpa")) {
    d.kind = LabData::Kind::kPeaks;
  } else if (t->column("exp_theta_deg")) {
    d.kind = LabData::Kind::kHeap;
  } else {
    d.curve_level = curve_file_level(file);
  }
  return d;
}

// What the laboratory data is matched against: the result's cementation level (%) and confining
// pressure (Pa), when it has them (summary.json cementation.level, triaxial.confining_pressure).
struct Match {
  std::optional<double> level, confining;
};

Match match_of(const json& summary) {
  Match m;
  if (summary.contains("cementation") && summary["cementation"].is_object()) {
    const json& l = summary["cementation"].value("level", json());
    if (l.is_number()) m.level = l.get<double>();
  }
  if (summary.contains("triaxial") && summary["triaxial"].is_object()) {
    const json& p = summary["triaxial"].value("confining_pressure", json());
    if (p.is_number()) m.confining = p.get<double>();
  }
  return m;
}

// The rows of a peak table that belong to the result: a table of several levels (and confining
// pressures) contributes only the rows at the result's.
std::vector<std::size_t> matching_rows(const LabData& d, const Match& m) {
  std::vector<std::size_t> rows;
  const auto* level = d.table.column("cementation_percent");
  const auto* confining = d.table.column("confining_kpa");
  for (std::size_t i = 0; i < d.table.columns.front().size(); ++i) {
    if (experiment_row_matches(level ? (*level)[i] : NAN, confining ? 1e3 * (*confining)[i] : NAN,
                               m.level, m.confining)) {
      rows.push_back(i);
    }
  }
  return rows;
}

std::string row_name(const LabData& d, std::size_t i) {
  const auto* level = d.table.column("cementation_percent");
  const auto* confining = d.table.column("confining_kpa");
  std::string name = level ? fmt::format("{} % cementation", number((*level)[i]))
                           : fmt::format("row {}", i + 1);
  if (confining) name += fmt::format(", {} kPa", number((*confining)[i]));
  return d.file.filename().string() + ", " + name;
}

class Page {
 public:
  std::string body, toc;
  std::vector<std::string> warnings;
  int plots = 0, sections = 0;

  std::string anchor() { return fmt::format("s{}", ++sections); }

  void plot(const SvgPlot& p) {
    const std::string svg = svg_plot(p);
    if (svg.empty()) return;
    ++plots;
    body += "<figure>" + svg + "</figure>\n";
  }

  void table(const std::vector<std::string>& header,
             const std::vector<std::vector<std::string>>& rows, const std::string& caption = "") {
    body += "<table>";
    if (!caption.empty()) body += "<caption>" + esc(caption) + "</caption>";
    body += "<tr>";
    for (const std::string& h : header) body += "<th>" + esc(h) + "</th>";
    body += "</tr>\n";
    for (const auto& r : rows) {
      body += "<tr>";
      for (const std::string& c : r) body += "<td>" + esc(c) + "</td>";
      body += "</tr>\n";
    }
    body += "</table>\n";
  }
};

// Flattens a JSON object into (dotted key, value text) rows.
void flatten(const json& j, const std::string& prefix,
             std::vector<std::vector<std::string>>& rows) {
  if (j.is_object()) {
    for (const auto& [k, v] : j.items()) flatten(v, prefix.empty() ? k : prefix + "." + k, rows);
  } else if (j.is_array() && !j.empty() && j.front().is_object()) {
    for (std::size_t i = 0; i < j.size(); ++i) {
      const std::string name = j[i].contains("name") && j[i]["name"].is_string()
                                   ? j[i]["name"].get<std::string>()
                                   : std::to_string(i);
      flatten(j[i], prefix + "." + name, rows);
    }
  } else {
    rows.push_back({prefix, json_text(j)});
  }
}

// The laboratory data over a stress-strain plot: only what matches the result (a curve of
// another level, the rows of other levels of a peak table are left out), put before the model's
// series so that the model is drawn on top, half transparent with open markers.
void add_lab_curves(SvgPlot& plot, const std::vector<LabData>& lab, const Match& match) {
  std::vector<PlotSeries> under;
  int colour = 1;
  for (const LabData& d : lab) {
    PlotSeries s;
    s.points = true;
    s.hollow = true;
    s.opacity = 0.6;
    s.colour = kColours[colour++ % 6];
    if (d.kind == LabData::Kind::kCurve) {
      if (match.level && d.curve_level && std::abs(*d.curve_level - *match.level) > 0.5) continue;
      s.label = "lab: " + d.file.filename().string();
      s.x = d.table.columns[0];
      s.y = d.table.columns[1];
    } else if (d.kind == LabData::Kind::kPeaks) {
      const std::vector<std::size_t> rows = matching_rows(d, match);
      if (rows.empty()) continue;
      const auto* strain = d.table.column("strain_at_peak_percent");
      const auto* peak = d.table.column("peak_stress_kpa");
      for (std::size_t i : rows) {
        s.x.push_back(strain ? (*strain)[i] / 100.0 : NAN);
        s.y.push_back((*peak)[i] * 1000.0);
      }
      s.label = (rows.size() == 1 ? "lab peak: " : "lab peaks: ") +
                (rows.size() == 1 ? row_name(d, rows.front()) : d.file.filename().string());
    } else {
      continue;
    }
    under.push_back(std::move(s));
  }
  plot.series.insert(plot.series.begin(), under.begin(), under.end());
}

// Measured curves that calibrate wrote next to a best run (measured_TARGET.csv: x, y in the
// result's units).
std::vector<LabData> folder_lab_curves(const fs::path& folder) {
  std::vector<LabData> out;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(folder, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("measured_", 0) == 0 && entry.path().extension() == ".csv") {
      try {
        out.push_back(read_lab_data(entry.path()));
      } catch (const InputError&) {
      }
    }
  }
  std::sort(out.begin(), out.end(), [](const LabData& a, const LabData& b) { return a.file < b.file; });
  return out;
}

// A model quantity (summary.json section.key): one run's value (n = 1) or a seed ensemble's
// statistics; nullopt when the result does not have it.
using ModelValue = std::function<std::optional<Statistics>(const std::string&, const std::string&)>;

ModelValue single_run(const json& summary) {
  return [&summary](const std::string& section,
                    const std::string& key) -> std::optional<Statistics> {
    if (!summary.contains(section) || !summary[section].is_object()) return std::nullopt;
    const json& v = summary[section].value(key, json());
    if (!v.is_number()) return std::nullopt;
    return statistics_of({v.get<double>()});
  };
}

std::string model_text(const Statistics& s, double scale) {
  if (s.n > 1) {
    return fmt::format("{} ± {} ({} seeds)", number(scale * s.mean), number(scale * s.sd), s.n);
  }
  return number(scale * s.mean);
}

// Model vs experiment: peak tables (the rows at the result's level) against compression and
// triaxial peaks, heap tables against heap and slump theta and eta.
std::vector<std::vector<std::string>> comparison_rows(const std::vector<LabData>& lab,
                                                      const ModelValue& model, const Match& match,
                                                      std::vector<std::string>& notes) {
  std::vector<std::vector<std::string>> rows;
  const auto compare = [&](const std::string& quantity, const std::optional<Statistics>& m,
                           double scale, double measured, const std::string& spread,
                           const std::string& source) {
    if (!m) return;
    rows.push_back({quantity, model_text(*m, scale), number(measured), spread,
                    relative_error(scale * m->mean, measured), source});
  };
  for (const LabData& d : lab) {
    if (d.kind == LabData::Kind::kPeaks) {
      const bool ucs = model("compression", "peak_stress").has_value();
      const bool triaxial = model("triaxial", "peak_deviator").has_value();
      if (!ucs && !triaxial) continue;
      const std::vector<std::size_t> matching = matching_rows(d, match);
      if (matching.empty()) {
        notes.push_back(fmt::format(
            "{}: no row at this result's cementation level ({} %){}: nothing compared",
            d.file.filename().string(), match.level ? number(*match.level) : "-",
            match.confining ? fmt::format(" and confining pressure {} kPa",
                                          number(*match.confining / 1e3))
                            : ""));
      }
      const auto* peak = d.table.column("peak_stress_kpa");
      const auto* strain = d.table.column("strain_at_peak_percent");
      for (std::size_t i : matching) {
        if (ucs) {
          compare("peak stress [kPa]", model("compression", "peak_stress"), 1e-3, (*peak)[i], "-",
                  row_name(d, i));
          if (strain) {
            compare("strain at peak [%]", model("compression", "strain_at_peak"), 100,
                    (*strain)[i], "-", row_name(d, i));
          }
        }
        if (triaxial) {
          compare("peak deviator [kPa]", model("triaxial", "peak_deviator"), 1e-3, (*peak)[i],
                  "-", row_name(d, i));
          if (strain) {
            compare("strain at peak [%]", model("triaxial", "axial_strain_at_peak"), 100,
                    (*strain)[i], "-", row_name(d, i));
          }
        }
      }
    } else if (d.kind == LabData::Kind::kHeap) {
      const auto* theta = d.table.column("exp_theta_deg");
      const auto* theta_pm = d.table.column("exp_theta_pm");
      const auto* eta = d.table.column("exp_eta");
      const auto* eta_pm = d.table.column("exp_eta_pm");
      const auto* days = d.table.column("treatment_days");
      for (const std::string test : {"heap", "slump"}) {
        if (!model(test, "theta_deg")) continue;
        for (std::size_t i = 0; i < theta->size(); ++i) {
          const std::string row = days ? fmt::format("{} treatment days", number((*days)[i]))
                                       : fmt::format("row {}", i + 1);
          compare(test + " theta [deg]", model(test, "theta_deg"), 1, (*theta)[i],
                  theta_pm ? number((*theta_pm)[i]) : "-", d.file.filename().string() + ", " + row);
          if (eta) {
            compare(test + " eta", model(test, "eta"), 1, (*eta)[i],
                    eta_pm ? number((*eta_pm)[i]) : "-", d.file.filename().string() + ", " + row);
          }
        }
      }
    }
  }
  return rows;
}

void comparison_table(Page& page, const std::vector<std::vector<std::string>>& rows,
                      const std::vector<std::string>& notes, bool ensemble) {
  if (!rows.empty()) {
    page.table({"quantity", ensemble ? "model (mean ± sd over the seeds)" : "model", "experiment",
                "experimental spread", "relative error", "experiment"},
               rows, "Model vs experiment");
  }
  for (const std::string& n : notes) page.body += "<p class=\"note\">" + esc(n) + "</p>\n";
}

// The title of a heap or slump profile: a heap by the cubic's theta and eta (the study's
// measures), a slump by its repose angle, the slope of the flank the slump test is about.
std::string profile_title(const std::string& test, const ModelValue& model) {
  if (test == "heap") {
    const auto theta = model("heap", "theta_deg");
    const auto eta = model("heap", "eta");
    if (theta && eta) {
      return fmt::format("heap profile (theta = {} deg, eta = {})", model_text(*theta, 1),
                         model_text(*eta, 1));
    }
    return "heap profile";
  }
  if (const auto repose = model("slump", "repose_angle_deg")) {
    return fmt::format("slump profile (repose angle = {} deg)", model_text(*repose, 1));
  }
  return "slump profile";
}

// The run's manifest table.
void manifest_table(Page& page, const json& summary) {
  std::vector<std::vector<std::string>> manifest;
  for (const char* key : {"name", "status", "stop_reason", "version", "git_revision", "seed",
                          "threads", "steps", "simulated_time", "particles", "wall_seconds",
                          "scenario"}) {
    if (summary.contains(key)) manifest.push_back({key, json_text(summary[key])});
  }
  if (summary.contains("cementation") && summary["cementation"].is_object()) {
    const json& c = summary["cementation"];
    manifest.push_back({"cementation", json_text(c.value("model", json())) +
                                           (c.value("level", json()).is_number()
                                                ? ", level " + json_text(c["level"]) + " %"
                                                : std::string())});
  }
  if (summary.contains("error")) manifest.push_back({"error", json_text(summary["error"])});
  page.table({"run", "value"}, manifest, "Run manifest");

}

// The UCS and triaxial stress-strain curves with the laboratory curves that match the run.
void stress_strain_plots(Page& page, const fs::path& folder, const std::vector<LabData>& lab,
                         const Match& match, const std::string& title) {
  // Compression (UCS).
  if (const auto t = read_table(folder / "compression.csv"); t && t->column("axial_strain")) {
    SvgPlot p;
    p.title = title + ": unconfined compression";
    p.x_label = "axial strain [%]";
    p.y_label = "axial stress [kPa]";
    p.x_scale = 100;
    p.y_scale = 1e-3;
    p.series.push_back({"model", *t->column("axial_strain"), *t->column("axial_stress")});
    add_lab_curves(p, lab, match);
    page.plot(p);
  }
  // Triaxial.
  if (const auto t = read_table(folder / "triaxial.csv"); t && t->column("axial_strain")) {
    SvgPlot p;
    p.title = title + ": triaxial deviator";
    p.x_label = "axial strain [%]";
    p.y_label = "deviator stress [kPa]";
    p.x_scale = 100;
    p.y_scale = 1e-3;
    p.series.push_back({"model", *t->column("axial_strain"), *t->column("deviator_stress")});
    add_lab_curves(p, lab, match);
    page.plot(p);
    if (t->column("volumetric_strain")) {
      SvgPlot v;
      v.title = title + ": volumetric strain";
      v.x_label = "axial strain [%]";
      v.y_label = "volumetric strain [%] (compression > 0)";
      v.x_scale = 100;
      v.y_scale = 100;
      v.series.push_back({"model", *t->column("axial_strain"), *t->column("volumetric_strain")});
      page.plot(v);
    }
  }
}

// The bulging profile: slice radii against height at the start of loading and at the end
// (the membrane's slices of a triaxial; the outer grains' of a [damage] run).
void bulging_plots(Page& page, const fs::path& folder, const json& summary,
                   const ModelValue& model, const std::string& title) {
  for (const bool membrane : {true, false}) {
    const auto t = read_table(folder / (membrane ? "triaxial_radius_profile.csv"
                                                 : "damage_radius_profile.csv"));
    const std::string start = membrane ? "radius_at_shear_start" : "radius_at_load_start";
    if (!t || !t->column("height_fraction") || !t->column("radius_at_end")) continue;
    SvgPlot p;
    p.title = title + (membrane ? ": bulging profile (membrane)" : ": bulging profile (outer grains)");
    std::optional<Statistics> mid, ends;
    if (membrane) {
      mid = model("triaxial", "mid_height_radius_change");
      ends = model("triaxial", "end_radius_change");
    } else if (summary.contains("damage") && summary["damage"].is_object()) {
      const json f = summary["damage"].value("final", json::object());
      if (f.value("mid_height_radial_growth", json()).is_number() &&
          f.value("end_radial_growth", json()).is_number()) {
        mid = statistics_of({f["mid_height_radial_growth"].get<double>()});
        ends = statistics_of({f["end_radial_growth"].get<double>()});
      }
    }
    if (mid && ends) {
      p.title += fmt::format(" (radius change: mid-height {:+.2f} %, ends {:+.2f} %)",
                             100 * mid->mean, 100 * ends->mean);
    }
    p.x_label = "radius of the slice [mm]";
    p.y_label = "height / sample height [-]";
    p.x_scale = 1e3;
    // An empty slice has radius 0 or NaN: left out.
    const auto positive = [](std::vector<double> r) {
      for (double& v : r) v = v > 0 ? v : NAN;
      return r;
    };
    if (t->column(start)) {
      PlotSeries s0{membrane ? "start of shearing" : "start of loading",
                    positive(*t->column(start)), *t->column("height_fraction"), kColours[3]};
      s0.dashed = true;
      p.series.push_back(s0);
    }
    p.series.push_back({"end", positive(*t->column("radius_at_end")),
                        *t->column("height_fraction"), kColours[2]});
    page.plot(p);
  }
}

// Heap and slump profiles.
void profile_plots(Page& page, const fs::path& folder, const ModelValue& model,
                   const std::string& title) {
  for (const std::string test : {"heap", "slump"}) {
    const auto t = read_table(folder / (test + "_profile.csv"));
    if (!t || !t->column("radius")) continue;
    SvgPlot p;
    p.title = title + ": " + profile_title(test, model);
    p.x_label = test == "heap" ? "radius [mm]" : "x along the box [mm]";
    p.y_label = "height [mm]";
    p.x_scale = 1e3;
    p.y_scale = 1e3;
    PlotSeries surface{"surface (measured on the grains)", *t->column("radius"),
                       *t->column("height")};
    surface.points = true;
    p.series.push_back(surface);
    if (t->column("fitted_height")) {
      p.series.push_back({"fitted cubic", *t->column("radius"), *t->column("fitted_height"),
                          kColours[1]});
    }
    page.plot(p);
  }
}

// The grading: the scenario's target grain size distribution and the generated sample's.
void grading_plot(Page& page, const fs::path& folder, const std::string& title) {
  if (const auto t = read_table(folder / "grading.csv");
      t && t->column("diameter") && t->column("achieved_passing")) {
    SvgPlot p;
    p.title = title + ": grading (passing by mass)";
    p.x_label = "grain diameter [mm]";
    p.y_label = "passing by mass [%]";
    p.x_scale = 1e3;
    if (t->column("target_passing")) {
      p.series.push_back({"target (the scenario grading)", *t->column("diameter"),
                          *t->column("target_passing"), kColours[1]});
    }
    PlotSeries achieved{"achieved (generated sample)", *t->column("diameter"),
                        *t->column("achieved_passing")};
    achieved.points = true;
    p.series.push_back(achieved);
    page.plot(p);
  }
}

// Other measured curves (calibrate's), drawn over the history when they are its columns, and
// the kinetic energy.
void history_plots(Page& page, const fs::path& folder, const std::vector<LabData>& lab,
                   const std::string& title) {
  if (const auto t = read_table(folder / "history.csv"); t && t->column("time")) {
    for (const LabData& d : lab) {
      if (d.kind != LabData::Kind::kCurve || d.table.names.size() < 2) continue;
      const auto* y = t->column(d.table.names[1]);
      if (!y || d.table.names[0] != "time") continue;
      SvgPlot p;
      p.title = title + ": " + d.table.names[1];
      p.x_label = "time [s]";
      p.y_label = d.table.names[1];
      // Only the span of the measurement, so that both stay readable.
      const double lo = d.table.columns[0].front(), hi = d.table.columns[0].back();
      PlotSeries m{"lab: " + d.file.filename().string(), d.table.columns[0], d.table.columns[1],
                   kColours[1]};
      m.points = true;
      m.hollow = true;
      m.opacity = 0.6;
      p.series.push_back(m);
      PlotSeries model_curve{"model", {}, {}};
      for (std::size_t i = 0; i < y->size(); ++i) {
        const double x = (*t->column("time"))[i];
        if (x >= lo && x <= hi) {
          model_curve.x.push_back(x);
          model_curve.y.push_back((*y)[i]);
        }
      }
      p.series.push_back(model_curve);
      page.plot(p);
    }
    if (const auto* ke = t->column("kinetic_energy")) {
      SvgPlot p;
      p.title = title + ": kinetic energy";
      p.x_label = "time [s]";
      p.y_label = "kinetic energy [J]";
      p.log_y = true;
      p.series.push_back({"kinetic energy", *t->column("time"), *ke});
      page.plot(p);
    }
  }
}

// The headline numbers and the parameters, folded.
void summary_details(Page& page, const json& summary) {
  std::vector<std::vector<std::string>> headline;
  for (const char* section : {"compression", "triaxial", "heap", "slump", "bonds", "sample"}) {
    if (!summary.contains(section) || !summary[section].is_object()) continue;
    for (const auto& [k, v] : summary[section].items()) {
      if (v.is_number() || v.is_boolean()) headline.push_back({std::string(section) + "." + k, json_text(v)});
    }
  }
  if (!headline.empty()) {
    page.body += "<details><summary>Results (summary.json)</summary>\n";
    page.table({"result", "value"}, headline);
    page.body += "</details>\n";
  }
  if (summary.contains("parameters")) {
    std::vector<std::vector<std::string>> rows;
    flatten(summary["parameters"], "", rows);
    page.body += "<details><summary>Parameters used (every resolved scenario value)</summary>\n";
    page.table({"parameter", "value"}, rows);
    page.body += "</details>\n";
  }
}

void result_section(Page& page, const fs::path& folder, const json& summary,
                    const std::vector<LabData>& given_lab, const std::string& title, int level) {
  const std::string id = page.anchor();
  page.toc += fmt::format("<li><a href=\"#{}\">{}</a></li>", id, esc(title));
  page.body += fmt::format("<h{0} id=\"{1}\">{2}</h{0}>\n", level, id, esc(title));
  page.body += fmt::format("<p class=\"path\">{}</p>\n", esc(folder.string()));
  std::vector<LabData> lab = given_lab;
  for (LabData& d : folder_lab_curves(folder)) lab.push_back(std::move(d));
  const Match match = match_of(summary);
  const ModelValue model = single_run(summary);
  manifest_table(page, summary);
  stress_strain_plots(page, folder, lab, match, title);
  bulging_plots(page, folder, summary, model, title);
  profile_plots(page, folder, model, title);
  grading_plot(page, folder, title);
  history_plots(page, folder, lab, title);
  std::vector<std::string> notes;
  comparison_table(page, comparison_rows(lab, model, match, notes), notes, false);
  summary_details(page, summary);
}

// Runs that differ only by their seed, as one result: each curve as the mean over the seeds with
// the min-max envelope shaded, the numbers as mean ± sample standard deviation.
void ensemble_section(Page& page, const Ensemble& e, const std::vector<LabData>& lab,
                      const std::string& title, int level) {
  std::vector<json> summaries;
  for (const fs::path& run : e.runs) {
    if (auto s = read_json(run / "summary.json")) summaries.push_back(std::move(*s));
  }
  if (summaries.size() < 2) return;
  const std::string id = page.anchor();
  const std::string heading = fmt::format("Seed ensemble: {} ({} seeds)", title, summaries.size());
  page.toc += fmt::format("<li><a href=\"#{}\">{}</a></li>", id, esc(heading));
  page.body += fmt::format("<h{0} id=\"{1}\" class=\"ensemble\">{2}</h{0}>\n", level, id,
                           esc(heading));
  page.body +=
      "<p>These runs differ only by their seed. Curves: the mean over the seeds, each run "
      "resampled (linear interpolation) on 200 points of the strain or radius range that every "
      "run reached; shaded: the band between the lowest and the highest run (min-max). Numbers: "
      "mean ± sample standard deviation over the seeds.</p>\n";
  std::vector<std::vector<std::string>> members;
  for (std::size_t i = 0; i < e.runs.size() && i < summaries.size(); ++i) {
    members.push_back({e.runs[i].string(), std::to_string(e.seeds[i]),
                       json_text(summaries[i].value("status", json())),
                       json_text(summaries[i].value("wall_seconds", json()))});
  }
  page.table({"run", "seed", "status", "wall time [s]"}, members, "Members");
  const Match match = match_of(summaries.front());
  const ModelValue model = [&summaries](const std::string& section,
                                        const std::string& key) -> std::optional<Statistics> {
    std::vector<double> v;
    for (const json& s : summaries) {
      if (!s.contains(section) || !s[section].is_object()) return std::nullopt;
      const json& x = s[section].value(key, json());
      if (!x.is_number()) return std::nullopt;
      v.push_back(x.get<double>());
    }
    return statistics_of(v);
  };
  for (const EnsembleCurve& c : ensemble_curves()) {
    std::vector<XYCurve> curves;
    for (const fs::path& run : e.runs) {
      if (auto xy = read_xy_columns(run / c.file, c.x_column, c.y_column)) {
        curves.push_back(std::move(*xy));
      }
    }
    if (curves.size() != e.runs.size()) continue;
    const CurveBand band = curve_band(curves);
    if (band.x.empty()) continue;
    SvgPlot p;
    p.title = title + ": " +
              (c.stem == "heap" || c.stem == "slump" ? profile_title(c.stem, model) : c.title);
    p.x_label = c.x_label;
    p.y_label = c.y_label;
    p.x_scale = c.x_scale;
    p.y_scale = c.y_scale;
    p.bands.push_back({fmt::format("min-max of {} seeds", band.members), band.x, band.min,
                       band.max, kColours[0]});
    p.series.push_back({fmt::format("mean of {} seeds", band.members), band.x, band.mean});
    if (c.stress) add_lab_curves(p, lab, match);
    page.plot(p);
  }
  std::vector<std::vector<std::string>> stats;
  for (const char* section : {"compression", "triaxial", "heap", "slump"}) {
    if (!summaries.front().contains(section) || !summaries.front()[section].is_object()) continue;
    for (const auto& [k, v] : summaries.front()[section].items()) {
      if (!v.is_number()) continue;
      const auto s = model(section, k);
      if (!s) continue;
      stats.push_back({std::string(section) + "." + k, number(s->mean), number(s->sd),
                       number(s->min), number(s->max), std::to_string(s->n)});
    }
  }
  if (!stats.empty()) {
    page.table({"result", "mean", "sd", "min", "max", "seeds"}, stats,
               "Results over the seeds (summary.json)");
  }
  std::vector<std::string> notes;
  comparison_table(page, comparison_rows(lab, model, match, notes), notes, true);
}

void sweep_section(Page& page, const fs::path& folder, const json& sweep,
                   const std::vector<LabData>& lab) {
  const std::string id = page.anchor();
  const std::string title = "Sweep " + folder.filename().string();
  page.toc += fmt::format("<li><a href=\"#{}\">{}</a></li>", id, esc(title));
  page.body += fmt::format("<h2 id=\"{}\">{}</h2>\n<p class=\"path\">{}</p>\n", id, esc(title),
                           esc(folder.string()));
  std::vector<std::string> keys;
  for (const json& p : sweep.value("parameters", json::array())) keys.push_back(p.value("key", ""));
  std::vector<std::string> headlines;
  std::set<std::string> seen;
  for (const json& c : sweep.value("cases", json::array())) {
    const json headline = c.value("headline", json::object());
    for (const auto& [k, v] : headline.items()) {
      if (seen.insert(k).second) headlines.push_back(k);
    }
  }
  std::vector<std::string> header = {"case"};
  for (const auto& k : keys) header.push_back(k);
  header.push_back("status");
  for (const auto& h : headlines) header.push_back(h);
  std::vector<std::vector<std::string>> rows;
  for (const json& c : sweep.value("cases", json::array())) {
    std::vector<std::string> r = {c.value("case", "")};
    for (const auto& k : keys) r.push_back(json_text(c["values"].value(k, json())));
    r.push_back(c.value("status", ""));
    for (const auto& h : headlines) r.push_back(json_text(c["headline"].value(h, json())));
    rows.push_back(r);
  }
  // The first headline of the usual ones against the first key (the seed is no abscissa: with
  // it swept, the first other key), when it is a number.
  std::string y_name;
  for (const char* preferred : {"heap.theta_deg", "slump.theta_deg", "compression.peak_stress",
                                "triaxial.peak_deviator"}) {
    if (seen.count(preferred)) {
      y_name = preferred;
      break;
    }
  }
  const bool seeds = std::find(keys.begin(), keys.end(), "simulation.seed") != keys.end();
  std::string x_key;
  for (const std::string& k : keys) {
    if (k != "simulation.seed") {
      x_key = k;
      break;
    }
  }
  if (!y_name.empty() && !x_key.empty()) {
    SvgPlot p;
    p.title = title + ": " + y_name;
    p.x_label = x_key;
    p.y_label = y_name;
    PlotSeries s{y_name, {}, {}};
    std::map<double, std::vector<double>> by_x;  // completed cases' values per abscissa
    for (const json& c : sweep.value("cases", json::array())) {
      const json x = c["values"].value(x_key, json());
      const json y = c["headline"].value(y_name, json());
      if (x.is_number() && y.is_number()) {
        s.x.push_back(x.get<double>());
        s.y.push_back(y.get<double>());
        if (c.value("status", "") == "completed") by_x[x.get<double>()].push_back(y.get<double>());
      }
    }
    s.points = keys.size() > (seeds ? 2u : 1u) || seeds;
    // Over the seeds (the seed and one other key): each value's mean joined by a line, the band
    // from the lowest to the highest seed, every case a point.
    if (seeds && keys.size() == 2) {
      PlotBand band{"min-max over the seeds", {}, {}, {}, kColours[0]};
      PlotSeries mean{"mean over the seeds", {}, {}, kColours[0]};
      for (const auto& [x, ys] : by_x) {
        const Statistics st = statistics_of(ys);
        band.x.push_back(x);
        band.lower.push_back(st.min);
        band.upper.push_back(st.max);
        mean.x.push_back(x);
        mean.y.push_back(st.mean);
      }
      if (band.x.size() > 1) p.bands.push_back(band);
      s.label = y_name + " (each case)";
      s.hollow = true;
      p.series.push_back(s);
      p.series.push_back(mean);
    } else {
      p.series.push_back(s);
    }
    page.plot(p);
  }
  page.table(header, rows, "Cases");
  page.body += fmt::format("<p>{} of {} cases completed; {} job(s), {} thread(s) each, {} s.</p>\n",
                           json_text(sweep.value("completed", json())), rows.size(),
                           json_text(sweep.value("jobs", json())),
                           json_text(sweep.value("threads_per_job", json())),
                           json_text(sweep.value("seconds", json())));
  // Cases that differ only by simulation.seed: one ensemble per value of the other keys.
  for (const Ensemble& e : sweep_seed_ensembles(folder)) ensemble_section(page, e, lab, e.label, 3);
}

void calibration_section(Page& page, const fs::path& folder, const json& c,
                         const std::vector<LabData>& lab) {
  const std::string id = page.anchor();
  const std::string title = "Calibration " + c.value("name", folder.filename().string());
  page.toc += fmt::format("<li><a href=\"#{}\">{}</a></li>", id, esc(title));
  page.body += fmt::format("<h2 id=\"{}\">{}</h2>\n<p class=\"path\">{}</p>\n", id, esc(title),
                           esc(folder.string()));
  const json best = c.value("best", json::object());
  const json ev = c.value("evaluations", json::object());
  page.body += fmt::format(
      "<p>Best: evaluation {} ({}), objective {} (mean squared misfit in tolerances). {} "
      "evaluations ({} failed); stopped: {}. Seeds per evaluation: {}. micpdem {} ({}); {} s.</p>\n",
      json_text(best.value("evaluation", json())), esc(json_text(best.value("phase", json()))),
      json_text(best.value("objective", json())), json_text(ev.value("asked", json())),
      json_text(ev.value("failed", json())), esc(c.value("stop_reason", "")),
      esc(c.value("seeds", json::array()).empty() ? std::string("the scenario's own")
                                                   : c["seeds"].dump()),
      esc(c.value("version", "")), esc(c.value("git_revision", "")),
      json_text(c.value("seconds", json())));
  std::vector<std::vector<std::string>> params;
  for (const json& p : c.value("parameters", json::array())) {
    std::string where = p.contains("keys") ? p["keys"].dump() : "x " + p.value("table_key", "") +
                                                                    " " + p["table_columns"].dump();
    params.push_back({p.value("name", ""), where, number(p.value("lower", NAN)),
                      number(p.value("upper", NAN)), p.value("scale", ""),
                      json_text(p.value("start", json())), json_text(p.value("best", json())),
                      json_text(p.value("standard_error_from_seeds", json())),
                      json_text(p.value("standard_error_from_tolerances", json()))});
  }
  page.table({"parameter", "key paths", "lower", "upper", "scale", "start", "best",
              "standard error (seeds)", "standard error (tolerances)"},
             params, "Fitted parameters");
  std::vector<std::vector<std::string>> targets;
  for (const json& t : c.value("targets", json::array())) {
    if (t.value("kind", "") == "curve") {
      targets.push_back({t.value("name", ""), t.value("experiment", ""),
                         t.value("y", "") + " vs " + t.value("x", "") + " (curve)", "-",
                         "RMS " + json_text(t.value("rms_misfit_in_tolerances", json())) +
                             " tolerances",
                         json_text(t.value("tolerance", json())), "-",
                         json_text(t.value("misfit_in_tolerances", json()))});
    } else {
      targets.push_back({t.value("name", ""), t.value("experiment", ""),
                         t.value("feature", t.value("y", "")), json_text(t.value("measured", json())),
                         json_text(t.value("model", json())) + " +- " +
                             json_text(t.value("model_standard_error", json())),
                         json_text(t.value("tolerance", json())),
                         relative_error(t.value("model", NAN), t.value("measured", NAN)),
                         json_text(t.value("misfit_in_tolerances", json()))});
    }
  }
  page.table({"target", "experiment", "feature", "measured", "model (+- s.e. over seeds)",
              "tolerance", "relative error", "misfit [tolerances]"},
             targets, "Model vs experiment at the best point");
  std::vector<std::vector<std::string>> sens;
  for (const json& s : c.value("sensitivities", json::array())) {
    const json derivatives = s.value("d_target_d_parameter", json::object());
    for (const auto& [target, d] : derivatives.items()) {
      sens.push_back({s.value("parameter", ""), target, json_text(d),
                      json_text(s["elasticity"].value(target, json()))});
    }
  }
  if (!sens.empty()) {
    page.table({"parameter", "target", "d target / d parameter", "elasticity (d ln F / d ln p)"},
               sens, "One-at-a-time sensitivities around the best point");
  }
  if (const auto t = read_table(folder / "convergence.csv"); t && t->column("objective")) {
    SvgPlot p;
    p.title = title + ": convergence";
    p.x_label = "evaluation (in the order asked)";
    p.y_label = "objective";
    p.log_y = true;
    PlotSeries all{"evaluation", *t->column("order"), *t->column("objective")};
    all.points = true;
    p.series.push_back(all);
    p.series.push_back({"best so far", *t->column("order"), *t->column("best_so_far"), kColours[1]});
    page.plot(p);
  }
  // The best point's seed runs of each experiment as one ensemble, then every run.
  for (const Ensemble& e : calibration_seed_ensembles(folder)) {
    ensemble_section(page, e, lab, "Best point: " + e.label, 3);
  }
  std::vector<fs::path> runs;
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(folder / "best", ec);
       it != fs::recursive_directory_iterator(); ++it) {
    if (it->path().filename() == "summary.json") runs.push_back(it->path().parent_path());
  }
  std::sort(runs.begin(), runs.end());
  for (const fs::path& run : runs) {
    if (const auto s = read_json(run / "summary.json")) {
      result_section(page, run, *s, lab,
                     "Best point: " + fs::relative(run, folder / "best").string(), 3);
    }
  }
}

std::string now_utc() {
  const std::time_t t = std::time(nullptr);
  char text[64];
  std::strftime(text, sizeof text, "%Y-%m-%d %H:%M UTC", std::gmtime(&t));
  return text;
}

}  // namespace

Report build_report(const ReportRequest& request) {
  std::vector<LabData> lab;
  for (const fs::path& f : request.experiments) lab.push_back(read_lab_data(f));
  for (const fs::path& folder : request.folders) {
    if (!fs::is_directory(folder)) {
      throw InputError(fmt::format("{}: not a folder (give result, sweep or calibration folders)",
                                   folder.string()));
    }
    if (!fs::exists(folder / "calibration.json") && !fs::exists(folder / "sweep.json") &&
        !fs::exists(folder / "summary.json")) {
      throw InputError(fmt::format(
          "{}: holds no summary.json, sweep.json or calibration.json (give the --out folder of "
          "micpdem run, sweep or calibrate)",
          folder.string()));
    }
  }
  Page page;
  // Result folders given together that differ only by their seed: their ensemble first.
  std::vector<fs::path> results;
  for (const fs::path& folder : request.folders) {
    if (!fs::exists(folder / "calibration.json") && !fs::exists(folder / "sweep.json")) {
      results.push_back(fs::absolute(folder).lexically_normal());
    }
  }
  for (const Ensemble& e : result_seed_ensembles(results)) ensemble_section(page, e, lab, e.label, 2);
  for (const fs::path& folder : request.folders) {
    const fs::path absolute = fs::absolute(folder).lexically_normal();
    if (const auto c = read_json(folder / "calibration.json")) {
      calibration_section(page, absolute, *c, lab);
    } else if (const auto s = read_json(folder / "sweep.json")) {
      sweep_section(page, absolute, *s, lab);
    } else if (const auto r = read_json(folder / "summary.json")) {
      result_section(page, absolute, *r, lab, "Run " + r->value("name", folder.filename().string()),
                     2);
    } else {
      page.warnings.push_back(folder.string() + ": its JSON file could not be read");
    }
  }
  std::string html =
      "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
      "<title>micpdem report</title>\n<style>\n"
      "body{font-family:sans-serif;max-width:1100px;margin:1em auto;padding:0 1em;color:#222}\n"
      "h1{font-size:1.6em}h2{border-bottom:1px solid #ccc;margin-top:2em}\n"
      "table{border-collapse:collapse;margin:1em 0;font-size:0.9em}\n"
      "th,td{border:1px solid #ccc;padding:3px 8px;text-align:left}th{background:#f0f0f0}\n"
      "caption{font-weight:bold;text-align:left;padding:4px 0}\n"
      "figure{margin:1em 0}.path{color:#666;font-size:0.85em;font-family:monospace}\n"
      "details{margin:0.5em 0}#render-status{color:#666;font-size:0.85em}\n"
      ".note{color:#8a4b00;font-size:0.9em}\n"
      "</style></head><body>\n";
  html += fmt::format(
      "<h1>micpdem report</h1>\n<p>micpdem {} ({}), written {}. Lab data: {}.</p>\n"
      "<p id=\"render-status\">static page</p>\n<ul>{}</ul>\n",
      esc(kVersion), esc(kGitRevision), now_utc(),
      lab.empty() ? std::string("none given")
                  : [&] {
                      std::string s;
                      for (const LabData& d : lab) s += (s.empty() ? "" : ", ") + esc(d.file.filename().string());
                      return s;
                    }(),
      page.toc);
  html += page.body;
  // The only script: it says the page rendered (the CTest reads it back from the DOM).
  html += fmt::format(
      "<script>\ndocument.getElementById('render-status').textContent = 'rendered ' + "
      "document.querySelectorAll('svg.plot').length + ' of {} plots, ' + "
      "document.querySelectorAll('table').length + ' tables';\n</script>\n</body></html>\n",
      page.plots);
  return {html, page.warnings};
}

}  // namespace micpdem
