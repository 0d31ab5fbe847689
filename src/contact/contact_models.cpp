#include "contact/contact_models.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace micpdem {

namespace {

double linear_normal_tangent(const NormalShearParameters& p, double) { return p.normal_stiffness; }

// k u^2 / 2 and F_s^2 / 2 k_s.
double linear_elastic_energy(const NormalShearParameters& p, const ContactHistory& h) {
  double e = 0.5 * p.normal_stiffness * h.penetration * h.penetration;
  if (p.shear_stiffness > 0) e += 0.5 * h.shear_force.squaredNorm() / p.shear_stiffness;
  return e;
}

// F_n = K u^1.5 (contact_law.hpp): dF_n/du = 1.5 K sqrt(u).
double hertz_normal_tangent(const NormalShearParameters& p, double penetration) {
  return 1.5 * p.normal_stiffness * std::sqrt(std::max(penetration, 0.0));
}

// 2/5 K u^2.5 and F_s^2 / 2 k_t(u), k_t = shear_stiffness sqrt(u).
double hertz_elastic_energy(const NormalShearParameters& p, const ContactHistory& h) {
  const double u = std::max(h.penetration, 0.0), root = std::sqrt(u);
  double e = 0.4 * p.normal_stiffness * u * u * root;
  if (p.shear_stiffness > 0 && root > 0) {
    e += 0.5 * h.shear_force.squaredNorm() / (p.shear_stiffness * root);
  }
  return e;
}

}  // namespace

const std::vector<ContactModelRow>& contact_models() {
  using Model = Material::ContactModel;
  static const std::vector<ContactModelRow> rows = {
      {Model::kLinear, "linear",
       {"stiffness_ratio", "rolling_stiffness_coefficient", "twist_stiffness_coefficient"}, true,
       true, TimeStepRule::kSpringOscillation, linear_normal_tangent, linear_elastic_energy},
      {Model::kHertzMindlin, "hertz_mindlin", {"poisson_ratio"}, false, false,
       TimeStepRule::kRayleighWave, hertz_normal_tangent, hertz_elastic_energy},
  };
  return rows;
}

const ContactModelRow& contact_model_row(Material::ContactModel model) {
  for (const ContactModelRow& row : contact_models()) {
    if (row.model == model) return row;
  }
  throw std::logic_error("contact model without a row in contact_models()");
}

const ContactModelRow& scene_contact_model(const MaterialTable& materials) {
  if (materials.size() == 0) return contact_models().front();
  return contact_model_row(materials[0].contact_model);
}

}  // namespace micpdem
