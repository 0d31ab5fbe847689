// YADE 2023.02a parity of the bond moments and of the contact after a shear break
// (Law2_ScGeom6D_CohFrictPhys_CohesionMoment, incremental form): twisting has its own plastic limit
// (elastic when none is given), a sheared bond with a stress-free reference keeps that reference
// as a frictional contact, and kinematically driven spheres and walls follow prescribed paths.
#include <gtest/gtest.h>

#include <cmath>

#include "bonds/bond_law.hpp"
#include "verification_support.hpp"

namespace micpdem::verification {
namespace {

constexpr double kRadius = 1e-3;
constexpr double kDensity = 2500.0;

// Two fixed (kinematically driven) spheres on the x axis, bonded with `reference`.
Simulation bonded_pair(const BondParameters& params, double distance, double dt,
                       BondCreation::Reference reference) {
  MaterialTable materials({make_material(1e8, 0.3, 0.5)});  // k_n of a plain contact: 1e5 N/m
  ParticleStore p;
  p.add(Vec3(0, 0, 0), kRadius, kDensity, 0, Vec3::Zero(), Vec3::Zero(), true);
  p.add(Vec3(distance, 0, 0), kRadius, kDensity, 0, Vec3::Zero(), Vec3::Zero(), true);
  Simulation sim(materials, p, {}, make_settings(dt));
  BondCreation rule;
  rule.distance_factor = 1.05;
  rule.reference = reference;
  EXPECT_EQ(sim.create_bonds(rule, [&](ParticleId, ParticleId) { return params; }), 1u);
  return sim;
}

Vec3& velocity_of(Simulation& sim, ParticleId id) {
  return sim.particles().velocity[sim.particles().index_of(id)];
}
Vec3& spin_of(Simulation& sim, ParticleId id) {
  return sim.particles().angular_velocity[sim.particles().index_of(id)];
}

std::size_t active_pair_contacts(const Simulation& sim) {
  std::size_t n = 0;
  for (std::uint8_t a : sim.pair_contacts().active) n += a;
  return n;
}

// A bond with a bending limit but no twisting limit twists elastically past the bending limit's
// moment (YADE etaTwist = -1), and with a twisting limit it saturates there.
TEST(BondParity, TwistIsElasticWithoutItsOwnLimitAndCappedWithIt) {
  const double kn = 1e5, ks = 3e4, eta = 0.2, dt = 1e-6, spin = 0.1;
  BondParameters p = make_bond(kn, ks, 10.0, 10.0, 0.5);
  p.rolling_stiffness = p.twist_stiffness = 2.0 * ks * kRadius * kRadius;
  p.rolling_limit_length = eta * kRadius;  // bending: plastic at eta R |F_n|
  const double limit = eta * kRadius * 1.0;  // F_n = k_n * 1e-5 = 1 N
  const int steps = static_cast<int>(3.0 * limit / (p.twist_stiffness * spin * dt));

  Simulation elastic = bonded_pair(p, 2 * kRadius - 1e-5, dt, BondCreation::Reference::kYade);
  spin_of(elastic, 1) = Vec3(spin, 0, 0);  // about the bond axis: twist only
  elastic.run_steps(static_cast<std::uint64_t>(steps));
  const double m = elastic.bonds().state[0].twist_moment.norm();
  EXPECT_NEAR(m, p.twist_stiffness * spin * dt * steps, 1e-9 * m);
  EXPECT_GT(m, 2.5 * limit);
  EXPECT_EQ(elastic.bonds().state[0].rolling_moment.norm(), 0.0);

  p.twist_limit_length = eta * kRadius;
  Simulation capped = bonded_pair(p, 2 * kRadius - 1e-5, dt, BondCreation::Reference::kYade);
  spin_of(capped, 1) = Vec3(spin, 0, 0);
  capped.run_steps(static_cast<std::uint64_t>(steps));
  EXPECT_NEAR(capped.bonds().state[0].twist_moment.norm(), limit, 1e-9 * limit);
  EXPECT_EQ(capped.intact_bond_count(), 1u);
}

// YADE keeps `unp` after a shear break: with a stress-free reference the frictional contact
// goes on with F_n = k_n (u_n - u_ref), continuous across the break, not k_n u_n; once
// u_n < u_ref the interaction ends and a later contact starts afresh with the materials' law.
TEST(BondParity, ShearBreakKeepsTheStressFreeReference) {
  const double kn = 2e5, ks = 6e4, a_s = 0.5, mu = 0.4, dt = 1e-6;
  const double u_ref = 1e-5;
  Simulation sim = bonded_pair(make_bond(kn, ks, 100.0, a_s, mu), 2 * kRadius - u_ref, dt,
                               BondCreation::Reference::kStressFree);
  sim.step();
  ASSERT_NEAR(sim.bonds().state[0].normal_force, 0.0, 1e-12);
  // Press by another 5e-6 m: F_n = k_n 5e-6 = 1 N (k_n u_n would be 3 N).
  velocity_of(sim, 1) = Vec3(-5e-3, 0, 0);
  sim.run_steps(1000);
  velocity_of(sim, 1) = Vec3::Zero();
  sim.step();
  ASSERT_NEAR(sim.bonds().state[0].normal_force, 1.0, 1e-6);
  // Shear until the bond breaks at a_s + F_n mu = 0.9 N (k_s 1e-9 m = 6e-5 N per step).
  velocity_of(sim, 1) = Vec3(0, 1e-3, 0);
  for (int s = 0; s < 1000000 && sim.intact_bond_count() == 1; ++s) sim.step();
  ASSERT_EQ(sim.cracks().size(), 1u);
  ASSERT_EQ(sim.cracks()[0].mode, BondBreak::kShear);
  sim.run_steps(1000);
  const BondState& s = sim.bonds().state[0];
  EXPECT_EQ(sim.bonds().sliding[0], 1u);
  EXPECT_EQ(active_pair_contacts(sim), 0u);  // the bond slot is the contact
  EXPECT_NEAR(s.normal_force, 1.0, 0.02);    // continuous across the break
  EXPECT_NEAR(s.shear_force.norm(), mu * s.normal_force, 1e-9);

  // Separate to u_n = u_ref / 2: still overlapping, but below the reference: the sliding contact
  // ends, and the pair's own contact starts with the material's k_n = 1e5 N/m on u_n.
  const double target = 2 * kRadius - 0.5 * u_ref;
  velocity_of(sim, 1) = Vec3(1e-3, 0, 0);
  while ((sim.particles().position[sim.particles().index_of(1)]).norm() < target) sim.step();
  velocity_of(sim, 1) = Vec3::Zero();
  sim.run_steps(2);
  EXPECT_EQ(sim.bonds().sliding[0], 0u);
  ASSERT_EQ(active_pair_contacts(sim), 1u);
  const double distance = sim.particles().position[sim.particles().index_of(1)].norm();
  for (std::size_t e = 0; e < sim.pair_contacts().active.size(); ++e) {
    if (!sim.pair_contacts().active[e]) continue;
    EXPECT_NEAR(sim.pair_contacts().history[e].normal_force, 1e5 * (2 * kRadius - distance),
                1e-9);
  }
}

// The default reference keeps an overlapping bond's compression (u_ref = 0): after a shear break
// the pair entry takes over exactly as before (no sliding state).
TEST(BondParity, ZeroReferenceHandsOverToThePairContact) {
  const double kn = 1e5, ks = 3e4, dt = 1e-6;
  Simulation sim = bonded_pair(make_bond(kn, ks, 10.0, 0.5, 0.4), 2 * kRadius - 1e-5, dt,
                               BondCreation::Reference::kKeepCompression);
  velocity_of(sim, 1) = Vec3(0, 1e-3, 0);
  for (int s = 0; s < 1000000 && sim.intact_bond_count() == 1; ++s) sim.step();
  ASSERT_EQ(sim.cracks().size(), 1u);
  sim.step();
  EXPECT_EQ(sim.bonds().sliding[0], 0u);
  EXPECT_EQ(active_pair_contacts(sim), 1u);
}

// A fixed sphere on a piecewise-linear velocity path moves by the path's exact integral (the
// path is sampled at the middle of each step), and holds the last value after the last time.
TEST(PrescribedMotion, FixedSphereFollowsAPiecewiseLinearPath) {
  MaterialTable materials({make_material(1e8, 0.3, 0.5)});
  ParticleStore p;
  p.add(Vec3(0, 0, 0), kRadius, kDensity, 0, Vec3::Zero(), Vec3::Zero(), true);
  const double dt = 1e-6;
  Simulation sim(materials, p, {}, make_settings(dt));
  // 0 -> 1 m/s along x over 1 ms, then back to 0 at 2 ms; spin 0 -> 10 rad/s about z.
  sim.set_prescribed_motion(0, VectorPath({0.0, 1e-3, 2e-3}, {Vec3::Zero(), Vec3(1, 0, 0),
                                                              Vec3::Zero()}),
                            VectorPath({0.0, 1e-3}, {Vec3::Zero(), Vec3(0, 0, 10)}));
  sim.run_steps(1000);
  EXPECT_NEAR(sim.particles().position[0].x(), 0.5e-3, 1e-15);
  sim.run_steps(1000);
  EXPECT_NEAR(sim.particles().position[0].x(), 1.0e-3, 1e-15);
  sim.run_steps(1000);
  EXPECT_NEAR(sim.particles().position[0].x(), 1.0e-3, 1e-15);
  EXPECT_NEAR(sim.particles().angular_velocity[0].z(), 10.0, 1e-12);

  ParticleStore free;
  free.add(Vec3(0, 0, 0), kRadius, kDensity, 0);
  Simulation other(materials, free, {}, make_settings(dt));
  EXPECT_THROW(other.set_prescribed_motion(0, VectorPath({0.0}, {Vec3(1, 0, 0)}), {}),
               std::invalid_argument);
}

// The torque of the grains on a wall, about the wall's origin: a sphere pressed onto a plane
// at x = 10 mm gives M = r x F.
TEST(WallTorque, IsTheMomentOfTheContactForceAboutTheOrigin) {
  MaterialTable materials({make_material(1e8, 0.3, 0.5)});
  ParticleStore p;
  const double overlap = 1e-6;
  p.add(Vec3(0.01, 0, kRadius - overlap), kRadius, kDensity, 0, Vec3::Zero(), Vec3::Zero(), true);
  Simulation sim(materials, p, {plane_wall(Vec3::Zero(), Vec3::UnitZ())}, make_settings(1e-7));
  sim.step();
  const double fn = 1e8 * kRadius * overlap;  // k_n = E R against a wall
  const Wall& w = sim.walls()[0];
  EXPECT_NEAR(w.force.z(), -fn, 1e-9 * fn);
  EXPECT_NEAR(w.torque.y(), 0.01 * fn, 1e-9 * 0.01 * fn);
  EXPECT_NEAR(w.torque.x(), 0.0, 1e-15);
  EXPECT_NEAR(w.torque.z(), 0.0, 1e-15);
}

// A wall on a velocity path moves by its integral.
TEST(PrescribedMotion, WallFollowsAPiecewiseLinearPath) {
  MaterialTable materials({make_material(1e8, 0.3, 0.5)});
  Wall wall = plane_wall(Vec3::Zero(), Vec3::UnitZ());
  wall.velocity_path = VectorPath({0.0, 1e-3}, {Vec3::Zero(), Vec3(0, 0, 2)});
  ParticleStore p;
  p.add(Vec3(0, 0, 1.0), kRadius, kDensity, 0, Vec3::Zero(), Vec3::Zero(), true);
  Simulation sim(materials, p, {wall}, make_settings(1e-6));
  sim.run_steps(1000);
  EXPECT_NEAR(sim.walls()[0].origin.z(), 1e-3, 1e-15);
  sim.run_steps(1000);
  EXPECT_NEAR(sim.walls()[0].origin.z(), 1e-3 + 2e-3, 1e-15);
}

}  // namespace
}  // namespace micpdem::verification
