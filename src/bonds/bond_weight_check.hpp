#pragma once
#include <cstddef>
#include <vector>

#include "bonds/bond_law.hpp"
#include "core/types.hpp"
#include "particles/particle_store.hpp"

namespace micpdem {

// How strong the bonds are against the gravity load they carry when they are made: a bond whose
// weakest strength (tension or cohesive shear, min(a_n, a_s) = min(C_n, C_s) r_min^2) is below a
// few times that load may break under the sample's own weight, before any test load.
//
// The load a bond carries is estimated as the weight of the lighter grain times the number of
// grains stacked above it in a column of one grain's width: w = m g max(1, h / d), h the bond's
// depth below the highest grain (along gravity), d the lighter grain's diameter. Its own-weight
// part (m g, prop. to r^3) grows faster than the strength (prop. to r^2) when grains are scaled up:
// scaling the grains by s at a fixed geometry divides the ratio for a surface grain by s, while
// the stacked part (m g h / d, prop. to r^2 h) keeps it, as the column's self-weight stress does.
struct BondWeightCheck {
  double threshold = 3.0;   // ratio below which a bond counts as weak
  std::size_t bonds = 0;    // bonds checked (intact, between two grains)
  std::size_t weak = 0;     // strength / carried weight below threshold
  double min_ratio = 0;     // weakest strength / carried weight
  double median_ratio = 0;
  double surface_min_ratio = 0;  // strength / own weight of the lighter grain (no stacking)
};

// Empty bond lists or zero gravity: bonds = 0 and the ratios 0.
BondWeightCheck check_bonds_against_weight(const ParticleStore& particles,
                                           const std::vector<ParticleId>& id_1,
                                           const std::vector<ParticleId>& id_2,
                                           const std::vector<BondParameters>& parameters,
                                           const Vec3& gravity, double threshold = 3.0);

}  // namespace micpdem
