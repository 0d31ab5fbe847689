// The Verlet lists contain exactly the pairs and wall candidates a brute-force search finds, in the
// documented orientation and order, also after the store is re-sorted.
#include "neighbor/neighbor_list.hpp"

#include <gtest/gtest.h>

#include <random>
#include <set>

using namespace micpdem;

namespace {
ParticleStore random_spheres(std::size_t n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> pos(0.0, 0.02), rad(2e-4, 8e-4);
  ParticleStore p;
  for (std::size_t i = 0; i < n; ++i) p.add(Vec3(pos(rng), pos(rng), pos(rng)), rad(rng), 2500, 0);
  return p;
}

void expect_matches_brute_force(const ParticleStore& p, const std::vector<Wall>& walls,
                                const NeighborList& nl, double skin) {
  std::set<std::pair<ParticleId, ParticleId>> expected, found;
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (std::size_t j = 0; j < p.size(); ++j) {
      if (p.id[i] >= p.id[j]) continue;
      const double reach = p.radius[i] + p.radius[j] + skin;
      if ((p.position[i] - p.position[j]).squaredNorm() < reach * reach) {
        expected.insert({p.id[i], p.id[j]});
      }
    }
  }
  for (std::size_t i = 0; i < p.size(); ++i) {
    ParticleId previous = 0;
    for (std::uint32_t e = nl.pair_start[i]; e < nl.pair_start[i + 1]; ++e) {
      const std::uint32_t j = nl.pair_partner[e];
      EXPECT_LT(p.id[i], p.id[j]) << "body 1 must have the smaller id";
      EXPECT_EQ(nl.pair_partner_id[e], p.id[j]);
      if (e > nl.pair_start[i]) EXPECT_LT(previous, p.id[j]) << "rows sorted by partner id";
      previous = p.id[j];
      found.insert({p.id[i], p.id[j]});
    }
  }
  EXPECT_EQ(found, expected);
  // Transposed lists hold, for each sphere, the entries where it is body 2, increasing.
  std::size_t incoming = 0;
  for (std::size_t j = 0; j < p.size(); ++j) {
    for (std::uint32_t k = nl.incoming_start[j]; k < nl.incoming_start[j + 1]; ++k) {
      EXPECT_EQ(nl.pair_partner[nl.incoming_pair[k]], j);
      if (k > nl.incoming_start[j]) EXPECT_LT(nl.incoming_pair[k - 1], nl.incoming_pair[k]);
      ++incoming;
    }
  }
  EXPECT_EQ(incoming, nl.pair_count());
  std::size_t wall_expected = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (const Wall& w : walls) {
      Vec3 n;
      double d;
      if (w.closest(p.position[i], p.radius[i] + skin, n, d)) ++wall_expected;
    }
  }
  EXPECT_EQ(nl.wall_entry_count(), wall_expected);
}
}  // namespace

TEST(NeighborList, MatchesBruteForce) {
  ParticleStore p = random_spheres(3000, 7);
  Wall floor;
  floor.origin = Vec3(0, 0, 0.001);
  std::vector<Wall> walls{floor};
  NeighborList nl;
  nl.build(p, walls, 3e-4);
  EXPECT_GT(nl.pair_count(), 1000u);
  expect_matches_brute_force(p, walls, nl, 3e-4);
}

TEST(NeighborList, MatchesBruteForceAfterSpatialSort) {
  ParticleStore p = random_spheres(3000, 11);
  p.permute(NeighborList::spatial_order(p, 2e-3));
  for (std::size_t i = 0; i < p.size(); ++i) EXPECT_EQ(p.index_of(p.id[i]), i);
  NeighborList nl;
  nl.build(p, {}, 3e-4);
  expect_matches_brute_force(p, {}, nl, 3e-4);
}

TEST(NeighborList, DisplacementCriterion) {
  ParticleStore p;
  p.add(Vec3(0, 0, 0), 1e-3, 2500, 0);
  p.add(Vec3(0.01, 0, 0), 1e-3, 2500, 0);
  NeighborList nl;
  nl.build(p, {}, 1e-3);
  EXPECT_FALSE(nl.needs_rebuild(p, {}));
  p.position[0].x() += 0.49e-3;  // less than half the skin
  EXPECT_FALSE(nl.needs_rebuild(p, {}));
  p.position[0].x() += 0.02e-3;
  EXPECT_TRUE(nl.needs_rebuild(p, {}));
}

TEST(NeighborList, FarEscapedSphereDoesNotExplodeTheGrid) {
  ParticleStore p = random_spheres(500, 3);
  p.add(Vec3(1e6, 1e6, 1e6), 1e-3, 2500, 0);  // one grain far away
  NeighborList nl;
  nl.build(p, {}, 3e-4);
  expect_matches_brute_force(p, {}, nl, 3e-4);
}
