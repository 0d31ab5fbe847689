#include "io/sweep.hpp"

#include <fmt/format.h>
#include <stdlib.h>

#include <algorithm>
#include <set>
#include <sstream>
#include <stdexcept>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "io/toml_reader.hpp"
#include "core/temporary_folder.hpp"
#include "io/scenario.hpp"

namespace micpdem {

namespace {

std::vector<std::string> split_path(const std::string& path) {
  std::vector<std::string> segments;
  std::string segment;
  std::istringstream in(path);
  while (std::getline(in, segment, '.')) segments.push_back(segment);
  if (!path.empty() && path.back() == '.') segments.emplace_back();
  return segments;
}

bool parse_index(const std::string& text, std::size_t& index) {
  if (text.empty() || text.size() > 9) return false;
  for (char c : text) {
    if (c < '0' || c > '9') return false;
  }
  index = std::stoul(text);
  return true;
}

std::string type_name(const toml::node& node) {
  if (node.is_table()) return "a table";
  if (node.is_array_of_tables()) return "an array of tables";
  if (node.is_array()) return "an array";
  if (node.is_string()) return "a string";
  if (node.is_boolean()) return "a boolean";
  return "a number";
}

// The index of the element of an array named by `segment`: an index, or the `name` of a table
// in it.
std::size_t array_index(toml::array& array, const std::string& segment, const std::string& walked) {
  std::size_t index = 0;
  if (parse_index(segment, index)) {
    if (index < array.size()) return index;
  } else if (array.is_array_of_tables()) {
    for (std::size_t i = 0; i < array.size(); ++i) {
      const toml::node* name = array.get(i)->as_table()->get("name");
      if (name && name->is_string() && name->as_string()->get() == segment) return i;
    }
  }
  std::string names;
  if (array.is_array_of_tables()) {
    for (toml::node& e : array) {
      const toml::node* name = e.as_table()->get("name");
      if (name && name->is_string()) {
        names += (names.empty() ? "" : ", ") + name->as_string()->get();
      }
    }
  }
  if (array.empty()) {
    throw std::invalid_argument(
        fmt::format("'{}' is an empty array: no element '{}'", walked, segment));
  }
  throw std::invalid_argument(fmt::format("'{}' has {} element(s): '{}' must be an index 0-{}{}",
                                          walked, array.size(), segment, array.size() - 1,
                                          names.empty() ? "" : " or a name (" + names + ")"));
}

template <typename Container, typename Key>
void assign_copy(Container& container, const Key& key, const toml::node& value) {
  value.visit([&](auto&& v) { container.insert_or_assign(key, v); });
}

// Values and combinations are checked by loading the case scenario like `micpdem run` would;
// load_scenario reads files, so each check writes one into a private temporary folder.

std::string toml_text(const toml::table& table) {
  std::ostringstream out;
  out << toml::toml_formatter{table};
  return out.str();
}

// Loads `table` as a scenario; the error message without the temporary file's name, or "".
std::string scenario_error(const toml::table& table, const TemporaryFolder& folder) {
  const std::filesystem::path file = folder.path() / "case.toml";
  write_file_atomically(file, toml_text(table) + "\n");
  return scenario_load_error(file);
}

struct Leaf {
  std::string path;
  const toml::node* node;
};

void collect_leaves(const toml::table& table, const std::string& prefix,
                    std::vector<Leaf>& leaves) {
  for (const auto& [key, node] : table) {
    const std::string path =
        prefix.empty() ? std::string(key.str()) : prefix + "." + std::string(key.str());
    if (node.is_table()) {
      collect_leaves(*node.as_table(), path, leaves);
    } else {
      leaves.push_back({path, &node});
    }
  }
}

toml::table case_table(const SweepPlan& plan, const std::vector<std::size_t>& combination) {
  toml::table t = plan.base;
  for (std::size_t k = 0; k < plan.parameters.size(); ++k) {
    set_key_path(t, plan.parameters[k].path, *plan.parameters[k].values.get(combination[k]));
  }
  // A swept value can itself be a relative file name.
  make_scenario_paths_absolute(t, std::filesystem::absolute(plan.file).parent_path());
  return t;
}

std::string describe_case(const SweepPlan& plan, std::size_t index) {
  std::string out;
  for (std::size_t k = 0; k < plan.parameters.size(); ++k) {
    const SweepParameter& p = plan.parameters[k];
    out += fmt::format("{}{} = {}", k ? ", " : "", p.path,
                       toml_value_text(*p.values.get(plan.cases[index][k])));
  }
  return out;
}

void make_absolute_at(toml::node& node, const std::vector<std::string>& segments, std::size_t i,
                      const std::filesystem::path& folder) {
  if (i == segments.size()) {
    if (auto* s = node.as_string()) {
      const std::filesystem::path p(s->get());
      if (!p.empty() && p.is_relative()) *s = (folder / p).lexically_normal().string();
    }
    return;
  }
  if (segments[i] == "*") {
    if (auto* a = node.as_array()) {
      for (toml::node& e : *a) make_absolute_at(e, segments, i + 1, folder);
    }
    return;
  }
  if (auto* t = node.as_table()) {
    if (toml::node* child = t->get(segments[i])) make_absolute_at(*child, segments, i + 1, folder);
  }
}

}  // namespace

void set_key_path(toml::table& root, const std::string& path, const toml::node& value) {
  const std::vector<std::string> segments = split_path(path);
  for (const std::string& s : segments) {
    if (s.empty()) {
      throw std::invalid_argument(
          "has an empty segment: write table.key, e.g. simulation.local_damping");
    }
  }
  if (segments.empty()) throw std::invalid_argument("is empty");
  if (value.is_table()) {
    throw std::invalid_argument("value is a table: sweep plain values (numbers, strings, arrays)");
  }
  toml::node* current = &root;
  std::string walked;
  for (std::size_t i = 0; i + 1 < segments.size(); ++i) {
    const std::string& segment = segments[i];
    if (auto* table = current->as_table()) {
      if (table->get(segment) == nullptr) table->insert(segment, toml::table{});
      current = table->get(segment);
    } else if (auto* array = current->as_array()) {
      current = array->get(array_index(*array, segment, walked));
    } else {
      throw std::invalid_argument(fmt::format("'{}' is {}, not a table: it has no key '{}'", walked,
                                              type_name(*current), segment));
    }
    walked += (walked.empty() ? "" : ".") + segment;
  }
  const std::string& last = segments.back();
  if (auto* table = current->as_table()) {
    if (const toml::node* existing = table->get(last);
        existing && (existing->is_table() || existing->is_array_of_tables())) {
      throw std::invalid_argument(
          fmt::format("'{}' is {}: name a key inside it", path, type_name(*existing)));
    }
    assign_copy(*table, last, value);
  } else if (auto* array = current->as_array()) {
    const std::size_t index = array_index(*array, last, walked);
    if (array->get(index)->is_table()) {
      throw std::invalid_argument(fmt::format("'{}' is a table: name a key inside it", path));
    }
    const auto position = array->cbegin() + static_cast<std::ptrdiff_t>(index);
    value.visit([&](auto&& v) { array->replace(position, v); });
  } else {
    throw std::invalid_argument(fmt::format("'{}' is {}, not a table: it has no key '{}'", walked,
                                            type_name(*current), last));
  }
}

std::vector<std::vector<std::size_t>> sweep_combinations(const std::vector<std::size_t>& sizes) {
  std::vector<std::vector<std::size_t>> out;
  if (sizes.empty() || std::find(sizes.begin(), sizes.end(), 0u) != sizes.end()) return out;
  std::vector<std::size_t> index(sizes.size(), 0);
  while (true) {
    out.push_back(index);
    std::size_t k = sizes.size();
    while (k > 0) {
      --k;
      if (++index[k] < sizes[k]) break;
      index[k] = 0;
      if (k == 0) return out;
    }
  }
}

std::string toml_value_text(const toml::node& value) {
  if (auto* s = value.as_string()) return "\"" + s->get() + "\"";
  if (auto* i = value.as_integer()) return fmt::format("{}", i->get());
  if (auto* f = value.as_floating_point()) return fmt::format("{}", f->get());
  if (auto* b = value.as_boolean()) return b->get() ? "true" : "false";
  if (auto* a = value.as_array()) {
    std::string out = "[";
    for (std::size_t i = 0; i < a->size(); ++i) {
      out += (i ? ", " : "") + toml_value_text(*a->get(i));
    }
    return out + "]";
  }
  if (value.is_table()) return "a table";
  std::ostringstream out;
  value.visit([&](auto&& v) { out << v; });
  return out.str();
}

std::string csv_value_text(const toml::node& value) {
  std::string out;
  if (auto* s = value.as_string()) {
    out = s->get();
  } else if (auto* a = value.as_array()) {
    for (std::size_t i = 0; i < a->size(); ++i) out += (i ? " " : "") + csv_value_text(*a->get(i));
  } else {
    out = toml_value_text(value);
  }
  std::replace(out.begin(), out.end(), ',', ';');
  std::replace(out.begin(), out.end(), '\n', ' ');
  return out;
}

void make_scenario_paths_absolute(toml::table& root, const std::filesystem::path& folder) {
  const std::filesystem::path absolute = std::filesystem::absolute(folder);
  for (const std::string& key : scenario_path_keys()) {
    make_absolute_at(root, split_path(key), 0, absolute);
  }
}

SweepPlan load_sweep(const std::filesystem::path& path) {
  const std::string file = path.string();
  if (!std::filesystem::is_regular_file(path)) {
    throw InputError(
        fmt::format("{}: scenario file not found (give the path to a .toml file "
                    "with a [sweep] table)",
                    file));
  }
  toml::table root = parse_toml_file(file);
  const toml::node* sweep = root.get("sweep");
  if (sweep == nullptr) {
    throw InputError(fmt::format(
        "{}: no [sweep] table: add one (\"table.key\" = [values], see docs/sweep.md), or run a "
        "single scenario with micpdem run",
        file));
  }
  if (!sweep->is_table()) {
    throw InputError(
        fmt::format("{}: key 'sweep' is {}: must be a table [sweep] of \"table.key\" "
                    "= [values]",
                    file, type_name(*sweep)));
  }
  SweepPlan plan;
  plan.file = path;
  std::vector<Leaf> leaves;
  collect_leaves(*sweep->as_table(), "", leaves);
  if (leaves.empty()) {
    throw InputError(
        fmt::format("{}: [sweep] is empty: add key paths with value lists, e.g. "
                    "\"material.0.friction_angle_deg\" = [15, 25, 35]",
                    file));
  }
  // The order written, not toml++'s key order: the first key varies slowest.
  std::stable_sort(leaves.begin(), leaves.end(), [](const Leaf& a, const Leaf& b) {
    const auto& sa = a.node->source().begin;
    const auto& sb = b.node->source().begin;
    return sa.line != sb.line ? sa.line < sb.line : sa.column < sb.column;
  });
  std::set<std::string> seen;
  for (const Leaf& leaf : leaves) {
    const std::string where = fmt::format("{}: [sweep] key '{}'", file, leaf.path);
    if (!seen.insert(leaf.path).second) {
      throw InputError(fmt::format("{} is given twice: give each key path once", where));
    }
    if (leaf.path == "sweep" || leaf.path.rfind("sweep.", 0) == 0) {
      throw InputError(fmt::format("{}: cannot sweep the [sweep] table itself", where));
    }
    const toml::array* values = leaf.node->as_array();
    if (values == nullptr) {
      throw InputError(
          fmt::format("{} = {}: must be an array of the values to try, e.g. [0.1, 0.4, 0.8]", where,
                      toml_value_text(*leaf.node)));
    }
    if (values->empty()) {
      throw InputError(fmt::format("{} = []: must list at least one value", where));
    }
    for (const toml::node& v : *values) {
      if (v.is_table()) {
        throw InputError(fmt::format(
            "{} = [{{...}}]: must list plain values (numbers, strings, booleans, arrays), not "
            "tables",
            where));
      }
    }
    plan.parameters.push_back({leaf.path, *values});
  }
  plan.base = root;
  plan.base.erase("sweep");
  make_scenario_paths_absolute(plan.base, std::filesystem::absolute(path).parent_path());

  std::vector<std::size_t> sizes;
  for (const SweepParameter& p : plan.parameters) sizes.push_back(p.values.size());
  // Every case is a folder and a child process, and is checked here first: cap their number
  // (counted in double, which cannot overflow for any number of keys).
  double case_count = 1;
  std::string product;
  for (std::size_t n : sizes) {
    case_count *= static_cast<double>(n);
    product += (product.empty() ? "" : " x ") + std::to_string(n);
  }
  if (case_count > static_cast<double>(kMaxSweepCases)) {
    throw InputError(fmt::format(
        "{}: [sweep] gives {:.0f} cases ({} values): at most {} cases; split it into several "
        "sweeps or give fewer values",
        file, case_count, product, kMaxSweepCases));
  }
  plan.cases = sweep_combinations(sizes);

  TemporaryFolder temporary("micpdem-sweep");
  // Each value alone first, so that a bad key or value is named by itself.
  for (const SweepParameter& p : plan.parameters) {
    for (const toml::node& v : p.values) {
      const std::string where =
          fmt::format("{}: [sweep] key '{}' = {}", file, p.path, toml_value_text(v));
      toml::table t = plan.base;
      try {
        set_key_path(t, p.path, v);
      } catch (const std::invalid_argument& e) {
        throw InputError(fmt::format("{}: key path {}", where, e.what()));
      }
      make_scenario_paths_absolute(t, std::filesystem::absolute(path).parent_path());
      const std::string error = scenario_error(t, temporary);
      if (!error.empty()) {
        throw InputError(fmt::format("{}: the scenario is then invalid: {}", where, error));
      }
    }
  }
  // Then every combination (values can be valid alone and not together, e.g. a minimum above a
  // maximum). With one key the values were the combinations.
  if (plan.parameters.size() > 1) {
    for (std::size_t c = 0; c < plan.cases.size(); ++c) {
      const std::string error = scenario_error(case_table(plan, plan.cases[c]), temporary);
      if (!error.empty()) {
        throw InputError(fmt::format("{}: [sweep] case {} ({}): the scenario is then invalid: {}",
                                     file, c, describe_case(plan, c), error));
      }
    }
  }
  return plan;
}

std::string case_scenario_text(const SweepPlan& plan, std::size_t index) {
  std::string header =
      fmt::format("# Case {} of {} of the sweep {}\n", index, plan.cases.size(),
                  std::filesystem::absolute(plan.file).lexically_normal().string());
  for (std::size_t k = 0; k < plan.parameters.size(); ++k) {
    const SweepParameter& p = plan.parameters[k];
    header +=
        fmt::format("#   {} = {}\n", p.path, toml_value_text(*p.values.get(plan.cases[index][k])));
  }
  header +=
      "# Written by micpdem sweep: the sweep scenario with these values set and [sweep] removed;\n"
      "# file names made absolute. Run it alone with: micpdem run scenario.toml --out DIR\n\n";
  return header + toml_text(case_table(plan, plan.cases[index])) + "\n";
}

std::string scenario_load_error(const std::filesystem::path& file) {
  try {
    load_scenario(file);
  } catch (const InputError& e) {
    std::string message = e.what();
    const std::string prefix = file.string() + ":";
    if (message.rfind(prefix, 0) == 0) message = message.substr(prefix.size());
    if (!message.empty() && message.front() == ' ') message.erase(0, 1);
    return message;
  }
  return "";
}

}  // namespace micpdem
