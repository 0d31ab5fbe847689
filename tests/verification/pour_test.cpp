// (i) A 20 000-sphere pour settles to rest in a box without losing a particle.
//
// Scene: a 40 x 25 x 20 lattice of polydisperse spheres (R = 5 mm +/- 10 %, spacing 2.3 R0, small
// random offsets and velocities) just above the floor of an open-top box (floor + 4 side walls),
// gravity, friction 0.5, Cundall local damping 0.4 (the study's value), moderate stiffness
// E_c = 5 MPa (k_n ~ 2.5e4 N/m: the static overlap under 20 layers is ~ 20 m g / k_n ~ 2e-3 R),
// dt = 0.2 * estimate_critical_time_step().
//
// "At rest": the kinetic energy is below 1e-7 N m g R0, i.e. a mean kinetic energy per sphere of
// 1e-7 of the work of lifting it by one radius (rms speed ~ 1e-4 m/s, while the spheres land at
// ~ 0.2 m/s: a 2000-fold drop in speed), and YADE's unbalanced-force ratio is below 0.01 (the usual
// static-equilibrium criterion). Also checked: all 20 000 spheres present with finite positions,
// every centre inside the side walls and above the floor with an overlap below 5 % of its radius
// (the expected overlaps are ~ 0.2 %), none above the initial top of the lattice.
#include <gtest/gtest.h>
#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>

#include "sim/time_step.hpp"
#include "verification_support.hpp"

namespace micpdem::verification {
namespace {

TEST(Pour, TwentyThousandSpheresSettleInsideTheBox) {
  const int previous_threads = omp_get_max_threads();
  omp_set_num_threads(2);
  const double r0 = 0.005, density = 2500.0, g = 9.81;
  const int nx = 40, ny = 25, nz = 20;
  const double spacing = 2.3 * r0;
  const double lx = nx * spacing, ly = ny * spacing;
  Material mat = make_material(5e6, 0.25, 0.5, 1.0, density);
  MaterialTable materials({mat});

  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  ParticleStore p;
  for (int k = 0; k < nz; ++k) {
    for (int j = 0; j < ny; ++j) {
      for (int i = 0; i < nx; ++i) {
        const double r = r0 * (1.0 + 0.1 * unit(rng));
        const Vec3 x((i + 0.5) * spacing + 0.02 * r0 * unit(rng),
                     (j + 0.5) * spacing + 0.02 * r0 * unit(rng), (k + 0.5) * spacing + 0.1 * r0);
        const Vec3 v = 0.05 * std::sqrt(g * r0) * Vec3(unit(rng), unit(rng), unit(rng));
        p.add(x, r, density, 0, v);
      }
    }
  }
  const std::size_t n = p.size();
  ASSERT_EQ(n, 20000u);
  double mean_mass = 0;
  for (double m : p.mass) mean_mass += m;
  mean_mass /= static_cast<double>(n);
  const double top = (nz - 0.5) * spacing + 0.1 * r0 + 1.1 * r0;

  std::vector<Wall> walls = {plane_wall(Vec3::Zero(), Vec3::UnitZ()),
                             plane_wall(Vec3::Zero(), Vec3::UnitX()),
                             plane_wall(Vec3(lx, 0, 0), -Vec3::UnitX()),
                             plane_wall(Vec3::Zero(), Vec3::UnitY()),
                             plane_wall(Vec3(0, ly, 0), -Vec3::UnitY())};
  const CriticalTimeStep critical = estimate_critical_time_step(p, materials, walls);
  const double dt = 0.2 * critical.value;
  Simulation sim(materials, p, walls, make_settings(dt, Vec3(0, 0, -g), 0.4));

  const double ke_threshold = 1e-7 * static_cast<double>(n) * mean_mass * g * r0;
  const auto start = std::chrono::steady_clock::now();
  const std::uint64_t check_every = 250, max_steps = 40000;
  double ke = 0, ufr = 0;
  bool at_rest = false;
  while (sim.step_count() < max_steps) {
    sim.run_steps(check_every);
    ke = sim.kinetic_energy();
    if (ke < ke_threshold) {
      ufr = sim.unbalanced_force_ratio();
      if (ufr < 0.01) {
        at_rest = true;
        break;
      }
    }
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!at_rest) ufr = sim.unbalanced_force_ratio();
  const ContactStatistics cs = sim.contact_statistics();
  std::printf("  pour: dt %.3e s (critical %.3e s), %llu steps (%.3f s simulated), KE %.3e J "
              "(threshold %.3e J), unbalanced force %.4f, %zu contacts (%zu on walls); %.1f s wall "
              "clock on 2 threads\n",
              dt, critical.value, static_cast<unsigned long long>(sim.step_count()), sim.time(), ke,
              ke_threshold, ufr, cs.contact_count, cs.wall_contact_count, seconds);
  omp_set_num_threads(previous_threads);

  EXPECT_TRUE(at_rest) << "not at rest after " << sim.step_count() << " steps";
  EXPECT_LT(ke, ke_threshold);
  EXPECT_LT(ufr, 0.01);
  const ParticleStore& q = sim.particles();
  ASSERT_EQ(q.size(), n);
  std::size_t outside = 0;
  double max_floor_overlap = 0, z_max = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3& x = q.position[i];
    const double r = q.radius[i];
    const bool inside = x.allFinite() && x.x() > 0.95 * r && x.x() < lx - 0.95 * r &&
                        x.y() > 0.95 * r && x.y() < ly - 0.95 * r && x.z() > 0.95 * r &&
                        x.z() < top;
    if (!inside) ++outside;
    max_floor_overlap = std::max(max_floor_overlap, (r - x.z()) / r);
    z_max = std::max(z_max, x.z());
  }
  std::printf("  pour: max floor overlap %.3e R, highest centre %.4f m (lattice top %.4f m)\n",
              max_floor_overlap, z_max, top);
  EXPECT_EQ(outside, 0u) << "spheres outside the box or below the floor";
  // Static equilibrium of the whole bed: the walls carry its weight. The residual is the sum of
  // the per-particle unbalanced forces, bounded by N * ratio * mean contact force.
  const double weight = static_cast<double>(n) * mean_mass * g;
  double wall_load = 0;
  for (const Wall& w : sim.walls()) wall_load -= w.force.z();
  const double bound = static_cast<double>(n) * ufr * cs.mean_contact_force;
  std::printf("  pour: walls carry %.6e N, weight %.6e N (bound on the difference %.3e N)\n",
              wall_load, weight, bound);
  EXPECT_NEAR(wall_load, weight, bound);
}

}  // namespace
}  // namespace micpdem::verification
