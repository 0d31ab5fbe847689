// (j) Bit-identical results for any OpenMP thread count.
//
// The same 2000-sphere scene (a polydisperse lattice falling into a box, friction, rolling
// resistance, local damping: pair, wall, rolling and sorting code paths all exercised) is run for
// 2000 steps with 1 thread (the engine's serial force path) and with 2, 3 and 4 threads (the
// parallel path, whose work split depends on the thread count; 3 and 4 oversubscribe a 2-core
// machine, which only costs time). The state hashes (positions, velocities, angular velocities
// in id order) must be equal: no tolerance, the engine promises the same bits.
#include <gtest/gtest.h>
#include <omp.h>

#include <cstdio>
#include <random>
#include <string>

#include "sample/packing.hpp"
#include "sample/size_distribution.hpp"
#include "sim/time_step.hpp"
#include "verification_support.hpp"

namespace micpdem::verification {
namespace {

struct RunSummary {
  std::string hash;
  std::size_t contacts = 0, wall_contacts = 0;
  std::uint64_t neighbor_builds = 0;
  std::size_t bonds = 0, cracks = 0;
};

RunSummary run_scene(int threads, bool bonded = false, bool clumped = false) {
  const int previous = omp_get_max_threads();
  omp_set_num_threads(threads);
  const double r0 = 0.005, density = 2500.0;
  const int nx = 16, ny = 12, nz = 11;  // 2112 sites, the first 2000 used
  const double spacing = 2.15 * r0;
  Material mat = make_material(5e6, 0.25, 0.5, 0.7, density);
  mat.rolling_stiffness_coefficient = 0.5;
  mat.rolling_friction_coefficient = 0.1;
  MaterialTable materials({mat});
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  ParticleStore p;
  for (int k = 0; k < nz && p.size() < 2000; ++k) {
    for (int j = 0; j < ny && p.size() < 2000; ++j) {
      for (int i = 0; i < nx && p.size() < 2000; ++i) {
        const double r = r0 * (1.0 + 0.05 * unit(rng));
        const Vec3 x = spacing * Vec3(i + 0.5, j + 0.5, k + 0.5) +
                       0.02 * r0 * Vec3(unit(rng), unit(rng), unit(rng));
        p.add(x, r, density, 0, 0.5 * Vec3(unit(rng), unit(rng), unit(rng)),
              10.0 * Vec3(unit(rng), unit(rng), unit(rng)));
      }
    }
  }
  const double lx = nx * spacing, ly = ny * spacing;
  std::vector<Wall> walls = {
      plane_wall(Vec3::Zero(), Vec3::UnitZ()), plane_wall(Vec3::Zero(), Vec3::UnitX()),
      plane_wall(Vec3(lx, 0, 0), -Vec3::UnitX()), plane_wall(Vec3::Zero(), Vec3::UnitY()),
      plane_wall(Vec3(0, ly, 0), -Vec3::UnitY())};
  const double dt = 0.2 * estimate_critical_time_step(p, materials, walls, 0.3).value;
  Simulation sim(materials, p, walls, make_settings(dt, Vec3(0, 0, -9.81), 0.3));
  if (clumped) {
    // Neighbours along x glued into rigid dyads (every other pair): clump forces, torques and the
    // rotation scheme take part.
    for (ParticleId a = 0; a + 1 < 2000; a += 4) sim.add_clump({a, a + 1});
  }
  if (bonded) {
    // Bond the grains that touch after 1000 steps, weakly enough that some bonds break while the
    // heap goes on settling: bond forces, breaks and hand-overs all take part.
    sim.run_steps(1000);
    BondParameters bp;
    bp.normal_stiffness = 5e6 * r0;
    bp.shear_stiffness = 0.25 * bp.normal_stiffness;
    bp.rolling_stiffness = 0.5 * bp.shear_stiffness * r0 * r0;
    bp.rolling_limit_length = 0.1 * r0;
    bp.normal_adhesion = 0.1;  // N: about half the bonds break
    bp.shear_adhesion = 0.05;
    bp.friction_coefficient = 0.5;
    BondCreation rule;
    rule.distance_factor = 1.02;
    sim.create_bonds(rule, [&](ParticleId a, ParticleId b) {
      return (a + b) % 3 == 0 ? std::optional<BondParameters>() : std::optional<BondParameters>(bp);
    });
    sim.run_steps(1000);
  } else {
    sim.run_steps(2000);
  }
  const ContactStatistics cs = sim.contact_statistics();
  RunSummary out{sim.state_hash(),      cs.contact_count,
                 cs.wall_contact_count, sim.neighbors().build_count(),
                 sim.bonds().size(),    sim.cracks().size()};
  omp_set_num_threads(previous);
  return out;
}

TEST(Determinism, SameStateHashForOneToFourThreads) {
  const RunSummary one = run_scene(1);
  const RunSummary two = run_scene(2);
  const RunSummary three = run_scene(3);
  const RunSummary four = run_scene(4);
  std::printf(
      "  determinism: hash %s (1 thread), %s (2), %s (3), %s (4); %zu contacts (%zu on "
      "walls), %llu neighbour builds\n",
      one.hash.c_str(), two.hash.c_str(), three.hash.c_str(), four.hash.c_str(), one.contacts,
      one.wall_contacts, static_cast<unsigned long long>(one.neighbor_builds));
  // The scene must actually exercise pair and wall contacts and list rebuilds (re-sorting every
  // 20 builds by default).
  EXPECT_GT(one.contacts - one.wall_contacts, 500u);
  EXPECT_GT(one.wall_contacts, 100u);
  EXPECT_GT(one.neighbor_builds, 20u);
  EXPECT_EQ(one.hash, two.hash);
  EXPECT_EQ(one.hash, three.hash);
  EXPECT_EQ(one.hash, four.hash);
}

TEST(Determinism, BondedSceneSameStateHashForOneAndTwoThreads) {
  const RunSummary one = run_scene(1, true);
  const RunSummary two = run_scene(2, true);
  std::printf("  bonded: %zu bonds, %zu broken; hash %s\n", one.bonds, one.cracks,
              one.hash.c_str());
  EXPECT_GT(one.bonds, 1000u);
  EXPECT_GT(one.cracks, 0u);
  EXPECT_LT(one.cracks, one.bonds);
  EXPECT_EQ(one.cracks, two.cracks);
  EXPECT_EQ(one.hash, two.hash);
}

TEST(Determinism, ClumpedSceneSameStateHashForOneAndTwoThreads) {
  const RunSummary one = run_scene(1, false, true);
  const RunSummary two = run_scene(2, false, true);
  std::printf("  clumped: hash %s\n", one.hash.c_str());
  EXPECT_GT(one.contacts, 500u);
  EXPECT_EQ(one.hash, two.hash);
  EXPECT_NE(one.hash, run_scene(1).hash);  // the clumps did change the motion
}

TEST(Determinism, PackingSameForOneAndTwoThreads) {
  Container c;
  c.shape = Container::Shape::kCylinder;
  c.diameter = 0.02;
  c.height = 0.03;
  PackingSettings settings;
  settings.target_porosity = 0.42;
  settings.growth_steps = 2000;  // a short packing: the point is the bits, not the quality
  settings.max_relaxation_steps = 3000;
  settings.overlap_tolerance = 0.05;
  const std::vector<double> d = SizeDistribution::uniform(1e-3, 2e-3).sample_diameters(400, 3);
  // The packing runs on the caller's OpenMP threads.
  omp_set_num_threads(1);
  const PackedSample one = generate_packing(c, d, settings);
  omp_set_num_threads(2);
  const PackedSample two = generate_packing(c, d, settings);
  omp_set_num_threads(1);
  ASSERT_EQ(one.centers.size(), two.centers.size());
  for (std::size_t i = 0; i < one.centers.size(); ++i) ASSERT_EQ(one.centers[i], two.centers[i]);
  EXPECT_EQ(one.steps, two.steps);
}

}  // namespace
}  // namespace micpdem::verification
