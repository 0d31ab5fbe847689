// Grain-wall bonds ([bonds] walls = [...]): off by default; when on, a bond to a plane breaks at
// the same strengths as a grain-grain bond (the wall takes the grain's radius), carries a hanging
// grain's weight with the elastic stretch m g / k_n, reports its force on the wall, and hands over
// to a frictional wall contact after a shear break.
#include <gtest/gtest.h>

#include <cmath>

#include "bonds/bond_law.hpp"
#include "verification_support.hpp"

namespace micpdem::verification {
namespace {

constexpr double kRadius = 1e-3;
constexpr double kDensity = 2500.0;

BondParameters wall_bond(double kn, double ks, double normal_adhesion, double shear_adhesion,
                         double friction) {
  return make_bond(kn, ks, normal_adhesion, shear_adhesion, friction, 40);
}

// One grain with its centre at height z above a floor plane (z = 0, normal +z); `fixed` grains
// move with their prescribed velocity.
Simulation grain_on_floor(double z, bool fixed, const SimulationSettings& settings) {
  MaterialTable materials({make_material(1e8, 0.3, 0.5)});
  ParticleStore p;
  p.add(Vec3(0, 0, z), kRadius, kDensity, 0, Vec3::Zero(), Vec3::Zero(), fixed);
  return Simulation(materials, p, {plane_wall(Vec3::Zero(), Vec3::UnitZ())}, settings);
}

BondCreation floor_rule() {
  BondCreation rule;
  rule.distance_factor = 1.05;
  rule.walls = {0};
  return rule;
}

TEST(WallBond, OffByDefault) {
  Simulation sim = grain_on_floor(kRadius, true, make_settings(1e-6));
  BondCreation rule;
  rule.distance_factor = 1.05;
  const BondParameters params = wall_bond(1e5, 3e4, 2.0, 1.0, 0.5);
  EXPECT_EQ(sim.create_bonds(rule, [&](ParticleId, ParticleId) { return params; }), 0u);
  EXPECT_EQ(sim.wall_bonds().size(), 0u);
}

TEST(WallBond, BreaksInTensionAtTheTensileStrengthAndLoadsTheWall) {
  const double kn = 1e5, a_n = 2.0, speed = 1e-4;  // 1e-10 m per step: 1e-5 N resolution
  Simulation sim = grain_on_floor(kRadius, true, make_settings(1e-6));
  const BondParameters params = wall_bond(kn, 0.3 * kn, a_n, 1.0, 0.5);
  ASSERT_EQ(sim.create_bonds(floor_rule(), [&](ParticleId, ParticleId) { return params; }), 1u);
  ASSERT_EQ(sim.wall_bonds().size(), 1u);
  sim.particles().velocity[0] = Vec3(0, 0, speed);
  double max_tension = 0, wall_pull = 0;
  for (int s = 0; s < 400000 && sim.intact_bond_count() == 1; ++s) {
    sim.step();
    if (sim.intact_bond_count() == 1) {
      max_tension = std::max(max_tension, -sim.wall_bonds().state[0].normal_force);
      wall_pull = sim.walls()[0].force.z();  // the grain pulls the floor up
    }
  }
  ASSERT_EQ(sim.cracks().size(), 1u);
  EXPECT_EQ(sim.cracks()[0].mode, BondBreak::kTension);
  EXPECT_EQ(sim.cracks()[0].wall, 0);
  EXPECT_EQ(sim.cracks()[0].id_1, 0u);
  // The crack point is the middle of the gap (as for two grains): half the stretch at breaking.
  EXPECT_NEAR(sim.cracks()[0].position.z(), 0.5 * a_n / kn, 1e-3 * a_n / kn);
  EXPECT_NEAR(max_tension, a_n, 1e-3 * a_n);
  EXPECT_NEAR(wall_pull, max_tension, 1e-12);
  sim.run_steps(10);
  EXPECT_EQ(sim.walls()[0].force.norm(), 0.0);  // broken for good, grain above the floor
}

TEST(WallBond, BreaksInShearAtCohesionPlusFrictionThenSlides) {
  const double kn = 1e5, ks = 3e4, a_s = 0.5, mu = 0.4;
  // Bonded at an overlap of 1e-5 m, kept: F_n = 1 N.
  Simulation sim = grain_on_floor(kRadius - 1e-5, true, make_settings(1e-6));
  const BondParameters params = wall_bond(kn, ks, 10.0, a_s, mu);
  ASSERT_EQ(sim.create_bonds(floor_rule(), [&](ParticleId, ParticleId) { return params; }), 1u);
  sim.step();
  ASSERT_NEAR(sim.wall_bonds().state[0].normal_force, 1.0, 1e-9);
  sim.particles().velocity[0] = Vec3(1e-4, 0, 0);
  double last_shear = 0;
  for (int s = 0; s < 1000000 && sim.intact_bond_count() == 1; ++s) {
    sim.step();
    if (sim.intact_bond_count() == 1) last_shear = sim.wall_bonds().state[0].shear_force.norm();
  }
  ASSERT_EQ(sim.cracks().size(), 1u);
  EXPECT_EQ(sim.cracks()[0].mode, BondBreak::kShear);
  // A plane does not open as the grain slides: F_n stays 1 N, strength a_s + mu.
  EXPECT_NEAR(last_shear, a_s + mu, 1e-3 * (a_s + mu));
  sim.run_steps(1000);
  const ContactSlots& walls = sim.wall_contacts();
  std::size_t active = 0;
  for (std::size_t e = 0; e < walls.active.size(); ++e) {
    if (!walls.active[e]) continue;
    ++active;
    EXPECT_NEAR(walls.history[e].normal_force, 1.0, 1e-9);  // the bond's stiffness goes on
    EXPECT_NEAR(walls.history[e].shear_force.norm(), mu * 1.0, 1e-9);
  }
  EXPECT_EQ(active, 1u);
  EXPECT_NEAR(sim.walls()[0].force.x(), mu, 1e-9);  // friction drags the floor along
}

TEST(WallBond, HangingGrainStretchesByItsWeightOverTheStiffness) {
  // A grain glued under a ceiling (plane at z = 0 facing down), in gravity, damped to rest.
  const double kn = 200.0, g = 9.81;
  const double mass = sphere_mass(kRadius, kDensity);
  MaterialTable materials({make_material(1e8, 0.3, 0.5)});
  ParticleStore p;
  p.add(Vec3(0, 0, -kRadius), kRadius, kDensity, 0, Vec3::Zero(), Vec3::Zero(), false);
  const double period = 2 * kPi * std::sqrt(mass / kn);
  Simulation sim(materials, p, {plane_wall(Vec3::Zero(), -Vec3::UnitZ())},
                 make_settings(period / 200, Vec3(0, 0, -g), 0.3));
  const BondParameters params = wall_bond(kn, 0.3 * kn, 1.0, 1.0, 0.5);
  ASSERT_EQ(sim.create_bonds(floor_rule(), [&](ParticleId, ParticleId) { return params; }), 1u);
  sim.run_steps(20000);  // 100 periods
  const double stretch = -kRadius - sim.particles().position[0].z();
  EXPECT_NEAR(stretch, mass * g / kn, 1e-6 * mass * g / kn);
  EXPECT_NEAR(sim.walls()[0].force.z(), -mass * g, 1e-6 * mass * g);  // the ceiling carries it
  EXPECT_EQ(sim.intact_bond_count(), 1u);
}

}  // namespace
}  // namespace micpdem::verification
