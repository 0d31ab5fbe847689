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
  }
  return d;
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

void add_lab_curves(SvgPlot& plot, const std::vector<LabData>& lab, double x_scale_to_result,
                    double y_scale_to_result) {
  int colour = 1;
  for (const LabData& d : lab) {
    if (d.kind == LabData::Kind::kCurve) {
      PlotSeries s;
      s.label = "lab: " + d.file.filename().string();
      s.x = d.table.columns[0];
      s.y = d.table.columns[1];
      for (double& x : s.x) x *= x_scale_to_result;
      for (double& y : s.y) y *= y_scale_to_result;
      s.points = true;
      s.colour = kColours[colour++ % 6];
      plot.series.push_back(s);
    } else if (d.kind == LabData::Kind::kPeaks) {
      PlotSeries s;
      s.label = "lab peaks: " + d.file.filename().string();
      const auto* strain = d.table.column("strain_at_peak_percent");
      const auto* peak = d.table.column("peak_stress_kpa");
      for (std::size_t i = 0; i < peak->size(); ++i) {
        s.x.push_back(strain ? (*strain)[i] / 100.0 : NAN);
        s.y.push_back((*peak)[i] * 1000.0);
      }
      s.points = true;
      s.colour = kColours[colour++ % 6];
      plot.series.push_back(s);
    }
  }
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

void result_section(Page& page, const fs::path& folder, const json& summary,
                    const std::vector<LabData>& given_lab, const std::string& title, int level) {
  const std::string id = page.anchor();
  page.toc += fmt::format("<li><a href=\"#{}\">{}</a></li>", id, esc(title));
  page.body += fmt::format("<h{0} id=\"{1}\">{2}</h{0}>\n", level, id, esc(title));
  page.body += fmt::format("<p class=\"path\">{}</p>\n", esc(folder.string()));
  std::vector<LabData> lab = given_lab;
  for (LabData& d : folder_lab_curves(folder)) lab.push_back(std::move(d));

  // Manifest.
  std::vector<std::vector<std::string>> manifest;
  for (const char* key : {"name", "status", "stop_reason", "version", "git_revision", "seed",
                          "threads", "steps", "simulated_time", "particles", "wall_seconds",
                          "scenario"}) {
    if (summary.contains(key)) manifest.push_back({key, json_text(summary[key])});
  }
  if (summary.contains("error")) manifest.push_back({"error", json_text(summary["error"])});
  page.table({"run", "value"}, manifest, "Run manifest");

  std::vector<std::vector<std::string>> comparison;
  const auto compare = [&](const std::string& quantity, double model, double measured,
                           const std::string& spread, const std::string& source) {
    comparison.push_back({quantity, number(model), number(measured), spread,
                          relative_error(model, measured), source});
  };

  // Compression (UCS).
  if (const auto t = read_table(folder / "compression.csv"); t && t->column("axial_strain")) {
    SvgPlot p;
    p.title = title + ": unconfined compression";
    p.x_label = "axial strain [%]";
    p.y_label = "axial stress [kPa]";
    p.x_scale = 100;
    p.y_scale = 1e-3;
    p.series.push_back({"model", *t->column("axial_strain"), *t->column("axial_stress")});
    add_lab_curves(p, lab, 1.0, 1.0);
    page.plot(p);
  }
  if (summary.contains("compression")) {
    const json& c = summary["compression"];
    for (const LabData& d : lab) {
      if (d.kind != LabData::Kind::kPeaks) continue;
      const auto* peak = d.table.column("peak_stress_kpa");
      const auto* strain = d.table.column("strain_at_peak_percent");
      const auto* level = d.table.column("cementation_percent");
      for (std::size_t i = 0; i < peak->size(); ++i) {
        const std::string row = level ? fmt::format("{} % cementation", number((*level)[i]))
                                      : fmt::format("row {}", i + 1);
        compare("peak stress [kPa]", c.value("peak_stress", NAN) / 1e3, (*peak)[i], "-",
                d.file.filename().string() + ", " + row);
        if (strain) {
          compare("strain at peak [%]", c.value("strain_at_peak", NAN) * 100, (*strain)[i], "-",
                  d.file.filename().string() + ", " + row);
        }
      }
    }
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
    add_lab_curves(p, lab, 1.0, 1.0);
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
  if (summary.contains("triaxial")) {
    const json& c = summary["triaxial"];
    for (const LabData& d : lab) {
      if (d.kind != LabData::Kind::kPeaks) continue;
      const auto* peak = d.table.column("peak_stress_kpa");
      const auto* strain = d.table.column("strain_at_peak_percent");
      for (std::size_t i = 0; i < peak->size(); ++i) {
        compare("peak deviator [kPa]", c.value("peak_deviator", NAN) / 1e3, (*peak)[i], "-",
                d.file.filename().string() + fmt::format(", row {}", i + 1));
        if (strain) {
          compare("strain at peak [%]", c.value("axial_strain_at_peak", NAN) * 100, (*strain)[i],
                  "-", d.file.filename().string() + fmt::format(", row {}", i + 1));
        }
      }
    }
  }
  // Heap and slump profiles.
  for (const std::string test : {"heap", "slump"}) {
    const auto t = read_table(folder / (test + "_profile.csv"));
    if (!t || !t->column("radius")) continue;
    SvgPlot p;
    p.title = title + ": " + test + " profile";
    p.x_label = "radius [mm]";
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
    if (summary.contains(test)) {
      const json& h = summary[test];
      for (const LabData& d : lab) {
        if (d.kind != LabData::Kind::kHeap) continue;
        const auto* theta = d.table.column("exp_theta_deg");
        const auto* theta_pm = d.table.column("exp_theta_pm");
        const auto* eta = d.table.column("exp_eta");
        const auto* eta_pm = d.table.column("exp_eta_pm");
        const auto* days = d.table.column("treatment_days");
        for (std::size_t i = 0; i < theta->size(); ++i) {
          const std::string row = days ? fmt::format("{} treatment days", number((*days)[i]))
                                       : fmt::format("row {}", i + 1);
          compare("theta [deg]", h.value("theta_deg", NAN), (*theta)[i],
                  theta_pm ? number((*theta_pm)[i]) : "-", d.file.filename().string() + ", " + row);
          if (eta) {
            compare("eta", h.value("eta", NAN), (*eta)[i], eta_pm ? number((*eta_pm)[i]) : "-",
                    d.file.filename().string() + ", " + row);
          }
        }
      }
    }
  }
  // Other measured curves (calibrate's): drawn over the history when they are its columns.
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
      PlotSeries model{"model", {}, {}};
      for (std::size_t i = 0; i < y->size(); ++i) {
        const double x = (*t->column("time"))[i];
        if (x >= lo && x <= hi) {
          model.x.push_back(x);
          model.y.push_back((*y)[i]);
        }
      }
      p.series.push_back(model);
      PlotSeries m{"lab: " + d.file.filename().string(), d.table.columns[0], d.table.columns[1],
                   kColours[1]};
      m.points = true;
      p.series.push_back(m);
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
  if (!comparison.empty()) {
    page.table({"quantity", "model", "experiment", "experimental spread", "relative error",
                "experiment"},
               comparison, "Model vs experiment");
  }
  // Headline numbers and parameters.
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

void sweep_section(Page& page, const fs::path& folder, const json& sweep) {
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
  // The first headline of the usual ones against the first key, when it is a number.
  std::string y_name;
  for (const char* preferred : {"heap.theta_deg", "slump.theta_deg", "compression.peak_stress",
                                "triaxial.peak_deviator"}) {
    if (seen.count(preferred)) {
      y_name = preferred;
      break;
    }
  }
  if (!y_name.empty() && !keys.empty()) {
    SvgPlot p;
    p.title = title + ": " + y_name;
    p.x_label = keys.front();
    p.y_label = y_name;
    PlotSeries s{y_name, {}, {}};
    for (const json& c : sweep.value("cases", json::array())) {
      const json x = c["values"].value(keys.front(), json());
      const json y = c["headline"].value(y_name, json());
      if (x.is_number() && y.is_number()) {
        s.x.push_back(x.get<double>());
        s.y.push_back(y.get<double>());
      }
    }
    s.points = keys.size() > 1;
    p.series.push_back(s);
    page.plot(p);
  }
  page.table(header, rows, "Cases");
  page.body += fmt::format("<p>{} of {} cases completed; {} job(s), {} thread(s) each, {} s.</p>\n",
                           json_text(sweep.value("completed", json())), rows.size(),
                           json_text(sweep.value("jobs", json())),
                           json_text(sweep.value("threads_per_job", json())),
                           json_text(sweep.value("seconds", json())));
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
  // The best point's runs.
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
  for (const fs::path& folder : request.folders) {
    const fs::path absolute = fs::absolute(folder).lexically_normal();
    if (const auto c = read_json(folder / "calibration.json")) {
      calibration_section(page, absolute, *c, lab);
    } else if (const auto s = read_json(folder / "sweep.json")) {
      sweep_section(page, absolute, *s);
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
