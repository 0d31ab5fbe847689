#pragma once
#include <cstdint>
#include <vector>

#include "core/types.hpp"
#include "particles/particle_store.hpp"
#include "walls/wall.hpp"

namespace micpdem {

class StateArchive;

// Verlet lists built from a uniform cell grid, O(N).
//
// Pair entries: every pair of spheres closer than r_i + r_j + skin appears once, oriented so that
// body 1 has the smaller ParticleId, in the row of body 1's storage index, rows sorted by the
// partner's id. This orientation does not change when the store is re-sorted, so contact history
// (shear force signs included) carries over unchanged, and a linear merge by id finds it.
//
// For the deterministic force gather, `incoming` lists for each particle the pair entries in which
// it is body 2, in increasing entry order.
//
// Wall entries: each sphere closer than r + skin to a wall has one entry per wall, sorted by wall.
class NeighborList {
 public:
  std::vector<std::uint32_t> pair_start;      // size N+1
  std::vector<std::uint32_t> pair_partner;    // storage index of body 2
  std::vector<ParticleId> pair_partner_id;    // id of body 2 (for the history merge)
  std::vector<std::uint32_t> incoming_start;  // size N+1
  std::vector<std::uint32_t> incoming_pair;   // pair entry indices
  std::vector<std::uint32_t> wall_start;      // size N+1
  std::vector<std::uint16_t> wall_index;      // index into the wall array
  std::vector<std::uint32_t> row_of_id;       // storage index (row) of each id at build time

  std::size_t pair_count() const { return pair_partner.size(); }
  std::size_t wall_entry_count() const { return wall_index.size(); }

  // Builds all lists for the current positions; remembers them for the displacement criterion.
  void build(const ParticleStore& particles, const std::vector<Wall>& walls, double skin);
  // True when some pair or sphere-wall gap may have closed by more than the skin since the build.
  // `radius_growth`: the largest radius increase of any sphere since the last build (m), for
  // scenes whose grains grow (packing by radius expansion).
  bool needs_rebuild(const ParticleStore& particles, const std::vector<Wall>& walls,
                     double radius_growth = 0.0) const;
  // A permutation of storage that groups spheres by grid cell (ties by id), for cache locality.
  static std::vector<std::uint32_t> spatial_order(const ParticleStore& particles, double cell_size);
  double skin() const { return skin_; }
  std::uint64_t build_count() const { return build_count_; }
  // The lists and the build's reference positions, as they are (io/checkpoint.cpp).
  void checkpoint(StateArchive& archive);

 private:
  double skin_ = 0;
  std::vector<Vec3> reference_position_;
  std::vector<Vec3> wall_reference_origin_;
  std::vector<std::uint8_t> wall_reference_active_;
  std::uint64_t build_count_ = 0;
};

}  // namespace micpdem
