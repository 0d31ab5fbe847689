#pragma once
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "bonds/bond_law.hpp"
#include "contact/contact_slots.hpp"
#include "core/types.hpp"
#include "materials/material.hpp"
#include "neighbor/neighbor_list.hpp"
#include "particles/particle_store.hpp"
#include "walls/wall.hpp"

namespace micpdem {

class StateArchive;

// Cemented bonds: created once (BondNetwork::create), afterwards they only break. Sorted by
// (id_1, id_2), id_1 < id_2; body 1 is the smaller id, as for pair contacts.
struct BondSlots {
  std::vector<ParticleId> id_1, id_2;
  std::vector<BondParameters> parameters;
  std::vector<BondState> state;
  std::vector<std::uint8_t> intact;
  // Broken in shear or bending with a non-zero normal reference: still acting as the frictional
  // contact of the same interaction (bond_law.hpp evaluate_sliding_bond) until u_n < u_ref.
  std::vector<std::uint8_t> sliding;
  std::size_t size() const { return id_1.size(); }
};

// Cemented bonds between a grain and a wall (BondCreation::walls), sorted by (id, wall). The wall
// is body 1 (normal from the wall into the grain), as in a frictional wall contact; a grain-wall
// bond takes the grain's radius for both bodies (YADE Ig2_Wall_Sphere) and the grain's level.
struct WallBondSlots {
  std::vector<ParticleId> id;
  std::vector<std::uint16_t> wall;
  std::vector<BondParameters> parameters;
  std::vector<BondState> state;
  std::vector<std::uint8_t> intact;
  std::vector<std::uint8_t> sliding;  // as BondSlots::sliding
  std::size_t size() const { return id.size(); }
};

// One bond failure, for cracks.csv and the crack point set.
struct CrackRecord {
  double time = 0;                // s, time of the step in which it broke
  std::uint64_t step = 0;         // index of that step (0 = the first step)
  ParticleId id_1 = 0, id_2 = 0;  // a grain-wall bond: id_1 = id_2 = the grain
  int wall = -1;                  // index of the wall of a grain-wall bond, -1 for two grains
  Vec3 position = Vec3::Zero();   // contact point, m
  BondBreak mode = BondBreak::kNone;
  double bending_moment = 0;  // N m, |M_b| at the break
  double twist_moment = 0;    // N m, |M_tw| at the break
  double normal_force = 0;  // N, signed (tension negative), at the break
  double shear_force = 0;   // N, magnitude of the trial shear force at the break
  double level = 0;         // %, the bond's cementation level
};

// Returns the parameters of a bond between two grains (ids), or nothing to leave the pair unbonded.
using BondFactory = std::function<std::optional<BondParameters>(ParticleId, ParticleId)>;

struct BondCreation {
  // Pairs whose centre distance is at most factor * (R1 + R2) are bonded (YADE's
  // interactionDetectionFactor); 1 bonds touching grains only.
  double distance_factor = 1.0;
  // The normal-force reference of a new bond (YADE's unp):
  //  kKeepCompression (default): unp = min(u_n, 0): a bond made at a gap carries no force, one
  //    made on an overlapping contact keeps its compression and its shear force (continuous with
  //    the frictional contact before bonding and after breaking);
  //  kStressFree: unp = u_n: every bond starts with zero normal force;
  //  kYade: unp = 0 (YADE 2023.02a): a bond made at a gap starts in tension k_n u_n; an existing
  //    contact keeps its shear force.
  enum class Reference { kKeepCompression, kStressFree, kYade };
  Reference reference = Reference::kKeepCompression;
  // Walls (indices) that grains are bonded to: a grain whose centre is within factor * R of the
  // wall surface. Empty (default): grain-wall contacts stay frictional.
  std::vector<std::uint16_t> walls;
};

// What the bond network reads and changes in its simulation (sim/simulation.hpp builds it).
struct BondScene {
  ParticleStore& particles;
  std::vector<Wall>& walls;
  const MaterialTable& materials;
  const NeighborList& neighbors;
  ContactSlots& pair_contacts;
  ContactSlots& wall_contacts;
  double time = 0;            // s, of the step being computed
  std::uint64_t step = 0;     // its index
  double time_step = 0;       // s
};

// The bonds of one simulation, grain-grain and grain-wall: creation, the link to the neighbour
// list's entries (a bonded entry is skipped by the contact loop), evaluation, breaking and the
// hand-over of a broken bond to the frictional contact (docs/bonds.md). Grain-grain bonds are
// evaluated in the force loop (evaluate, in any order, then gathered per grain in bond order);
// grain-wall bonds, few, serially after it (finish_step).
class BondNetwork {
 public:
  // Bonds every pair within rule.distance_factor (candidates from a list of at least `skin`) and
  // every grain near a wall of rule.walls, for which `make` returns parameters (make(id, id) for
  // a wall), then links them. Returns the number of new bonds. Once per simulation.
  std::size_t create(const BondCreation& rule, const BondFactory& make, const BondScene& scene,
                     double skin);
  // After every neighbour build: bond <-> entry maps and each grain's bond list.
  void link(const BondScene& scene);

  bool made() const { return !bonds_.id_1.empty() || !wall_bonds_.id.empty(); }
  bool has_pair_bonds() const { return bonds_.size() > 0; }
  const BondSlots& bonds() const { return bonds_; }
  const WallBondSlots& wall_bonds() const { return wall_bonds_; }
  const std::vector<CrackRecord>& cracks() const { return cracks_; }
  std::size_t intact_count() const;  // grain-grain and grain-wall

  // An intact or sliding bond acts on this pair / wall entry instead of the frictional contact.
  bool pair_entry_bonded(std::uint32_t e) const { return pair_bonded_[e] != 0; }
  bool wall_entry_bonded(std::uint32_t e) const {
    return !wall_entry_bonded_.empty() && wall_entry_bonded_[e] != 0;
  }

  // Grain-grain bond b at this step: its result is kept for gather_into and finish_step. False if
  // it is broken or breaks in tension (no force this step).
  bool evaluate(std::size_t b, const ParticleStore& p, double dt);
  // Every grain-grain bond, serially, each added to its two grains in bond order.
  void evaluate_and_apply_serial(ParticleStore& p, double dt);
  // Every grain-grain bond, shared among the threads of the enclosing parallel region (an
  // orphaned `omp for`, with its barrier); gather_into then adds them grain by grain.
  void evaluate_in_team(const ParticleStore& p, double dt);
  // Adds the bonds of the grain at storage index i, in bond order (the serial path's order).
  void gather_into(std::uint32_t i, Vec3& force, Vec3& torque) const {
    for (std::uint32_t k = bond_start_[i]; k < bond_start_[i + 1]; ++k) {
      const std::uint32_t b = bond_list_[k];
      const BondResult& r = results_[b];
      if (!r.applied) continue;
      if (bond_index_1_[b] == i) {
        force += -r.force;
        torque += r.torque_1;
      } else {
        force += r.force;
        torque += r.torque_2;
      }
    }
  }
  // After the force loop: grain-grain breaks recorded and handed over, then the grain-wall bonds
  // evaluated, applied, broken and handed over.
  void finish_step(const BondScene& scene);

  // Reads (restoring) or writes every member that stepping changes (io/checkpoint.cpp).
  void checkpoint(StateArchive& archive);

 private:
  struct BondResult {
    Vec3 force, torque_1, torque_2;
    double normal_force, shear_force, bending_moment, twist_moment;
    BondBreak broken;
    bool applied;
    bool ended;  // a sliding bond separated (u_n < u_ref) this step
  };
  std::size_t create_wall_bonds(const BondCreation& rule, const BondFactory& make,
                                const BondScene& scene);
  void link_wall_bonds(const BondScene& scene);
  void finish_pair_bonds(const BondScene& scene);
  void apply_wall_bonds(const BondScene& scene);
  // The crack record of a bond that broke now (result of the bond law at its break).
  void record_crack(const BondScene& scene, ParticleId id_1, ParticleId id_2, int wall,
                    const Vec3& position, BondBreak mode, double normal_force, double shear_force,
                    double bending_moment, double twist_moment, double level);

  BondSlots bonds_;
  std::vector<std::uint32_t> bond_index_1_, bond_index_2_;  // storage indices of the two grains
  std::vector<std::uint32_t> bond_entry_;                   // pair entry of each bond, or none
  std::vector<std::uint8_t> pair_bonded_;  // per pair entry: an intact bond acts there instead
  std::vector<std::uint32_t> bond_start_, bond_list_;  // bonds of each grain, ascending
  // Contact parameters of sliding bonds (the bond's k_n, k_s and friction, the pair's moment
  // law), set at the break; indexed like bonds_ / wall_bonds_, empty until a bond slides.
  std::vector<ContactParameters> sliding_parameters_, wall_sliding_parameters_;
  std::vector<BondResult> results_;  // scratch of the force loop, one per grain-grain bond
  WallBondSlots wall_bonds_;
  std::vector<std::uint32_t> wall_bond_index_;   // storage index of each wall bond's grain
  std::vector<std::uint32_t> wall_bond_entry_;   // its wall entry, or none
  std::vector<std::uint8_t> wall_entry_bonded_;  // per wall entry: an intact bond acts instead
  std::vector<CrackRecord> cracks_;
};

}  // namespace micpdem
