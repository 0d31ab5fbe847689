#pragma once
#include <string>
#include <vector>

#include "contact/contact_law.hpp"
#include "materials/material.hpp"

namespace micpdem {

// How the critical time step of a scene of this model is estimated (sim/time_step.cpp).
enum class TimeStepRule {
  kSpringOscillation,  // linear springs: the oscillation period of each sphere's stiffest contact
  kRayleighWave,       // no fixed stiffness: the Rayleigh-wave time of the smallest grain
};

// One row per contact model that a scenario can name (`[[material]] contact_model`): what the
// engine needs of it outside the force loop. Inside the loop Simulation::evaluate branches once
// per scene on Material::ContactModel, so that the default law compiles to its inline path.
//
// Adding a model (docs/ARCHITECTURE.md, "Adding a contact law"): its evaluator next to
// contact_law.hpp; its row in contact_models.cpp; its pair constants in MaterialTable and
// make_contact_parameters; its branch in Simulation::evaluate.
struct ContactModelRow {
  Material::ContactModel model;
  const char* name;               // the value of contact_model
  std::vector<std::string> keys;  // [[material]] keys only this model takes (others refuse them)
  bool moments;                   // rolling and twisting moments
  bool bonds;                     // allowed with [bonds] (the bonds' hand-over uses the linear law)
  TimeStepRule time_step;
  // dF_n/du of a contact in touch at overlap u >= 0 (the servo's wall stiffness).
  double (*normal_tangent)(const NormalShearParameters& parameters, double penetration);
  // Elastic energy in the normal and shear springs of a contact in touch.
  double (*elastic_energy)(const NormalShearParameters& parameters, const ContactHistory& history);
};

// Every model, the default (linear) first.
const std::vector<ContactModelRow>& contact_models();
const ContactModelRow& contact_model_row(Material::ContactModel model);
// The model of a scene's materials (they take one model; the scenario loader checks it).
const ContactModelRow& scene_contact_model(const MaterialTable& materials);

}  // namespace micpdem
