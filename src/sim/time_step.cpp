#include "sim/time_step.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include "contact/contact_law.hpp"

namespace micpdem {

CriticalTimeStep estimate_critical_time_step(const ParticleStore& p, const MaterialTable& materials,
                                             const std::vector<Wall>& walls) {
  CriticalTimeStep out;
  out.translational = out.rotational = std::numeric_limits<double>::infinity();
  double r_max = 0;
  std::set<MaterialIndex> sphere_materials;
  for (std::size_t i = 0; i < p.size(); ++i) {
    r_max = std::max(r_max, p.radius[i]);
    sphere_materials.insert(p.material[i]);
  }
  std::set<MaterialIndex> wall_materials;
  for (const Wall& w : walls) wall_materials.insert(w.material);

  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.fixed[i]) continue;
    const double r = p.radius[i];
    double kn = 0, krot = 0;
    auto consider = [&](MaterialIndex other, double other_radius) {
      const ContactParameters c =
          make_contact_parameters(materials.pair(p.material[i], other), r, other_radius, p.mass[i]);
      kn = std::max(kn, c.normal_stiffness);
      krot = std::max(krot, c.shear_stiffness * r * r + c.rolling_stiffness + c.twist_stiffness);
    };
    for (MaterialIndex m : sphere_materials) consider(m, r_max);
    for (MaterialIndex m : wall_materials) consider(m, r);
    if (kn > 0) out.translational = std::min(out.translational, std::sqrt(p.mass[i] / kn));
    if (krot > 0) out.rotational = std::min(out.rotational, std::sqrt(p.inertia[i] / krot));
  }
  out.value = std::min(out.translational, out.rotational);
  return out;
}

}  // namespace micpdem
