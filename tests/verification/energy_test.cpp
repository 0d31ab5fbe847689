// (h) Energy conservation of a frictionless, undamped granular gas in a closed box.
//
// 1000 spheres (R = 1 cm) with random velocities (components uniform in +/-1 m/s) in a cube of 6
// plane walls (solid fraction 5 %), no gravity, friction angle 0, no viscosity, no local damping:
// every contact is a conservative linear spring, so E = kinetic_energy() + elastic_energy() must
// stay constant.
//
// Discretisation: the leapfrog scheme conserves a shadow energy for a linear spring (bounded
// oscillation (omega dt)^2 / 4 of the contact energy), but
// (1) each contact switches on and off between grid points: an energy error per collision of
//     order (omega dt)^2 of the collision energy, of random sign;
// (2) kinetic_energy() uses the half-step velocities v(t + dt/2) while elastic_energy() uses the
//     overlaps at t: a mismatch of m v.a dt / 2 per contact in progress (of either sign). With N_c
//     contacts in progress this is ~ sqrt(N_c) (omega dt) / N of E: the dominant term.
// Choice: dt = t_c / 400 for sphere-sphere contacts (omega dt = 0.008), t_c = 2 ms (peak overlaps
// ~10 % R at the fastest approach speeds: soft, which keeps the steps per collision affordable;
// overlap size does not affect conservation); ~35 contacts in progress at any time, ~15
// collisions per sphere over the 1e5 steps (0.5 s). Expected: (2) ~ 3e-5, (1) ~ 1e-6.
// Tolerance: 1e-4 relative (the brief's), checked every 1000 steps, not only at the end.
// Also asserted: the energy with velocities synchronised to the positions,
// v(t) = v(t + dt/2) - dt/2 F(t)/m, which removes (2): it must stay within 1e-5 (expected ~1e-6,
// the sum of (1) and the shadow-energy oscillation).
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>

#include "verification_support.hpp"

namespace micpdem::verification {
namespace {

// Kinetic energy with the velocities synchronised to the positions of the forces: after step(),
// velocity holds v(t + dt/2) and force holds F(t), so v(t) = v(t + dt/2) - dt/2 F(t) / m (no
// gravity, no damping here).
double synchronised_kinetic_energy(const Simulation& sim) {
  const ParticleStore& p = sim.particles();
  const double half_dt = 0.5 * sim.time_step();
  double e = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec3 v = p.velocity[i] - half_dt * p.force[i] / p.mass[i];
    e += 0.5 * p.mass[i] * v.squaredNorm();
  }
  return e;
}

TEST(EnergyConservation, FrictionlessGasInClosedBox) {
  const double r = 0.01, density = 2500.0, box = 0.44;
  const int per_side = 10;  // 1000 spheres
  const double m = sphere_mass(r, density);
  // Sphere-sphere contact duration t_c = pi sqrt((m/2) / (E r)) set to 400 steps.
  const double dt = 5e-6;
  const double t_c = 400.0 * dt;
  const double modulus = 0.5 * m * kPi * kPi / (t_c * t_c) / r;
  Material mat = make_material(modulus, 0.25, 0.0, 1.0, density);
  mat.friction_angle = 0.0;
  MaterialTable materials({mat});

  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> jitter(-0.2, 0.2), speed(-1.0, 1.0);
  ParticleStore p;
  const double spacing = box / per_side;
  for (int i = 0; i < per_side; ++i) {
    for (int j = 0; j < per_side; ++j) {
      for (int k = 0; k < per_side; ++k) {
        const Vec3 x = spacing * (Vec3(i, j, k) + Vec3::Constant(0.5) +
                                  Vec3(jitter(rng), jitter(rng), jitter(rng)));
        p.add(x, r, density, 0, Vec3(speed(rng), speed(rng), speed(rng)));
      }
    }
  }
  std::vector<Wall> walls;
  for (int axis = 0; axis < 3; ++axis) {
    walls.push_back(plane_wall(Vec3::Zero(), Vec3::Unit(axis)));
    walls.push_back(plane_wall(box * Vec3::Unit(axis), -Vec3::Unit(axis)));
  }
  Simulation sim(materials, p, walls, make_settings(dt));

  // Step 0 state has no contacts (the lattice gap is > 1.2 R), so E0 is the initial kinetic energy.
  sim.step();
  const double e0 = sim.kinetic_energy() + sim.elastic_energy();
  const double e0_sync = synchronised_kinetic_energy(sim) + sim.elastic_energy();
  double max_dev = 0, max_dev_sync = 0;
  std::size_t max_contacts = 0, contact_samples = 0, wall_touches = 0;
  const auto start = std::chrono::steady_clock::now();
  const int blocks = 100, block_steps = 1000;
  for (int b = 0; b < blocks; ++b) {
    sim.run_steps(block_steps);
    const double e = sim.kinetic_energy() + sim.elastic_energy();
    max_dev = std::max(max_dev, std::abs(e - e0) / e0);
    const double e_sync = synchronised_kinetic_energy(sim) + sim.elastic_energy();
    max_dev_sync = std::max(max_dev_sync, std::abs(e_sync - e0_sync) / e0_sync);
    const ContactStatistics cs = sim.contact_statistics();
    max_contacts = std::max(max_contacts, cs.contact_count);
    contact_samples += cs.contact_count;
    wall_touches += cs.wall_contact_count;
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const double e_end = sim.kinetic_energy() + sim.elastic_energy();
  std::printf(
      "  energy: E0 %.9e J, E_end %.9e J, final rel. deviation %.3e, max over samples %.3e; "
      "contacts per sample: mean %.1f, max %zu (wall %zu in total); %.1f s for 1e5 steps\n",
      e0, e_end, std::abs(e_end - e0) / e0, max_dev, static_cast<double>(contact_samples) / blocks,
      max_contacts, wall_touches, seconds);
  // Each contact in progress lasts ~t_c and involves ~2 spheres.
  const double collisions_per_sphere = 2.0 * (static_cast<double>(contact_samples) / blocks) *
                                       (sim.time() / t_c) / static_cast<double>(p.size());
  std::printf(
      "  energy: synchronised-velocity energy max rel. deviation %.3e; ~%.0f collisions per "
      "sphere\n",
      max_dev_sync, collisions_per_sphere);
  EXPECT_LT(max_dev, 1e-4);
  EXPECT_LT(max_dev_sync, 1e-5);
  // The gas really collided: contacts were in progress at the samples, and nothing escaped.
  EXPECT_GT(contact_samples, 100u);
  for (std::size_t i = 0; i < sim.particles().size(); ++i) {
    const Vec3& x = sim.particles().position[i];
    for (int c = 0; c < 3; ++c) {
      ASSERT_GT(x[c], 0.5 * r);
      ASSERT_LT(x[c], box - 0.5 * r);
    }
  }
}

}  // namespace
}  // namespace micpdem::verification
