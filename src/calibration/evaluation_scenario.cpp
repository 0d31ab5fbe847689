#include "calibration/evaluation_scenario.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include "core/atomic_file.hpp"
#include "core/csv.hpp"
#include "io/sweep.hpp"

namespace micpdem {

namespace {

bool applies_to(const FreeParameter& p, const std::string& experiment) {
  return p.experiments.empty() ||
         std::find(p.experiments.begin(), p.experiments.end(), experiment) != p.experiments.end();
}

// The string at a dotted key path (tables only; the table keys are plain), or "".
std::string string_at(const toml::table& root, const std::string& path) {
  const toml::node* node = &root;
  std::istringstream in(path);
  std::string segment;
  while (std::getline(in, segment, '.')) {
    const toml::table* t = node->as_table();
    if (t == nullptr) return "";
    node = t->get(segment);
    if (node == nullptr) return "";
  }
  const auto* s = node->as_string();
  return s ? s->get() : "";
}

}  // namespace

std::string scaled_table_text(const std::string& table_text,
                              const std::vector<std::string>& columns, double factor) {
  std::istringstream in(table_text);
  std::string line, out;
  std::vector<std::size_t> scaled;
  bool header_seen = false;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') {
      out += line + "\n";
      continue;
    }
    std::vector<std::string> cells = split_csv_line(line);
    if (!header_seen) {
      header_seen = true;
      for (const std::string& c : columns) {
        const auto it = std::find(cells.begin(), cells.end(), c);
        if (it == cells.end()) {
          std::string names;
          for (const std::string& h : cells) names += (names.empty() ? "" : ", ") + h;
          throw std::invalid_argument(
              fmt::format("the table has no column '{}' (its columns: {})", c, names));
        }
        scaled.push_back(static_cast<std::size_t>(it - cells.begin()));
      }
      out += line + "\n";
      continue;
    }
    for (std::size_t k : scaled) {
      if (k >= cells.size()) continue;
      char* end = nullptr;
      const double v = std::strtod(cells[k].c_str(), &end);
      if (end == cells[k].c_str() || *end != '\0') {
        throw std::invalid_argument(
            fmt::format("the table's cell '{}' in column {} is not a number", cells[k], k + 1));
      }
      cells[k] = fmt::format("{:.17g}", v * factor);
    }
    for (std::size_t k = 0; k < cells.size(); ++k) out += (k ? "," : "") + cells[k];
    out += "\n";
  }
  if (!header_seen) throw std::invalid_argument("the table has no header row");
  return out;
}

toml::table evaluation_scenario(const CalibrationPlan& plan, std::size_t experiment,
                                const std::vector<double>& values,
                                std::optional<std::int64_t> seed,
                                const std::filesystem::path& folder, RunOutputs outputs) {
  const Experiment& e = plan.experiments.at(experiment);
  toml::table t = e.base;
  // Table multipliers: the product of every multiplier of each (table key, column).
  std::map<std::string, std::vector<std::pair<std::string, double>>> scaled_columns;
  for (std::size_t k = 0; k < plan.parameters.size(); ++k) {
    const FreeParameter& p = plan.parameters[k];
    if (!applies_to(p, e.name)) continue;
    if (p.table) {
      for (const std::string& c : p.table->columns) {
        scaled_columns[p.table->key].emplace_back(c, values.at(k));
      }
    } else {
      for (const std::string& key : p.keys) {
        try {
          set_key_path(t, key, toml::value<double>(values.at(k)));
        } catch (const std::invalid_argument& ex) {
          throw std::invalid_argument(
              fmt::format("parameter '{}': key path '{}' {}", p.name, key, ex.what()));
        }
      }
    }
  }
  std::filesystem::create_directories(folder);
  for (const auto& [key, factors] : scaled_columns) {
    const std::string table = string_at(t, key);
    if (table.empty()) {
      throw std::invalid_argument(fmt::format(
          "table_key '{}' names no file in the scenario (e.g. bonds.table with parameters = "
          "\"table\")",
          key));
    }
    std::ifstream in(table);
    if (!in) throw std::runtime_error(fmt::format("cannot read the table {} ({})", table, key));
    std::stringstream buffer;
    buffer << in.rdbuf();
    std::string text = buffer.str();
    for (const auto& [column, factor] : factors) {
      try {
        text = scaled_table_text(text, {column}, factor);
      } catch (const std::invalid_argument& ex) {
        throw std::invalid_argument(fmt::format("table_key '{}' = {}: {}", key, table, ex.what()));
      }
    }
    std::string header = fmt::format("# Scaled copy of {} written by micpdem calibrate:", table);
    for (const auto& [column, factor] : factors) {
      header += fmt::format(" {} x {:.6g};", column, factor);
    }
    const std::filesystem::path copy =
        folder / (std::filesystem::path(table).stem().string() + "_scaled.csv");
    write_file_atomically(copy, header + "\n" + text);
    set_key_path(t, key, toml::value<std::string>(std::filesystem::absolute(copy).string()));
  }
  if (seed) set_key_path(t, plan.settings.seed_key, toml::value<std::int64_t>(*seed));
  if (outputs == RunOutputs::kLean) {
    set_key_path(t, "output.particles_vtk", toml::value<bool>(false));
    set_key_path(t, "output.contacts_vtk", toml::value<bool>(false));
    set_key_path(t, "output.plots", toml::value<bool>(false));
  }
  return t;
}

std::string evaluation_scenario_text(const toml::table& scenario, const std::string& header) {
  std::ostringstream out;
  out << header << toml::toml_formatter{scenario} << "\n";
  return out.str();
}

}  // namespace micpdem
