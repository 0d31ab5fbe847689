#include "sim/time_step.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include "contact/contact_law.hpp"
#include "contact/contact_models.hpp"
#include "sim/simulation.hpp"

namespace micpdem {

CriticalTimeStep estimate_critical_time_step(const ParticleStore& p, const MaterialTable& materials,
                                             const std::vector<Wall>& walls, double local_damping) {
  CriticalTimeStep out;
  out.normal = out.tangential = std::numeric_limits<double>::infinity();
  double r_max = 0;
  std::set<MaterialIndex> sphere_materials;
  for (std::size_t i = 0; i < p.size(); ++i) {
    r_max = std::max(r_max, p.radius[i]);
    sphere_materials.insert(p.material[i]);
  }
  std::set<MaterialIndex> wall_materials;
  for (const Wall& w : walls) wall_materials.insert(w.material);
  // Cundall damping amplifies a decelerating force by (1 + lambda).
  const double cundall_factor = 1.0 / std::sqrt(1.0 + local_damping);

  // Hertz-Mindlin has no fixed stiffness: the Rayleigh-wave time of the smallest grain,
  // pi R sqrt(rho / G) / (0.1631 nu + 0.8766), G = E / (2 (1 + nu)), as LIGGGHTS and EDEM
  // estimate it (one step is a fraction of it: time_step_safety).
  if (scene_contact_model(materials).time_step == TimeStepRule::kRayleighWave) {
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p.fixed[i]) continue;
      const Material& m = materials[p.material[i]];
      const double shear_modulus = m.contact_modulus / (2.0 * (1.0 + m.poisson_ratio));
      const double rayleigh = M_PI * p.radius[i] * std::sqrt(m.density / shear_modulus) /
                              (0.1631 * m.poisson_ratio + 0.8766);
      if (!std::isfinite(rayleigh)) out.overflow = true;
      out.normal = std::min(out.normal, rayleigh);
    }
    out.tangential = out.normal;
    out.value = out.overflow ? 0.0 : out.normal;
    return out;
  }
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.fixed[i]) continue;
    const double r = p.radius[i], m = p.mass[i], inertia = p.inertia[i];
    auto consider = [&](MaterialIndex other, double other_radius) {
      // Against an infinite mass: the stiffest case for this particle's own motion.
      const ContactParameters c =
          make_contact_parameters(materials.pair(p.material[i], other), r, other_radius, m);
      const double omega_t_sq = c.shear_stiffness * (1.0 / m + r * r / inertia) +
                                (c.rolling_stiffness + c.twist_stiffness) / inertia;
      if (!std::isfinite(c.normal_stiffness) || !std::isfinite(omega_t_sq) ||
          !std::isfinite(c.normal_damping)) {
        out.overflow = true;
        return;
      }
      if (c.normal_stiffness > 0) {
        const double zeta = c.normal_damping / (2.0 * std::sqrt(c.normal_stiffness * m));
        const double dt = std::sqrt(m / c.normal_stiffness) *
                          (std::sqrt(1.0 + zeta * zeta) - zeta) * cundall_factor;
        out.normal = std::min(out.normal, dt);
      }
      if (omega_t_sq > 0) {
        out.tangential = std::min(out.tangential, cundall_factor / std::sqrt(omega_t_sq));
      }
    };
    for (MaterialIndex mat : sphere_materials) consider(mat, r_max);
    for (MaterialIndex mat : wall_materials) consider(mat, r);
  }
  out.value = out.overflow ? 0.0 : std::min(out.normal, out.tangential);
  return out;
}

double estimate_bond_critical_time_step(const Simulation& sim) {
  double dt = std::numeric_limits<double>::infinity();
  const ParticleStore& p = sim.particles();
  const BondSlots& bonds = sim.bonds();
  const double cundall_factor = 1.0 / std::sqrt(1.0 + sim.settings().local_damping);
  for (std::size_t b = 0; b < bonds.size(); ++b) {
    const BondParameters& bp = bonds.parameters[b];
    for (ParticleId id : {bonds.id_1[b], bonds.id_2[b]}) {
      const std::uint32_t i = p.index_of(id);
      if (p.fixed[i]) continue;
      const double m = p.mass[i], r = p.radius[i], inertia = p.inertia[i];
      if (bp.normal_stiffness > 0) dt = std::min(dt, std::sqrt(m / bp.normal_stiffness));
      const double omega_t_sq = bp.shear_stiffness * (1.0 / m + r * r / inertia) +
                                (bp.rolling_stiffness + bp.twist_stiffness) / inertia;
      if (omega_t_sq > 0) dt = std::min(dt, 1.0 / std::sqrt(omega_t_sq));
    }
  }
  return dt * cundall_factor;
}

}  // namespace micpdem
