#include "lab/stress.hpp"

namespace micpdem {

Eigen::Matrix3d love_weber_stress(const Simulation& sim, double volume) {
  Eigen::Matrix3d s = Eigen::Matrix3d::Zero();
  const ParticleStore& p = sim.particles();
  const NeighborList& nl = sim.neighbors();
  const ContactSlots& pairs = sim.pair_contacts();
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (std::uint32_t e = nl.pair_start[i]; e < nl.pair_start[i + 1]; ++e) {
      if (!pairs.active[e]) continue;
      const ContactHistory& h = pairs.history[e];
      const Vec3 branch = p.position[nl.pair_partner[e]] - p.position[i];
      s += branch * (h.normal_force * h.normal + h.shear_force).transpose();
    }
    const ContactSlots& walls = sim.wall_contacts();
    for (std::uint32_t e = nl.wall_start[i]; e < nl.wall_start[i + 1]; ++e) {
      if (!walls.active[e]) continue;
      const ContactHistory& h = walls.history[e];
      const Vec3 branch = (p.radius[i] - 0.5 * h.penetration) * h.normal;
      s += branch * (h.normal_force * h.normal + h.shear_force).transpose();
    }
  }
  const BondSlots& bonds = sim.bonds();
  for (std::size_t b = 0; b < bonds.size(); ++b) {
    if (!bonds.intact[b] && !bonds.sliding[b]) continue;
    const BondState& st = bonds.state[b];
    const Vec3 branch =
        p.position[p.index_of(bonds.id_2[b])] - p.position[p.index_of(bonds.id_1[b])];
    s += branch * (st.normal_force * st.normal + st.shear_force).transpose();
  }
  const WallBondSlots& wall_bonds = sim.wall_bonds();
  for (std::size_t b = 0; b < wall_bonds.size(); ++b) {
    if (!wall_bonds.intact[b] && !wall_bonds.sliding[b]) continue;
    const BondState& st = wall_bonds.state[b];
    const std::uint32_t i = p.index_of(wall_bonds.id[b]);
    const Vec3 branch = (p.radius[i] - st.reference_penetration) * st.normal;
    s += branch * (st.normal_force * st.normal + st.shear_force).transpose();
  }
  s = 0.5 * (s + s.transpose()).eval();
  return s / volume;
}

}  // namespace micpdem
