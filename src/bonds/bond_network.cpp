#include "bonds/bond_network.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "contact/geometry.hpp"

namespace micpdem {

namespace {

constexpr std::uint32_t kNoEntry = 0xffffffffu;

// State of a new bond at overlap `penetration` (negative: a gap), made on the contact `existing`
// (nullptr: none in touch). The normal-force reference follows BondCreation::Reference;
// keep_compression and yade keep an existing contact's shear force (YADE 2023.02a bonding does not
// touch it), stress_free starts from zero.
BondState initial_bond_state(BondCreation::Reference reference, double penetration,
                             const ContactHistory* existing) {
  BondState state;
  switch (reference) {
    case BondCreation::Reference::kStressFree:
      state.reference_penetration = penetration;
      return state;
    case BondCreation::Reference::kKeepCompression:
      state.reference_penetration = std::min(penetration, 0.0);  // unp = min(u_n, 0)
      break;
    case BondCreation::Reference::kYade:
      break;  // unp = 0
  }
  if (existing) {
    state.shear_force = existing->shear_force;
    state.normal = existing->normal;
  }
  return state;
}

// The contact in touch on the entries [first, last) whose key is `key`, or nullptr.
template <typename Key, typename KeyOf>
const ContactHistory* touching_contact(const ContactSlots& slots, std::uint32_t first,
                                       std::uint32_t last, Key key, KeyOf key_of) {
  const ContactHistory* existing = nullptr;
  for (std::uint32_t e = first; e < last; ++e) {
    if (key_of(e) == key && slots.active[e]) existing = &slots.history[e];
  }
  return existing;
}

// The frictional contact law of a sliding bond: the bond's stiffnesses and friction, the bodies'
// moment law, no dashpot (YADE's cohesive-frictional law has none).
ContactParameters sliding_contact_parameters(const BondParameters& bond,
                                             ContactParameters material) {
  material.normal_stiffness = bond.normal_stiffness;
  material.shear_stiffness = bond.shear_stiffness;
  material.friction_coefficient = bond.friction_coefficient;
  material.normal_damping = 0.0;
  return material;
}

// A bond that broke in shear or bending keeps its interaction: with a non-zero normal reference
// the bond slot goes on as that contact (YADE keeps unp) until u_n < u_ref, its entry skipped.
// Returns false where the entry's own law takes over instead (a zero reference, or tension).
bool start_sliding(BondBreak broken, BondState& state, const BondParameters& bond,
                   const ContactParameters& material, std::size_t b, std::size_t count,
                   std::vector<ContactParameters>& sliding_parameters, std::uint8_t& sliding) {
  if (broken == BondBreak::kTension || state.reference_penetration == 0.0) return false;
  if (sliding_parameters.empty()) sliding_parameters.resize(count);
  sliding_parameters[b] = sliding_contact_parameters(bond, material);
  state.rolling_moment.setZero();
  state.twist_moment.setZero();
  sliding = 1;
  return true;
}

// A bond broken in shear or bending while the bodies overlap continues as the frictional contact
// of its entry with the bond's stiffnesses and friction and its current forces (YADE keeps the
// interaction); with a zero reference this is exactly the sliding law above.
void hand_over(ContactSlots& slots, std::uint32_t e, ContactParameters material,
               const BondParameters& bond, const BondState& state, const Vec3& normal,
               double penetration) {
  material.normal_stiffness = bond.normal_stiffness;
  material.shear_stiffness = bond.shear_stiffness;
  material.friction_coefficient = bond.friction_coefficient;
  start_contact(slots, e, material);
  ContactHistory& h = slots.history[e];
  h.normal = normal;
  h.shear_force = state.shear_force;
  h.normal_force = state.normal_force;
  h.penetration = penetration;
}

}  // namespace

std::size_t BondNetwork::create(const BondCreation& rule, const BondFactory& make,
                                const BondScene& scene, double skin) {
  const ParticleStore& p = scene.particles;
  // Candidate pairs from a list whose skin reaches factor * (R1 + R2).
  double max_radius = 0;
  for (double r : p.radius) max_radius = std::max(max_radius, r);
  NeighborList candidates;
  candidates.build(p, {}, std::max(skin, (rule.distance_factor - 1.0) * 2.0 * max_radius));
  struct NewBond {
    ParticleId a, b;
    std::uint32_t i, j;
    double distance;
  };
  std::vector<NewBond> found;
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (std::uint32_t e = candidates.pair_start[i]; e < candidates.pair_start[i + 1]; ++e) {
      const std::uint32_t j = candidates.pair_partner[e];
      const double distance = (p.position[j] - p.position[i]).norm();
      if (distance <= rule.distance_factor * (p.radius[i] + p.radius[j])) {
        found.push_back({p.id[i], p.id[j], static_cast<std::uint32_t>(i), j, distance});
      }
    }
  }
  // Bond order fixes the summation order of bond forces: make it independent of storage order.
  std::sort(found.begin(), found.end(),
            [](const NewBond& x, const NewBond& y) { return x.a != y.a ? x.a < y.a : x.b < y.b; });
  std::size_t created = create_wall_bonds(rule, make, scene);
  const NeighborList& nl = scene.neighbors;
  for (const NewBond& nb : found) {
    const std::optional<BondParameters> params = make(nb.a, nb.b);
    if (!params) continue;
    const ContactHistory* existing =
        touching_contact(scene.pair_contacts, nl.pair_start[nb.i], nl.pair_start[nb.i + 1], nb.b,
                         [&](std::uint32_t e) { return nl.pair_partner_id[e]; });
    const double penetration = p.radius[nb.i] + p.radius[nb.j] - nb.distance;
    bonds_.id_1.push_back(nb.a);
    bonds_.id_2.push_back(nb.b);
    bonds_.parameters.push_back(*params);
    bonds_.state.push_back(initial_bond_state(rule.reference, penetration, existing));
    bonds_.intact.push_back(1);
    bonds_.sliding.push_back(0);
    ++created;
  }
  link(scene);
  return created;
}

std::size_t BondNetwork::create_wall_bonds(const BondCreation& rule, const BondFactory& make,
                                           const BondScene& scene) {
  struct NewWallBond {
    ParticleId id;
    std::uint16_t wall;
    std::uint32_t i;
    double penetration;
  };
  std::vector<NewWallBond> found;
  const ParticleStore& p = scene.particles;
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (const std::uint16_t w : rule.walls) {
      const Wall& wall = scene.walls[w];
      if (!wall.active) continue;
      const double reach = rule.distance_factor * p.radius[i];
      Vec3 normal;
      double distance;
      if (!wall.closest(p.position[i], reach, normal, distance) || distance > reach) continue;
      found.push_back({p.id[i], w, static_cast<std::uint32_t>(i), p.radius[i] - distance});
    }
  }
  std::sort(found.begin(), found.end(), [](const NewWallBond& x, const NewWallBond& y) {
    return x.id != y.id ? x.id < y.id : x.wall < y.wall;
  });
  std::size_t created = 0;
  const NeighborList& nl = scene.neighbors;
  for (const NewWallBond& nb : found) {
    const std::optional<BondParameters> params = make(nb.id, nb.id);
    if (!params) continue;
    const ContactHistory* existing =
        touching_contact(scene.wall_contacts, nl.wall_start[nb.i], nl.wall_start[nb.i + 1],
                         nb.wall, [&](std::uint32_t e) { return nl.wall_index[e]; });
    wall_bonds_.id.push_back(nb.id);
    wall_bonds_.wall.push_back(nb.wall);
    wall_bonds_.parameters.push_back(*params);
    wall_bonds_.state.push_back(initial_bond_state(rule.reference, nb.penetration, existing));
    wall_bonds_.intact.push_back(1);
    wall_bonds_.sliding.push_back(0);
    ++created;
  }
  return created;
}

std::size_t BondNetwork::intact_count() const {
  std::size_t n = 0;
  for (std::uint8_t v : bonds_.intact) n += v;
  for (std::uint8_t v : wall_bonds_.intact) n += v;
  return n;
}

void BondNetwork::link_wall_bonds(const BondScene& scene) {
  const NeighborList& nl = scene.neighbors;
  wall_entry_bonded_.assign(wall_bonds_.size() > 0 ? nl.wall_entry_count() : 0, 0);
  const std::size_t nb = wall_bonds_.size();
  wall_bond_index_.resize(nb);
  wall_bond_entry_.assign(nb, kNoEntry);
  for (std::size_t b = 0; b < nb; ++b) {
    const std::uint32_t i = scene.particles.index_of(wall_bonds_.id[b]);
    wall_bond_index_[b] = i;
    if (!wall_bonds_.intact[b] && !wall_bonds_.sliding[b]) continue;
    for (std::uint32_t e = nl.wall_start[i]; e < nl.wall_start[i + 1]; ++e) {
      if (nl.wall_index[e] != wall_bonds_.wall[b]) continue;
      wall_bond_entry_[b] = e;
      wall_entry_bonded_[e] = 1;
      scene.wall_contacts.active[e] = 0;
    }
  }
}

void BondNetwork::link(const BondScene& scene) {
  link_wall_bonds(scene);
  const NeighborList& nl = scene.neighbors;
  const std::size_t nb = bonds_.size();
  const std::size_t n = scene.particles.size();
  pair_bonded_.assign(nl.pair_count(), 0);
  if (nb == 0) return;
  bond_index_1_.resize(nb);
  bond_index_2_.resize(nb);
  bond_entry_.assign(nb, kNoEntry);
  results_.resize(nb);
  bond_start_.assign(n + 1, 0);
  for (std::size_t b = 0; b < nb; ++b) {
    const std::uint32_t i = scene.particles.index_of(bonds_.id_1[b]);
    const std::uint32_t j = scene.particles.index_of(bonds_.id_2[b]);
    bond_index_1_[b] = i;
    bond_index_2_[b] = j;
    ++bond_start_[i + 1];
    ++bond_start_[j + 1];
    if (!bonds_.intact[b] && !bonds_.sliding[b]) continue;
    // The pair entry (rows are sorted by partner id): an intact or sliding bond acts instead.
    const auto first = nl.pair_partner_id.begin() + nl.pair_start[i];
    const auto last = nl.pair_partner_id.begin() + nl.pair_start[i + 1];
    const auto it = std::lower_bound(first, last, bonds_.id_2[b]);
    if (it != last && *it == bonds_.id_2[b]) {
      const auto e = static_cast<std::uint32_t>(it - nl.pair_partner_id.begin());
      bond_entry_[b] = e;
      pair_bonded_[e] = 1;
      scene.pair_contacts.active[e] = 0;
    }
  }
  std::partial_sum(bond_start_.begin(), bond_start_.end(), bond_start_.begin());
  bond_list_.resize(2 * nb);
  std::vector<std::uint32_t> fill(bond_start_.begin(), bond_start_.end() - 1);
  for (std::uint32_t b = 0; b < nb; ++b) {
    bond_list_[fill[bond_index_1_[b]]++] = b;
    bond_list_[fill[bond_index_2_[b]]++] = b;
  }
}

bool BondNetwork::evaluate(std::size_t b, const ParticleStore& p, double dt) {
  BondResult& result = results_[b];
  result.broken = BondBreak::kNone;
  result.applied = false;
  result.ended = false;
  const bool sliding = !bonds_.intact[b] && bonds_.sliding[b];
  if (!bonds_.intact[b] && !sliding) return false;
  const std::uint32_t i = bond_index_1_[b], j = bond_index_2_[b];
  const Vec3 d = p.position[j] - p.position[i];
  const double sum = p.radius[i] + p.radius[j];
  const double distance = std::max(d.norm(), 1e-12 * sum);
  const ContactKinematics k = sphere_sphere_kinematics(p, i, j, d, distance);
  BondState& state = bonds_.state[b];
  ContactForce applied;
  if (sliding) {
    const ContactParameters& cp = sliding_parameters_[b];
    if (!evaluate_sliding_bond(cp, &cp, k, state, dt, applied)) {
      result.ended = true;
      return false;
    }
  } else {
    const BondForce f = evaluate_bond(bonds_.parameters[b], k, state, dt);
    result.broken = f.broken;
    result.normal_force = f.trial_normal_force;
    result.shear_force = f.trial_shear_force;
    result.bending_moment = f.trial_bending_moment;
    result.twist_moment = f.trial_twist_moment;
    if (f.broken == BondBreak::kTension) return false;
    applied = f.force;
  }
  const Vec3 n_cross_f = k.normal.cross(applied.force);
  result.force = applied.force;
  result.torque_1 = -(p.radius[i] - 0.5 * k.penetration) * n_cross_f - applied.moment;
  result.torque_2 = -(p.radius[j] - 0.5 * k.penetration) * n_cross_f + applied.moment;
  result.applied = true;
  return true;
}

void BondNetwork::evaluate_and_apply_serial(ParticleStore& p, double dt) {
  for (std::size_t b = 0; b < bonds_.size(); ++b) {
    if (!evaluate(b, p, dt)) continue;
    const BondResult& r = results_[b];
    p.force[bond_index_1_[b]] += -r.force;
    p.torque[bond_index_1_[b]] += r.torque_1;
    p.force[bond_index_2_[b]] += r.force;
    p.torque[bond_index_2_[b]] += r.torque_2;
  }
}

void BondNetwork::evaluate_in_team(const ParticleStore& p, double dt) {
#pragma omp for schedule(static)
  for (std::size_t b = 0; b < bonds_.size(); ++b) evaluate(b, p, dt);
}

void BondNetwork::record_crack(const BondScene& scene, ParticleId id_1, ParticleId id_2, int wall,
                               const Vec3& position, BondBreak mode, double normal_force,
                               double shear_force, double bending_moment, double twist_moment,
                               double level) {
  CrackRecord crack;
  crack.time = scene.time;
  crack.step = scene.step;
  crack.id_1 = id_1;
  crack.id_2 = id_2;
  crack.wall = wall;
  crack.position = position;
  crack.mode = mode;
  crack.normal_force = normal_force;
  crack.shear_force = shear_force;
  crack.bending_moment = bending_moment;
  crack.twist_moment = twist_moment;
  crack.level = level;
  cracks_.push_back(crack);
}

void BondNetwork::finish_step(const BondScene& scene) {
  if (bonds_.size() > 0) finish_pair_bonds(scene);
  if (wall_bonds_.size() > 0) apply_wall_bonds(scene);
}

void BondNetwork::finish_pair_bonds(const BondScene& scene) {
  const ParticleStore& p = scene.particles;
  for (std::size_t b = 0; b < bonds_.size(); ++b) {
    const BondResult& result = results_[b];
    if (result.ended) {
      // A sliding bond separated (u_n < u_ref): YADE erases the interaction; a later contact of
      // the pair starts afresh on its pair entry.
      bonds_.sliding[b] = 0;
      if (bond_entry_[b] != kNoEntry) pair_bonded_[bond_entry_[b]] = 0;
      continue;
    }
    if (!bonds_.intact[b] || result.broken == BondBreak::kNone) continue;
    bonds_.intact[b] = 0;
    const std::uint32_t i = bond_index_1_[b], j = bond_index_2_[b];
    const Vec3 d = p.position[j] - p.position[i];
    const double distance = d.norm();
    const Vec3 n = distance > 0 ? Vec3(d / distance) : Vec3::UnitZ();
    const double penetration = p.radius[i] + p.radius[j] - distance;
    const BondParameters& bp = bonds_.parameters[b];
    record_crack(scene, bonds_.id_1[b], bonds_.id_2[b], -1,
                 p.position[i] + (p.radius[i] - 0.5 * penetration) * n, result.broken,
                 result.normal_force, result.shear_force, result.bending_moment,
                 result.twist_moment, bp.level);
    const ContactParameters material = sphere_pair_contact_parameters(scene.materials, p, i, j);
    if (start_sliding(result.broken, bonds_.state[b], bp, material, b, bonds_.size(),
                      sliding_parameters_, bonds_.sliding[b])) {
      continue;
    }
    const std::uint32_t e = bond_entry_[b];
    if (e == kNoEntry) continue;  // beyond the Verlet reach: the grains are apart
    pair_bonded_[e] = 0;
    // After tension the contact starts afresh if the grains still touch.
    if (result.broken == BondBreak::kTension || penetration <= 0.0) continue;
    hand_over(scene.pair_contacts, e, material, bp, bonds_.state[b], n, penetration);
  }
}

void BondNetwork::apply_wall_bonds(const BondScene& scene) {
  ParticleStore& p = scene.particles;
  for (std::size_t b = 0; b < wall_bonds_.size(); ++b) {
    const bool sliding = !wall_bonds_.intact[b] && wall_bonds_.sliding[b];
    if (!wall_bonds_.intact[b] && !sliding) continue;
    Wall& wall = scene.walls[wall_bonds_.wall[b]];
    if (!wall.active) continue;  // a removed wall holds nothing; the bond stays in the record
    const std::uint32_t i = wall_bond_index_[b];
    const double r = p.radius[i];
    BondState& state = wall_bonds_.state[b];
    Vec3 normal;
    double distance;
    // A bond holds at any distance: query with an unbounded reach. Only a grain exactly on a
    // cylinder's axis has no closest point; it keeps the previous normal for this step.
    if (!wall.closest(p.position[i], std::numeric_limits<double>::infinity(), normal, distance)) {
      if (state.normal.isZero()) continue;
      normal = state.normal;
      distance = r - state.reference_penetration;
    }
    const ContactKinematics k = sphere_wall_kinematics(p, i, wall, normal, distance, scene.time);
    const BondParameters& bp = wall_bonds_.parameters[b];
    auto apply = [&](const ContactForce& cf) {
      const Vec3 torque = -(r - 0.5 * k.penetration) * normal.cross(cf.force) + cf.moment;
      p.force[i] += cf.force;
      p.torque[i] += torque;
      wall.force += -cf.force;
      wall.torque += -((p.position[i] - wall.origin).cross(cf.force) + torque);
      wall.radial_force += state.normal_force;
    };
    if (sliding) {
      ContactForce cf;
      const ContactParameters& cp = wall_sliding_parameters_[b];
      if (evaluate_sliding_bond(cp, &cp, k, state, scene.time_step, cf)) {
        apply(cf);
        continue;
      }
      wall_bonds_.sliding[b] = 0;  // separated: a later contact starts afresh
      if (wall_bond_entry_[b] != kNoEntry) wall_entry_bonded_[wall_bond_entry_[b]] = 0;
      continue;
    }
    const BondForce f = evaluate_bond(bp, k, state, scene.time_step);
    if (f.broken != BondBreak::kTension) apply(f.force);
    if (f.broken == BondBreak::kNone) continue;
    wall_bonds_.intact[b] = 0;
    record_crack(scene, wall_bonds_.id[b], wall_bonds_.id[b], wall_bonds_.wall[b],
                 p.position[i] - (r - 0.5 * k.penetration) * normal, f.broken,
                 f.trial_normal_force, f.trial_shear_force, f.trial_bending_moment,
                 f.trial_twist_moment, bp.level);
    const ContactParameters material = sphere_wall_contact_parameters(scene.materials, p, i, wall);
    if (start_sliding(f.broken, state, bp, material, b, wall_bonds_.size(),
                      wall_sliding_parameters_, wall_bonds_.sliding[b])) {
      continue;
    }
    const std::uint32_t e = wall_bond_entry_[b];
    if (e == kNoEntry) continue;
    wall_entry_bonded_[e] = 0;
    if (f.broken == BondBreak::kTension || k.penetration <= 0.0) continue;
    hand_over(scene.wall_contacts, e, material, bp, state, normal, k.penetration);
  }
}

}  // namespace micpdem
