#pragma once
#include <toml++/toml.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "core/types.hpp"

namespace micpdem {

// The one TOML reader of every input file (scenarios, unit-cell configs, calibration plans), so
// that all of them answer a bad key alike: a one-line InputError naming the file, the table, the
// key, the value as written and what is valid.

// A value as written, on one line ("text" with quotes, numbers, arrays; "a table").
std::string describe(const toml::node& node);

// Parses a file or text; a syntax error becomes "FILE:LINE:COLUMN: not valid TOML: ...".
toml::table parse_toml_file(const std::filesystem::path& file);
toml::table parse_toml_text(const std::string& text, const std::filesystem::path& file);

// `root`'s table `key` (nullptr when absent; an error when it is not a table), and its array of
// tables `key` (empty when absent).
const toml::table* subtable(const toml::table& root, const std::string& key,
                            const std::string& file);
std::vector<const toml::table*> table_array(const toml::table& root, const std::string& key,
                                            const std::string& file);

// One text of an enum-like key and the value it stands for.
template <typename E>
struct Choice {
  std::string_view text;
  E value;
};

// Reads one TOML table; every key read is remembered so that finish() can reject the unknown
// ones, listing the valid ones.
class TableReader {
 public:
  // `where` names the table in messages, e.g. "[bonds]" or "[[material]] #2".
  TableReader(const toml::table& table, std::string file, std::string where)
      : table_(table), file_(std::move(file)), where_(std::move(where)) {}

  [[noreturn]] void fail(const std::string& key, const std::string& value,
                         const std::string& valid) const;
  // fail() with the value of `key` as written (the key must be present).
  [[noreturn]] void fail_node(const std::string& key, const std::string& valid);
  // A missing key is most often a misspelt one: the message points at an unknown key like it.
  [[noreturn]] void fail_missing(const std::string& key, const std::string& valid) const;
  static std::size_t edit_distance(const std::string& a, const std::string& b);

  const toml::node* get(const std::string& key);
  bool has(const std::string& key);

  // A number (integer or float) satisfying `ok`; `valid` says what is accepted.
  template <typename Ok>
  double number(const std::string& key, double fallback, Ok ok, const std::string& valid) {
    const toml::node* node = get(key);
    if (node == nullptr) return fallback;
    return number_of(key, *node, ok, valid);
  }
  template <typename Ok>
  double required_number(const std::string& key, Ok ok, const std::string& valid) {
    const toml::node* node = get(key);
    if (node == nullptr) fail_missing(key, valid);
    return number_of(key, *node, ok, valid);
  }
  template <typename Ok>
  double number_of(const std::string& key, const toml::node& node, Ok ok,
                   const std::string& valid) {
    const double value = finite_number(key, node, valid);
    if (!ok(value)) fail(key, describe(node), valid);
    return value;
  }

  // An integer >= 0.
  std::uint64_t count(const std::string& key, std::uint64_t fallback, const std::string& valid);
  // An integer >= minimum.
  std::int64_t integer(const std::string& key, std::int64_t fallback, std::int64_t minimum,
                       const std::string& valid);
  bool boolean(const std::string& key, bool fallback);
  // A non-empty string.
  std::string string(const std::string& key, const std::string& fallback, const std::string& valid);
  std::string required_string(const std::string& key, const std::string& valid);

  // An enum-like key: one of the texts of `choices`. `valid` is the message's explanation; by
  // default `must be "a", "b" or "c"` from the choices.
  template <typename E>
  E choice(const std::string& key, E fallback, std::initializer_list<Choice<E>> choices,
           const std::string& valid = "") {
    if (!has(key)) return fallback;
    return choice_of(key, choices, valid);
  }
  template <typename E>
  E required_choice(const std::string& key, std::initializer_list<Choice<E>> choices,
                    const std::string& valid = "") {
    if (!has(key)) fail_missing(key, valid.empty() ? choices_text(choices) : valid);
    return choice_of(key, choices, valid);
  }
  template <typename E>
  static std::string choices_text(std::initializer_list<Choice<E>> choices) {
    std::vector<std::string_view> texts;
    for (const Choice<E>& c : choices) texts.push_back(c.text);
    return choices_text(texts);
  }
  // `must be "a", "b" or "c"`.
  static std::string choices_text(const std::vector<std::string_view>& texts);

  // A name that other keys and the output refer to (wall, material): letters, digits, '_', '-'
  // and '.' only, because it becomes part of history.csv column names and of file names.
  std::string name(const std::string& key, const std::string& fallback, const std::string& what);
  static bool is_safe_name(const std::string& name);

  // An array of non-empty strings (empty array when absent).
  std::vector<std::string> string_list(const std::string& key, const std::string& valid);
  // A non-empty string or a non-empty array of them (empty when absent).
  std::vector<std::string> strings(const std::string& key, const std::string& valid);

  Vec3 vec3(const std::string& key, const Vec3& fallback, const std::string& unit);
  Vec3 required_vec3(const std::string& key, const std::string& unit);
  Vec3 vec3_of(const std::string& key, const toml::node& node, const std::string& unit);
  Vec3 unit_vec3(const std::string& key, const Vec3& fallback);

  // Rejects keys that were never asked for, listing the valid ones.
  void finish() const;

  const std::string& file() const { return file_; }
  const std::string& where() const { return where_; }

 private:
  double finite_number(const std::string& key, const toml::node& node, const std::string& valid);
  template <typename E>
  E choice_of(const std::string& key, std::initializer_list<Choice<E>> choices,
              const std::string& valid) {
    const std::string text = string(key, "", valid.empty() ? choices_text(choices) : valid);
    for (const Choice<E>& c : choices) {
      if (c.text == text) return c.value;
    }
    fail(key, "\"" + text + "\"", valid.empty() ? choices_text(choices) : valid);
  }

  const toml::table& table_;
  std::string file_;
  std::string where_;
  std::set<std::string> known_;
};

// Checks for numbers that most keys share.
inline const auto positive = [](double v) { return v > 0.0; };
inline const auto non_negative = [](double v) { return v >= 0.0; };
inline const auto any_value = [](double) { return true; };

}  // namespace micpdem
