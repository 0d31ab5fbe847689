#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.hpp"
#include "io/scenario/sections.hpp"

namespace micpdem::scenario_sections {

namespace {

// parameters = "table": a level -> parameter CSV, how it is read, and its column multipliers.
void read_bond_table(TableReader& r, const toml::table& t, const std::filesystem::path& folder,
                     BondConfig& b) {
  const std::string& file = r.file();
  const std::string table = r.required_string("table",
                                              "must be the path of a level -> bond parameter "
                                              "CSV (e.g. data/cementation_bond_params.csv)");
  b.table = folder / table;
  if (!std::filesystem::is_regular_file(b.table)) {
    r.fail("table", "\"" + table + "\"", "file not found at " + b.table.string());
  }
  b.interpolation = r.choice(
      "interpolation", LevelInterpolation::kLinear,
      {{"linear", LevelInterpolation::kLinear}, {"logarithmic", LevelInterpolation::kLogarithmic}});
  // A value that is not a string keeps its shorter message of before choice() (messages are
  // kept byte for byte).
  r.string("friction", "", "must be \"sliding_coefficient\" or \"friction_angle\"");
  b.friction_from_angle =
      r.choice("friction", false, {{"sliding_coefficient", false}, {"friction_angle", true}},
               "must be \"sliding_coefficient\" or \"friction_angle\" (table column to use)");
  b.bond_zero_level = r.boolean("bond_zero_level", false);
  // Both sections list table columns: table_scale a multiplier (> 0), table_scale_exponent a
  // level exponent (finite, |p| <= 10).
  const auto read_column_numbers = [&](const char* section, const char* what, auto valid_value,
                                       std::vector<std::pair<std::string, double>>& into) {
    if (!r.has(section)) return;
    const toml::table* scale = t.get(section)->as_table();
    const std::string valid = fmt::format("must be a table of column = {}, columns: {}", what,
                                          fmt::join(BondTable::scalable_columns(), ", "));
    if (scale == nullptr) r.fail(section, "(not a table)", valid);
    for (const auto& [key, node] : *scale) {
      const std::string name(key.str());
      const auto& names = BondTable::scalable_columns();
      const std::optional<double> v = node.template value<double>();
      if (std::find(names.begin(), names.end(), name) == names.end() || !v || !std::isfinite(*v) ||
          !valid_value(*v)) {
        throw InputError(fmt::format("{}: [bonds.{}] key '{}' = {}: {}", file, section, name,
                                     describe(node), valid));
      }
      into.emplace_back(name, *v);
    }
  };
  read_column_numbers("table_scale", "multiplier (> 0)", [](double v) { return v > 0; },
                      b.table_scale);
  read_column_numbers("table_scale_exponent", "level exponent (-10 to 10)",
                      [](double v) { return std::abs(v) <= 10.0; }, b.table_scale_exponent);
}

// parameters = "explicit": one set of bond parameters for every bond.
void read_explicit_bond_parameters(TableReader& r, BondConfig& b) {
  b.normal_cohesion = r.required_number(
      "normal_cohesion", non_negative, "must be a number >= 0 (Pa; tensile strength C_n min(R)^2)");
  b.shear_cohesion = r.required_number("shear_cohesion", non_negative,
                                       "must be a number >= 0 (Pa; C_s min(R)^2 + F_n tan(phi))");
  b.contact_modulus =
      r.required_number("contact_modulus", positive, "must be a number > 0 (Pa; k_n = E_c R)");
  b.stiffness_ratio = r.number("stiffness_ratio", 0.25, non_negative, "must be a number >= 0");
  b.friction_angle = kDegree * r.number(
                                   "friction_angle_deg", 0.5 / kDegree,
                                   [](double v) { return v >= 0.0 && v < 90.0; },
                                   "must be a number in [0, 90) (degrees)");
  b.rolling_friction_coefficient =
      r.number("rolling_friction_coefficient", std::numeric_limits<double>::infinity(),
               non_negative, "must be a number >= 0 (plastic moment eta R |F_n|; omit: elastic)");
}

}  // namespace

// [bonds]: when and which pairs are bonded, and where their parameters come from.
BondConfig read_bonds(const toml::table& t, const std::string& file,
                      const std::filesystem::path& folder) {
  TableReader r(t, file, "[bonds]");
  BondConfig b;
  b.enabled = true;
  b.create_at_time = r.number("create_at_time", 0.0, non_negative, "must be a number >= 0 (s)");
  // Stiff bonds (e.g. from the unit cell) need a step far below what the loose grains need
  // while they are poured; this lets the pour run at the grains' step.
  const std::string valid_step =
      "must be a number > 0 (s): the time step from the creation of the bonds on, or \"auto\" "
      "([simulation] time_step_safety x the smaller of the grains' and the bonds' critical step)";
  const toml::node* step = r.get("time_step");
  if (step != nullptr && step->is_string()) {
    const std::string text = step->value_or(std::string());
    if (text != "auto") r.fail("time_step", "\"" + text + "\"", valid_step);
    b.time_step_auto = true;
  } else {
    b.time_step = r.number(
        "time_step", 0.0, [](double v) { return v > 0.0; }, valid_step);
  }
  b.distance_factor = r.number(
      "interaction_distance_factor", 1.0, [](double v) { return v >= 1.0 && v <= 3.0; },
      "must be a number in [1, 3] (pairs closer than factor * (R1 + R2) are bonded)");
  using Reference = BondConfig::Reference;
  b.reference = r.choice("reference", Reference::kKeepCompression,
                         {{"keep_compression", Reference::kKeepCompression},
                          {"stress_free", Reference::kStressFree},
                          {"yade", Reference::kYade}});
  b.moment_breakage = r.boolean("moment_breakage", false);
  const std::string valid_scaling =
      "must be \"stress\" (cohesions kept when grains are scaled) or \"bond_number\" "
      "(cohesions times the grain scale factor)";
  b.cohesion_scaling_bond_number = r.choice(
      "cohesion_scaling", false, {{"stress", false}, {"bond_number", true}}, valid_scaling);
  b.strength_weibull_modulus = r.number(
      "strength_weibull_modulus", 0.0, [](double v) { return v >= 0.5 && v <= 100.0; },
      "must be a number in [0.5, 100]: the Weibull modulus of the bond-to-bond spread of strengths "
      "(smaller: wider spread); omit it for every bond at the table's strength");
  b.fragile = r.boolean("fragile", true);
  if (r.has("max_plastic_separation_ratio")) {
    const double ratio = r.number(
        "max_plastic_separation_ratio", 0.0, [](double v) { return v >= 0.0 && v <= 10.0; },
        "must be a number in [0, 10]: the plastic normal separation of a non-fragile bond, as a "
        "fraction of the smaller radius, at which it breaks (omit it: never)");
    if (b.fragile) {
      r.fail("max_plastic_separation_ratio", fmt::format("{}", ratio),
             "applies to non-fragile bonds only: set fragile = false with it");
    }
    b.max_plastic_separation_ratio = ratio;
  }
  b.walls = r.string_list("walls",
                          "must be an array of wall names (grains touching them are bonded to "
                          "them); [] or absent: no wall bonds");
  b.level_rule =
      r.choice("level_rule", LevelRule::kMin,
               {{"min", LevelRule::kMin}, {"mean", LevelRule::kMean}, {"max", LevelRule::kMax}});
  b.rolling_stiffness_given = r.has("rolling_stiffness_coefficient");
  b.twist_stiffness_given = r.has("twist_stiffness_coefficient");
  b.rolling_stiffness_coefficient =
      r.number("rolling_stiffness_coefficient", 0.0, non_negative,
               "must be a number >= 0 (k_r = coeff * k_s * R1 * R2 on bonds)");
  b.twist_stiffness_coefficient =
      r.number("twist_stiffness_coefficient", 0.0, non_negative,
               "must be a number >= 0 (k_tw = coeff * k_s * R1 * R2 on bonds)");
  b.twist_friction_given = r.has("twist_friction_coefficient");
  b.twist_friction_coefficient = r.number(
      "twist_friction_coefficient", std::numeric_limits<double>::infinity(), non_negative,
      "must be a number >= 0 (plastic twisting moment eta_tw min(R) |F_n|; omit: elastic)");
  b.explicit_parameters = r.choice("parameters", false, {{"table", false}, {"explicit", true}});
  if (b.explicit_parameters) {
    read_explicit_bond_parameters(r, b);
  } else {
    read_bond_table(r, t, folder, b);
  }
  r.finish();
  return b;
}

}  // namespace micpdem::scenario_sections
