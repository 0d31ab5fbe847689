#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

#include "contact/contact_law.hpp"
#include "materials/material.hpp"
#include "particles/particle_store.hpp"
#include "walls/wall.hpp"

namespace micpdem {

// Per-entry contact data that lives alongside a neighbour list (pairs or sphere-wall entries). The
// moment arrays stay empty in a scene whose materials have no rolling or twisting stiffness.
struct ContactSlots {
  std::vector<ContactHistory> history;
  std::vector<NormalShearParameters> parameters;
  std::vector<MomentHistory> moment_history;
  std::vector<MomentParameters> moment_parameters;
  std::vector<std::uint8_t> active;  // 1 while the bodies overlap (parameters valid)
  // Sizes for a new list; entries are initialised when a contact starts, so only `active` is set.
  void prepare(std::size_t n, bool moments) {
    active.assign(n, 0);
    history.resize(n);
    parameters.resize(n);
    moment_history.resize(moments ? n : 0);
    moment_parameters.resize(moments ? n : 0);
  }
  bool has_moments() const { return !moment_parameters.empty(); }
};

// Starts the contact of entry e afresh: no history, the given parameters.
inline void start_contact(ContactSlots& slots, std::size_t e, const ContactParameters& params) {
  slots.active[e] = 1;
  slots.history[e] = ContactHistory{};
  slots.parameters[e] = params;
  if (slots.has_moments()) {
    slots.moment_history[e] = MomentHistory{};
    slots.moment_parameters[e] = params;
  }
}

// Contact parameters of spheres i and j (storage indices) from their materials and radii (YADE
// Ip2 semantics); a fixed sphere acts as an infinite mass, so a restitution holds against it too.
inline ContactParameters sphere_pair_contact_parameters(const MaterialTable& materials,
                                                        const ParticleStore& p, std::size_t i,
                                                        std::size_t j) {
  const bool fixed_1 = p.fixed[i], fixed_2 = p.fixed[j];
  const double m1 = p.mass[i], m2 = p.mass[j];
  const double effective_mass =
      fixed_1 ? (fixed_2 ? 0.0 : m2) : (fixed_2 ? m1 : m1 * m2 / (m1 + m2));
  return make_contact_parameters(materials.pair(p.material[i], p.material[j]), p.radius[i],
                                 p.radius[j], effective_mass);
}

// Contact parameters of sphere i against `wall`: the wall takes the sphere's radius (YADE
// Ig2_Wall_Sphere) and an infinite mass.
inline ContactParameters sphere_wall_contact_parameters(const MaterialTable& materials,
                                                        const ParticleStore& p, std::size_t i,
                                                        const Wall& wall) {
  const double r = p.radius[i];
  return make_contact_parameters(materials.pair(wall.material, p.material[i]), r, r,
                                 p.fixed[i] ? 0.0 : p.mass[i], true);
}

}  // namespace micpdem
