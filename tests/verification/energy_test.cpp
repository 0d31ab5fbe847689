// (h) Energy conservation of a frictionless, undamped granular gas in a closed box.
//
// 1000 spheres (R = 1 cm) with random velocities (|v| ~ 1 m/s) in a cube of 6 plane walls, no
// gravity, friction angle 0, no viscosity, no local damping: every contact is a conservative linear
// spring, so E = kinetic_energy() + elastic_energy() must stay constant.
//
// Discretisation: the leapfrog scheme conserves a shadow energy exactly for a linear spring, but
// (1) each contact switches on and off between grid points, an energy error per collision of order
// (omega dt)^2 of the collision energy, with random sign; (2) kinetic_energy() uses the half-step
// velocities v(t + dt/2) while elastic_energy() uses the overlaps at t, a mismatch of
// m v a dt / 2 per contact in progress (of either sign). With dt = t_c / 200 for sphere-sphere
// contacts (omega dt = 0.016) and a dilute gas (solid fraction 5 %, ~1 % of spheres in contact at
// any time) both are ~1e-5 of the total. Tolerance: 1e-4 relative (the brief's), checked every 1000
// steps, over 1e5 steps (~12 collisions per sphere).
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>

#include "verification_support.hpp"

namespace micpdem::verification {
namespace {

TEST(EnergyConservation, FrictionlessGasInClosedBox) {
  const double r = 0.01, density = 2500.0, box = 0.44;
  const int per_side = 10;  // 1000 spheres
  const double m = sphere_mass(r, density);
  // Sphere-sphere contact duration t_c = pi sqrt((m/2) / (E r)) set to 200 steps.
  const double dt = 1e-5;
  const double t_c = 200.0 * dt;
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
  double max_dev = 0;
  std::size_t max_contacts = 0, contact_samples = 0, wall_touches = 0;
  const auto start = std::chrono::steady_clock::now();
  const int blocks = 100, block_steps = 1000;
  for (int b = 0; b < blocks; ++b) {
    sim.run_steps(block_steps);
    const double e = sim.kinetic_energy() + sim.elastic_energy();
    max_dev = std::max(max_dev, std::abs(e - e0) / e0);
    const ContactStatistics cs = sim.contact_statistics();
    max_contacts = std::max(max_contacts, cs.contact_count);
    contact_samples += cs.contact_count;
    wall_touches += cs.wall_contact_count;
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const double e_end = sim.kinetic_energy() + sim.elastic_energy();
  std::printf("  energy: E0 %.9e J, E_end %.9e J, final rel. deviation %.3e, max over samples %.3e; "
              "contacts per sample: mean %.1f, max %zu (wall %zu in total); %.1f s for 1e5 steps\n",
              e0, e_end, std::abs(e_end - e0) / e0, max_dev,
              static_cast<double>(contact_samples) / blocks, max_contacts, wall_touches, seconds);
  EXPECT_LT(max_dev, 1e-4);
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
