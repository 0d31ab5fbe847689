#include <fmt/format.h>

#include <algorithm>

#include "contact/contact_models.hpp"
#include "core/error.hpp"
#include "io/scenario/sections.hpp"

namespace micpdem::scenario_sections {

namespace {

// contact_model: one of the rows of contact_models() (contact/contact_models.hpp).
Material::ContactModel read_contact_model(TableReader& r) {
  const std::vector<ContactModelRow>& rows = contact_models();
  if (!r.has("contact_model")) return rows.front().model;
  const std::string name = r.string("contact_model", "", "must name a contact model");
  std::string valid;
  for (const ContactModelRow& row : rows) {
    if (name == row.name) return row.model;
    valid += fmt::format("{}\"{}\"", valid.empty() ? "" : ", ", row.name);
  }
  r.fail_node("contact_model", "must be one of " + valid);
}

// A key that only another model takes has no meaning for this one: refused, naming who takes it.
void refuse_other_models_keys(TableReader& r, Material::ContactModel model) {
  const ContactModelRow& own = contact_model_row(model);
  for (const ContactModelRow& other : contact_models()) {
    if (other.model == model) continue;
    for (const std::string& key : other.keys) {
      if (std::find(own.keys.begin(), own.keys.end(), key) != own.keys.end() || !r.has(key)) {
        continue;
      }
      std::string takes;
      for (const std::string& k : own.keys) takes += (takes.empty() ? "" : ", ") + k;
      r.fail_node(key, fmt::format("must be absent with contact_model = \"{}\" (it takes {}; "
                                   "contact_model = \"{}\" takes {})",
                                   own.name, takes.empty() ? "none of them" : takes, other.name,
                                   key));
    }
  }
}

Material read_material(TableReader& r) {
  Material m;
  if (!r.has("name")) r.fail_missing("name", "must be a string naming the material");
  m.name = r.name("name", "", "the material's name");
  m.density = r.required_number("density", positive, "must be a number > 0 (kg/m^3)");
  m.contact_modulus =
      r.required_number("contact_modulus", positive, "must be a number > 0 (Pa; k_n = E_c R)");
  m.stiffness_ratio =
      r.number("stiffness_ratio", 0.25, non_negative, "must be a number >= 0 (k_s/k_n)");
  m.friction_angle = kDegree * r.number(
                                   "friction_angle_deg", 0.5 / kDegree,
                                   [](double v) { return v >= 0.0 && v < 90.0; },
                                   "must be a number in [0, 90) (degrees)");
  m.rolling_stiffness_coefficient =
      r.number("rolling_stiffness_coefficient", 0.0, non_negative,
               "must be a number >= 0 (k_r = coeff * k_s * R1 * R2; 0: no rolling moment)");
  m.rolling_friction_coefficient = r.number(
      "rolling_friction_coefficient", std::numeric_limits<double>::infinity(), non_negative,
      "must be a number >= 0 (|M_r| <= coeff * R * |F_n|; omit the key for an elastic moment)");
  m.twist_stiffness_coefficient =
      r.number("twist_stiffness_coefficient", 0.0, non_negative,
               "must be a number >= 0 (k_tw = coeff * k_s * R1 * R2; 0: no twisting moment)");
  m.twist_friction_coefficient = r.number(
      "twist_friction_coefficient", std::numeric_limits<double>::infinity(), non_negative,
      "must be a number >= 0 (|M_tw| <= coeff * R * |F_n|; omit the key for an elastic moment)");
  m.normal_restitution = r.number(
      "normal_restitution", 1.0, [](double v) { return v > 0.0 && v <= 1.0; },
      "must be a number in (0, 1] (1: no viscous damping)");
  m.contact_model = read_contact_model(r);
  m.poisson_ratio = r.number(
      "poisson_ratio", 0.25, [](double v) { return v >= 0.0 && v < 0.5; },
      "must be a number in [0, 0.5) (hertz_mindlin: E* and G* from contact_modulus = E)");
  refuse_other_models_keys(r, m.contact_model);
  r.finish();
  return m;
}

}  // namespace

// Every [[material]]; at least one, names unique.
std::vector<Material> read_materials(const toml::table& root, const std::string& file) {
  const auto materials = table_array(root, "material", file);
  if (materials.empty()) {
    throw InputError(fmt::format("{}: no [[material]] table: define at least one material", file));
  }
  std::vector<Material> out;
  std::set<std::string> material_names;
  for (std::size_t i = 0; i < materials.size(); ++i) {
    TableReader r(*materials[i], file, fmt::format("[[material]] #{}", i + 1));
    Material m = read_material(r);
    if (!material_names.insert(m.name).second) {
      r.fail("name", "\"" + m.name + "\"", "must be unique among materials");
    }
    out.push_back(m);
  }
  return out;
}

std::set<std::string> material_names(const std::vector<Material>& materials) {
  std::set<std::string> names;
  for (const Material& m : materials) names.insert(m.name);
  return names;
}

void check_material(TableReader& r, const std::string& key, const std::string& name,
                    const std::set<std::string>& materials) {
  if (materials.count(name)) return;
  std::string valid;
  for (const auto& n : materials) valid += (valid.empty() ? "" : ", ") + n;
  r.fail(key, "\"" + name + "\"", "must name a [[material]]: one of " + valid);
}

}  // namespace micpdem::scenario_sections
