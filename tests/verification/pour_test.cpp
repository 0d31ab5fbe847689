// (i) A 20 000-sphere pour settles to rest in a box without losing a particle.
//
// Scene: 8 square layers of 50 x 50 polydisperse spheres (R = 5 mm +/- 5 %), in-plane spacing
// 2.25 R0 (gaps ~0.25 R0), every other layer shifted by half a spacing, layers 1.4 R0 apart, the
// lowest 0.1 R0 above the floor, small random offsets and velocities; an open-top box (floor + 4
// side walls), gravity, friction 0.5, Cundall local damping 0.4 (the study's value). The spheres
// drop by ~0.2 R0 per layer and the loose square layers spread and rearrange as the bed forms.
// Moderate stiffness E_c = 1 MPa (k_n ~ 5e3 N/m: the static overlap under 8 layers is ~ 1 % R;
// the floor contacts reach ~2 %), dt = 0.2 * estimate_critical_time_step() (damping included).
//
// "At rest" (checked every 250 steps, and it must hold at two consecutive checks):
//  * translational kinetic energy below 1e-7 N m g R0, i.e. an rms speed below 1e-4 m/s, three
//    orders of magnitude below the ~0.1 m/s at which the spheres land;
//  * the rotational kinetic energy of the spheres with 3 or more contacts (the load-bearing
//    skeleton) below the same threshold. Spheres with one contact (or two on opposite sides)
//    may keep spinning about the contact normal for ever: the law has no twisting resistance
//    (twist_stiffness_coefficient = 0, as in YADE without the moment law), so nothing in the model
//    can stop that spin, and it moves nothing. It is reported, not asserted;
//  * YADE's unbalanced-force ratio below 0.01 (the usual static-equilibrium criterion).
// Then: all 20 000 spheres present with finite positions, every centre inside the side walls and
// above the floor with an overlap below 5 % of its radius, none above the initial top; and the
// walls carry the weight of the bed within the residual bounded by N * ratio * mean contact force.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>

#include "sim/time_step.hpp"
#include "verification_support.hpp"

namespace micpdem::verification {
namespace {

std::vector<int> contacts_per_particle(const Simulation& sim) {
  const NeighborList& nl = sim.neighbors();
  std::vector<int> count(sim.particles().size(), 0);
  for (std::size_t i = 0; i < count.size(); ++i) {
    for (std::uint32_t e = nl.pair_start[i]; e < nl.pair_start[i + 1]; ++e) {
      if (!sim.pair_contacts().active[e]) continue;
      ++count[i];
      ++count[nl.pair_partner[e]];
    }
    for (std::uint32_t e = nl.wall_start[i]; e < nl.wall_start[i + 1]; ++e) {
      if (sim.wall_contacts().active[e]) ++count[i];
    }
  }
  return count;
}

struct Motion {
  double translational = 0;        // sum m v^2 / 2 over all spheres
  double rotational_skeleton = 0;  // sum I w^2 / 2 over spheres with >= 3 contacts
  double rotational_free = 0;      // the same over spheres with <= 2 contacts
  int free_spinners = 0;           // spheres with <= 2 contacts
};

Motion measure_motion(const Simulation& sim) {
  const ParticleStore& q = sim.particles();
  const std::vector<int> contacts = contacts_per_particle(sim);
  Motion m;
  for (std::size_t i = 0; i < q.size(); ++i) {
    m.translational += 0.5 * q.mass[i] * q.velocity[i].squaredNorm();
    const double kr = 0.5 * q.inertia[i] * q.angular_velocity[i].squaredNorm();
    if (contacts[i] >= 3) {
      m.rotational_skeleton += kr;
    } else {
      m.rotational_free += kr;
      ++m.free_spinners;
    }
  }
  return m;
}

TEST(Pour, TwentyThousandSpheresSettleInsideTheBox) {
  const int previous_threads = omp_get_max_threads();
  omp_set_num_threads(2);
  const bool verbose = std::getenv("MICPDEM_VERIFICATION_VERBOSE") != nullptr;
  const double r0 = 0.005, density = 2500.0, g = 9.81;
  const int nx = 50, ny = 50, nz = 8;
  const double a = 2.25 * r0, h = 1.4 * r0;
  const double lx = (nx + 0.5) * a, ly = (ny + 0.5) * a;
  MaterialTable materials({make_material(1e6, 0.25, 0.5, 1.0, density)});

  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  ParticleStore p;
  for (int k = 0; k < nz; ++k) {
    const double shift = (k % 2) ? 0.5 * a : 0.0;
    for (int j = 0; j < ny; ++j) {
      for (int i = 0; i < nx; ++i) {
        const double r = r0 * (1.0 + 0.05 * unit(rng));
        const Vec3 x((i + 0.5) * a + shift + 0.02 * r0 * unit(rng),
                     (j + 0.5) * a + shift + 0.02 * r0 * unit(rng), 1.1 * r0 + k * h);
        const Vec3 v = 0.05 * std::sqrt(g * r0) * Vec3(unit(rng), unit(rng), unit(rng));
        p.add(x, r, density, 0, v);
      }
    }
  }
  const std::size_t n = p.size();
  ASSERT_EQ(n, 20000u);
  double total_mass = 0;
  for (double m : p.mass) total_mass += m;
  const double top = 1.1 * r0 + (nz - 1) * h + 1.05 * r0;

  std::vector<Wall> walls = {
      plane_wall(Vec3::Zero(), Vec3::UnitZ()), plane_wall(Vec3::Zero(), Vec3::UnitX()),
      plane_wall(Vec3(lx, 0, 0), -Vec3::UnitX()), plane_wall(Vec3::Zero(), Vec3::UnitY()),
      plane_wall(Vec3(0, ly, 0), -Vec3::UnitY())};
  const double lambda = 0.4;
  const CriticalTimeStep critical = estimate_critical_time_step(p, materials, walls, lambda);
  const double dt = 0.2 * critical.value;
  Simulation sim(materials, p, walls, make_settings(dt, Vec3(0, 0, -g), lambda));

  const double threshold = 1e-7 * total_mass * g * r0;
  const auto start = std::chrono::steady_clock::now();
  const std::uint64_t check_every = 250, max_steps = 30000;
  Motion motion;
  double ufr = 0;
  int quiet_checks = 0;
  while (sim.step_count() < max_steps && quiet_checks < 2) {
    sim.run_steps(check_every);
    motion = measure_motion(sim);
    ufr = sim.unbalanced_force_ratio();
    const bool quiet =
        motion.translational < threshold && motion.rotational_skeleton < threshold && ufr < 0.01;
    quiet_checks = quiet ? quiet_checks + 1 : 0;
    if (verbose) {
      std::printf(
          "    step %llu: translational KE %.3e J, skeleton rotational %.3e J, free spin "
          "%.3e J (%d spheres), unbalanced %.5f\n",
          static_cast<unsigned long long>(sim.step_count()), motion.translational,
          motion.rotational_skeleton, motion.rotational_free, motion.free_spinners, ufr);
      std::fflush(stdout);
    }
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const ContactStatistics cs = sim.contact_statistics();
  std::printf(
      "  pour: dt %.3e s (critical %.3e s), %llu steps (%.3f s simulated), %.1f s wall clock "
      "on 2 threads\n"
      "  pour: translational KE %.3e J, skeleton rotational KE %.3e J (threshold %.3e J); "
      "free spin %.3e J on %d spheres with <= 2 contacts; total kinetic_energy() %.3e J; "
      "unbalanced force %.5f; %zu contacts (%zu on walls)\n",
      dt, critical.value, static_cast<unsigned long long>(sim.step_count()), sim.time(), seconds,
      motion.translational, motion.rotational_skeleton, threshold, motion.rotational_free,
      motion.free_spinners, sim.kinetic_energy(), ufr, cs.contact_count, cs.wall_contact_count);
  omp_set_num_threads(previous_threads);

  EXPECT_EQ(quiet_checks, 2) << "not at rest after " << sim.step_count() << " steps";
  EXPECT_LT(motion.translational, threshold);
  EXPECT_LT(motion.rotational_skeleton, threshold);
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
  std::printf("  pour: max floor overlap %.3e R, highest centre %.4f m (initial top %.4f m)\n",
              max_floor_overlap, z_max, top);
  EXPECT_EQ(outside, 0u) << "spheres outside the box or below the floor";
  // Static equilibrium of the whole bed: the walls carry its weight. The residual is the sum of
  // the per-particle unbalanced forces, bounded by N * ratio * mean contact force.
  const double weight = total_mass * g;
  double wall_load = 0;
  for (const Wall& w : sim.walls()) wall_load -= w.force.z();
  const double bound = static_cast<double>(n) * ufr * cs.mean_contact_force;
  std::printf("  pour: walls carry %.6e N, weight %.6e N (bound on the difference %.3e N)\n",
              wall_load, weight, bound);
  EXPECT_NEAR(wall_load, weight, bound);
}

}  // namespace
}  // namespace micpdem::verification
