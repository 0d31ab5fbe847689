#include "io/toml_reader.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <sstream>

#include "core/error.hpp"

namespace micpdem {

std::string describe(const toml::node& node) {
  std::ostringstream out;
  if (node.is_string()) {
    out << '"' << node.as_string()->get() << '"';
  } else if (node.is_table()) {
    out << "a table";
  } else if (node.is_array_of_tables()) {
    out << "an array of tables";
  } else {
    node.visit([&](auto&& n) { out << n; });
  }
  std::string s = out.str();
  for (char& c : s) {
    if (static_cast<unsigned char>(c) < 0x20) c = ' ';  // one line, whatever the value holds
  }
  return s;
}

namespace {

[[noreturn]] void throw_parse_error(const std::string& file, const toml::parse_error& e) {
  throw InputError(fmt::format("{}:{}:{}: not valid TOML: {}", file, e.source().begin.line,
                               e.source().begin.column, std::string(e.description())));
}

}  // namespace

toml::table parse_toml_file(const std::filesystem::path& file) {
  try {
    return toml::parse_file(file.string());
  } catch (const toml::parse_error& e) {
    throw_parse_error(file.string(), e);
  }
}

toml::table parse_toml_text(const std::string& text, const std::filesystem::path& file) {
  try {
    return toml::parse(text, file.string());
  } catch (const toml::parse_error& e) {
    throw_parse_error(file.string(), e);
  }
}

const toml::table* subtable(const toml::table& root, const std::string& key,
                            const std::string& file) {
  const toml::node* node = root.get(key);
  if (node == nullptr) return nullptr;
  if (!node->is_table()) {
    throw InputError(
        fmt::format("{}: key '{}' = {}: must be a table [{}]", file, key, describe(*node), key));
  }
  return node->as_table();
}

std::vector<const toml::table*> table_array(const toml::table& root, const std::string& key,
                                            const std::string& file) {
  std::vector<const toml::table*> out;
  const toml::node* node = root.get(key);
  if (node == nullptr) return out;
  if (!node->is_array_of_tables()) {
    throw InputError(fmt::format("{}: key '{}' = {}: must be an array of tables [[{}]]", file, key,
                                 describe(*node), key));
  }
  for (const toml::node& e : *node->as_array()) out.push_back(e.as_table());
  return out;
}

void TableReader::fail(const std::string& key, const std::string& value,
                       const std::string& valid) const {
  throw InputError(fmt::format("{}: {} key '{}' = {}: {}", file_, where_, key, value, valid));
}

void TableReader::fail_node(const std::string& key, const std::string& valid) {
  fail(key, describe(*get(key)), valid);
}

void TableReader::fail_missing(const std::string& key, const std::string& valid) const {
  std::string hint;
  for (const auto& [present, node] : table_) {
    const std::string k(present.str());
    if (!known_.count(k) && edit_distance(k, key) <= 2) {
      hint = fmt::format(" (found unknown key '{}': misspelt?)", k);
    }
  }
  throw InputError(
      fmt::format("{}: {} is missing key '{}': {}{}", file_, where_, key, valid, hint));
}

std::size_t TableReader::edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

const toml::node* TableReader::get(const std::string& key) {
  known_.insert(key);
  return table_.get(key);
}

bool TableReader::has(const std::string& key) {
  known_.insert(key);
  return table_.contains(key);
}

double TableReader::finite_number(const std::string& key, const toml::node& node,
                                  const std::string& valid) {
  double value;
  if (auto f = node.as_floating_point()) {
    value = f->get();
  } else if (auto i = node.as_integer()) {
    value = static_cast<double>(i->get());
  } else {
    fail(key, describe(node), valid);
  }
  if (!std::isfinite(value)) fail(key, describe(node), valid);
  return value;
}

std::uint64_t TableReader::count(const std::string& key, std::uint64_t fallback,
                                 const std::string& valid) {
  const toml::node* node = get(key);
  if (node == nullptr) return fallback;
  auto i = node->as_integer();
  if (!i || i->get() < 0) fail(key, describe(*node), valid);
  return static_cast<std::uint64_t>(i->get());
}

std::int64_t TableReader::integer(const std::string& key, std::int64_t fallback,
                                  std::int64_t minimum, const std::string& valid) {
  const toml::node* node = get(key);
  if (node == nullptr) return fallback;
  auto i = node->as_integer();
  if (!i || i->get() < minimum) fail(key, describe(*node), valid);
  return i->get();
}

bool TableReader::boolean(const std::string& key, bool fallback) {
  const toml::node* node = get(key);
  if (node == nullptr) return fallback;
  auto b = node->as_boolean();
  if (!b) fail(key, describe(*node), "must be true or false");
  return b->get();
}

std::string TableReader::string(const std::string& key, const std::string& fallback,
                                const std::string& valid) {
  const toml::node* node = get(key);
  if (node == nullptr) return fallback;
  auto s = node->as_string();
  if (!s || s->get().empty()) fail(key, describe(*node), valid);
  return s->get();
}

std::string TableReader::required_string(const std::string& key, const std::string& valid) {
  if (!has(key)) fail_missing(key, valid);
  return string(key, "", valid);
}

std::string TableReader::choices_text(const std::vector<std::string_view>& texts) {
  std::string out = "must be ";
  for (std::size_t i = 0; i < texts.size(); ++i) {
    if (i > 0) out += i + 1 == texts.size() ? " or " : ", ";
    out += fmt::format("\"{}\"", texts[i]);
  }
  return out;
}

std::string TableReader::name(const std::string& key, const std::string& fallback,
                              const std::string& what) {
  const std::string valid =
      "must be a name of 1 to 64 letters, digits, '_', '-' or '.' (" + what + ")";
  const toml::node* node = get(key);
  const std::string value = node ? string(key, "", valid) : fallback;
  if (!is_safe_name(value)) fail(key, node ? describe(*node) : "\"" + value + "\"", valid);
  return value;
}

bool TableReader::is_safe_name(const std::string& name) {
  if (name.empty() || name.size() > 64) return false;
  return std::all_of(name.begin(), name.end(), [](unsigned char c) {
    return std::isalnum(c) != 0 || c == '_' || c == '-' || c == '.';
  });
}

std::vector<std::string> TableReader::string_list(const std::string& key,
                                                  const std::string& valid) {
  std::vector<std::string> out;
  const toml::node* node = get(key);
  if (node == nullptr) return out;
  auto array = node->as_array();
  if (!array) fail(key, describe(*node), valid);
  for (const toml::node& e : *array) {
    auto str = e.as_string();
    if (!str || str->get().empty()) fail(key, describe(*node), valid);
    out.push_back(str->get());
  }
  return out;
}

std::vector<std::string> TableReader::strings(const std::string& key, const std::string& valid) {
  const toml::node* node = get(key);
  if (node == nullptr) return {};
  if (auto s = node->as_string()) {
    if (s->get().empty()) fail(key, describe(*node), valid);
    return {s->get()};
  }
  auto a = node->as_array();
  if (!a || a->empty()) fail(key, describe(*node), valid);
  return string_list(key, valid);
}

Vec3 TableReader::vec3(const std::string& key, const Vec3& fallback, const std::string& unit) {
  const toml::node* node = get(key);
  if (node == nullptr) return fallback;
  return vec3_of(key, *node, unit);
}

Vec3 TableReader::required_vec3(const std::string& key, const std::string& unit) {
  const toml::node* node = get(key);
  if (node == nullptr) fail_missing(key, "an array of 3 numbers (" + unit + ")");
  return vec3_of(key, *node, unit);
}

Vec3 TableReader::vec3_of(const std::string& key, const toml::node& node, const std::string& unit) {
  const std::string valid = "must be an array of 3 finite numbers (" + unit + ")";
  auto array = node.as_array();
  if (!array || array->size() != 3) fail(key, describe(node), valid);
  Vec3 v;
  for (int c = 0; c < 3; ++c) {
    const toml::node& e = *array->get(static_cast<std::size_t>(c));
    if (auto f = e.as_floating_point()) {
      v[c] = f->get();
    } else if (auto i = e.as_integer()) {
      v[c] = static_cast<double>(i->get());
    } else {
      fail(key, describe(node), valid);
    }
    if (!std::isfinite(v[c])) fail(key, describe(node), valid);
  }
  return v;
}

Vec3 TableReader::unit_vec3(const std::string& key, const Vec3& fallback) {
  const toml::node* node = get(key);
  if (node == nullptr) return fallback;
  const Vec3 v = vec3_of(key, *node, "direction");
  if (v.norm() == 0.0) fail(key, describe(*node), "must be a non-zero direction");
  return v.normalized();
}

void TableReader::finish() const {
  for (const auto& [key, node] : table_) {
    const std::string k(key.str());
    if (known_.count(k)) continue;
    std::string valid;
    for (const std::string& name : known_) valid += (valid.empty() ? "" : ", ") + name;
    throw InputError(fmt::format("{}: {} has unknown key '{}' = {}: valid keys are {}", file_,
                                 where_, k, describe(node), valid));
  }
}

}  // namespace micpdem
