// Rigid clumps: a free asymmetric clump keeps its angular momentum and kinetic energy and shows
// the intermediate-axis (Dzhanibekov) instability; a clump resting on a plane carries exactly its
// weight; members never interact with each other.
#include <gtest/gtest.h>

#include <cmath>

#include "verification_support.hpp"

namespace micpdem::verification {
namespace {

constexpr double kDensity = 2500.0;

// Three touching spheres of different radii in an L: three distinct principal moments.
Simulation asymmetric_clump(const SimulationSettings& settings) {
  MaterialTable materials({make_material(1e7, 0.3, 0.5)});
  ParticleStore p;
  p.add(Vec3(0, 0, 0), 1.0e-3, kDensity, 0);
  p.add(Vec3(1.8e-3, 0, 0), 0.8e-3, kDensity, 0);
  p.add(Vec3(0, 1.6e-3, 0), 0.6e-3, kDensity, 0);
  Simulation sim(materials, p, {}, settings);
  sim.add_clump({0, 1, 2});
  return sim;
}

Vec3 body_rate(const Simulation& sim) {
  const ClumpStore& c = sim.clumps();
  return c.orientation[0].conjugate() * c.angular_velocity[0];
}

TEST(Clump, FreeAsymmetricClumpConservesAngularMomentumAndEnergy) {
  const Vec3 spin(40.0, -25.0, 60.0);  // rad/s, |w| ~ 76
  const double dt = 1e-5;              // |w| dt ~ 8e-4 rad per step
  Simulation sim = asymmetric_clump(make_settings(dt));
  sim.set_clump_velocity(0, Vec3(0.01, 0, 0), spin);
  const Vec3 momentum0 = sim.clumps().angular_momentum[0];
  const double x0 = sim.clumps().position[0].x();
  const double energy0 = sim.kinetic_energy();
  const Vec3 inertia = sim.clumps().principal_inertia[0];
  ASSERT_LT(inertia[0], inertia[1]);
  ASSERT_LT(inertia[1], inertia[2]);
  double max_energy_error = 0;
  for (int s = 0; s < 100; ++s) {
    sim.run_steps(1000);
    max_energy_error = std::max(max_energy_error, std::abs(sim.kinetic_energy() / energy0 - 1));
  }
  EXPECT_LT((sim.clumps().angular_momentum[0] - momentum0).norm(), 1e-12 * momentum0.norm());
  EXPECT_LT(max_energy_error, 1e-6);
  // The centre moves uniformly: 1e5 steps of 1e-5 s at 0.01 m/s.
  EXPECT_NEAR(sim.clumps().position[0].x() - x0, 0.01, 1e-12);
  // The members keep their distances (rigid).
  const ParticleStore& p = sim.particles();
  EXPECT_NEAR((p.position[p.index_of(1)] - p.position[p.index_of(0)]).norm(), 1.8e-3, 1e-12);
  EXPECT_NEAR((p.position[p.index_of(2)] - p.position[p.index_of(0)]).norm(), 1.6e-3, 1e-12);
  std::cout << "max |dE/E| over 1e5 steps: " << max_energy_error << "\n";
}

// Spin about principal axis `axis` with a 1e-3 perturbation about the other two; returns whether
// the spin component about `axis` ever reverses within `steps`.
bool spin_reverses(int axis, int steps) {
  const double dt = 1e-5;
  Simulation sim = asymmetric_clump(make_settings(dt));
  Vec3 body = Vec3::Constant(1e-3 * 50.0);
  body[axis] = 50.0;
  sim.set_clump_velocity(0, Vec3::Zero(), sim.clumps().orientation[0] * body);
  for (int s = 0; s < steps; ++s) {
    sim.step();
    if (body_rate(sim)[axis] < 0) return true;
  }
  return false;
}

TEST(Clump, IntermediateAxisIsUnstable) {
  EXPECT_TRUE(spin_reverses(1, 200000));   // intermediate axis: flips over
  EXPECT_FALSE(spin_reverses(0, 200000));  // smallest moment: stable
  EXPECT_FALSE(spin_reverses(2, 200000));  // largest moment: stable
}

TEST(Clump, RestingOnAPlaneCarriesExactlyItsWeight) {
  const double g = 9.81;
  MaterialTable materials({make_material(1e7, 0.3, 0.5, 0.5)});
  ParticleStore p;
  p.add(Vec3(0, 0, 1.0e-3), 1.0e-3, kDensity, 0);
  p.add(Vec3(1.5e-3, 0, 1.0e-3), 1.0e-3, kDensity, 0);  // overlapping dyad, lying flat
  Simulation sim(materials, p, {plane_wall(Vec3::Zero(), Vec3::UnitZ())},
                 make_settings(2e-6, Vec3(0, 0, -g), 0.3));
  sim.add_clump({0, 1});
  const double mass = sim.clumps().mass[0];
  // The union, not the sum: two spheres at d = 1.5 r overlap by a lens.
  EXPECT_LT(mass, 2 * sphere_mass(1e-3, kDensity));
  sim.run_steps(100000);
  EXPECT_NEAR(sim.walls()[0].force.z(), -mass * g, 1e-9 * mass * g);
  EXPECT_LT(sim.clumps().velocity[0].norm(), 1e-9);
  // Members are never a contact pair.
  EXPECT_EQ(sim.neighbors().pair_count(), 0u);
}

}  // namespace
}  // namespace micpdem::verification
