#include <fmt/format.h>

#include "core/error.hpp"
#include "io/scenario/sections.hpp"

namespace micpdem::scenario_sections {

namespace {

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
  using Model = Material::ContactModel;
  m.contact_model = r.choice("contact_model", Model::kLinear,
                             {{"linear", Model::kLinear}, {"hertz_mindlin", Model::kHertzMindlin}});
  m.poisson_ratio = r.number(
      "poisson_ratio", 0.25, [](double v) { return v >= 0.0 && v < 0.5; },
      "must be a number in [0, 0.5) (hertz_mindlin: E* and G* from contact_modulus = E)");
  if (m.contact_model == Model::kHertzMindlin) {
    // The linear law's stiffness keys have no meaning for Hertz-Mindlin, and its contacts carry
    // no moments (docs/contact-models.md).
    for (const char* key : {"stiffness_ratio", "rolling_stiffness_coefficient",
                            "twist_stiffness_coefficient"}) {
      if (r.has(key)) {
        r.fail_node(key, "must be absent with contact_model = \"hertz_mindlin\" (it takes "
                         "poisson_ratio and has no rolling or twisting stiffness)");
      }
    }
  } else if (r.has("poisson_ratio")) {
    r.fail_node("poisson_ratio", "must be absent with the linear contact law (it takes "
                                 "stiffness_ratio); give contact_model = \"hertz_mindlin\" to use it");
  }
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
