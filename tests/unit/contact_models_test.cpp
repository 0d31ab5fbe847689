// The contact-model registry (contact/contact_models.hpp): one row per model, and each row's
// stiffness and energy consistent with its evaluator (F_n = dE/du, dF_n/du = the tangent).
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>

#include "contact/contact_law.hpp"
#include "contact/contact_models.hpp"

namespace micpdem {
namespace {

Material model_material(Material::ContactModel model) {
  Material m;
  m.name = "m";
  m.density = 2650;
  m.contact_modulus = 7e9;
  m.friction_angle = 0.5;
  m.contact_model = model;
  return m;
}

// The normal force of the model's evaluator at overlap u, at rest.
double normal_force(const ContactModelRow& row, const ContactParameters& p, double u) {
  ContactKinematics k{Vec3::UnitZ(), u, Vec3::Zero(), 0.0, Vec3::Zero(), Vec3::Zero()};
  ContactHistory h;
  const ContactForce f = row.model == Material::ContactModel::kHertzMindlin
                             ? evaluate_hertz_mindlin_contact(p, k, h, 1e-7)
                             : evaluate_contact(p, nullptr, k, h, nullptr, 1e-7);
  return f.force.dot(Vec3::UnitZ());
}

TEST(ContactModels, EveryModelHasOneRowWithItsOwnNameAndKeys) {
  const auto& rows = contact_models();
  ASSERT_FALSE(rows.empty());
  EXPECT_EQ(rows.front().model, Material::ContactModel::kLinear);  // the default first
  std::set<std::string> names, keys;
  for (const ContactModelRow& row : rows) {
    EXPECT_TRUE(names.insert(row.name).second) << row.name;
    EXPECT_EQ(&contact_model_row(row.model), &row);
    for (const std::string& key : row.keys) EXPECT_TRUE(keys.insert(key).second) << key;
  }
  for (auto model : {Material::ContactModel::kLinear, Material::ContactModel::kHertzMindlin}) {
    EXPECT_NO_THROW(contact_model_row(model));
  }
}

TEST(ContactModels, TangentAndEnergyAreThoseOfTheEvaluatorsForce) {
  for (const ContactModelRow& row : contact_models()) {
    SCOPED_TRACE(row.name);
    const MaterialTable table({model_material(row.model)});
    const ContactParameters p = make_contact_parameters(table.pair(0, 0), 2e-4, 3e-4, 1e-7);
    for (double u : {1e-7, 1e-6, 4e-6}) {
      const double du = 1e-4 * u;
      ContactHistory h;
      auto energy = [&](double x) {
        h.penetration = x;
        return row.elastic_energy(p, h);
      };
      const double force = normal_force(row, p, u);
      ASSERT_GT(force, 0);
      // F_n = dE/du and dF_n/du = the row's tangent, by central differences.
      EXPECT_NEAR((energy(u + du) - energy(u - du)) / (2 * du), force, 1e-6 * force);
      const double tangent = row.normal_tangent(p, u);
      const double df = (normal_force(row, p, u + du) - normal_force(row, p, u - du)) / (2 * du);
      EXPECT_NEAR(tangent, df, 1e-6 * tangent);
    }
  }
}

}  // namespace
}  // namespace micpdem
