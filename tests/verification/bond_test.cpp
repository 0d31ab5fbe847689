// Cemented bonds (YADE 2023.02a CohFrictPhys semantics): break forces, moment limit, frictional
// contact after breaking, and the elastic deflection of a bonded cantilever under gravity.
#include <gtest/gtest.h>

#include <cmath>

#include "bonds/bond_law.hpp"
#include "verification_support.hpp"

namespace micpdem::verification {
namespace {

constexpr double kRadius = 1e-3;
constexpr double kDensity = 2500.0;

BondParameters bond(double kn, double ks, double normal_adhesion, double shear_adhesion,
                    double friction) {
  return make_bond(kn, ks, normal_adhesion, shear_adhesion, friction);
}

// Two spheres on the x axis at centre distance `distance`, both kinematically driven (fixed
// particles move with their prescribed velocity and spin), bonded with the default reference (an
// overlapping pair keeps its compression).
Simulation bonded_pair(const BondParameters& params, double distance, double dt) {
  MaterialTable materials({make_material(1e8, 0.3, 0.5)});
  ParticleStore p;
  p.add(Vec3(0, 0, 0), kRadius, kDensity, 0, Vec3::Zero(), Vec3::Zero(), true);
  p.add(Vec3(distance, 0, 0), kRadius, kDensity, 0, Vec3::Zero(), Vec3::Zero(), true);
  Simulation sim(materials, p, {}, make_settings(dt));
  BondCreation rule;
  rule.distance_factor = 1.05;
  EXPECT_EQ(sim.create_bonds(rule, [&](ParticleId, ParticleId) { return params; }), 1u);
  return sim;
}

Vec3& velocity_of(Simulation& sim, ParticleId id) {
  return sim.particles().velocity[sim.particles().index_of(id)];
}

TEST(Bond, BreaksInTensionAtTheTensileStrength) {
  const double kn = 1e5, a_n = 2.0;      // N/m, N: breaks at a stretch of 2e-5 m
  const double dt = 1e-6, speed = 1e-4;  // 1e-10 m per step: force resolution 1e-5 N = 5e-6 a_n
  Simulation sim = bonded_pair(bond(kn, 0.3 * kn, a_n, 1.0, 0.5), 2 * kRadius, dt);
  velocity_of(sim, 1) = Vec3(speed, 0, 0);
  double max_tension = 0;
  for (int s = 0; s < 400000 && sim.intact_bond_count() == 1; ++s) {
    sim.step();
    if (sim.intact_bond_count() == 1)
      max_tension = std::max(max_tension, -sim.bonds().state[0].normal_force);
  }
  ASSERT_EQ(sim.intact_bond_count(), 0u);
  ASSERT_EQ(sim.cracks().size(), 1u);
  EXPECT_EQ(sim.cracks()[0].mode, BondBreak::kTension);
  EXPECT_NEAR(max_tension, a_n, 1e-3 * a_n);  // the 0.1 %
  EXPECT_GT(-sim.cracks()[0].normal_force, a_n);
  // Broken for good: the grains are apart, and pushing them back together gives a repulsive,
  // frictional contact that never pulls again.
  velocity_of(sim, 1) = Vec3(-speed, 0, 0);
  sim.run_steps(400000);  // back to an overlap of 2e-5 m
  ASSERT_GT(sim.contact_statistics().contact_count, 0u);
  velocity_of(sim, 1) = Vec3(speed, 0, 0);
  sim.run_steps(300000);  // 1e-5 m beyond touching
  EXPECT_EQ(sim.intact_bond_count(), 0u);
  EXPECT_EQ(sim.contact_statistics().contact_count, 0u);  // no tensile contact, no re-bonding
  EXPECT_EQ(sim.bonds().size(), 1u);
}

TEST(Bond, BreaksInShearAtCohesionPlusFriction) {
  const double kn = 1e5, ks = 3e4, a_s = 0.5, mu = 0.4;
  const double dt = 1e-6;
  // Bonded at an overlap of 1e-5 m, which keeps its compression: F_n = 1 N.
  Simulation sim = bonded_pair(bond(kn, ks, 10.0, a_s, mu), 2 * kRadius - 1e-5, dt);
  sim.step();
  ASSERT_NEAR(sim.bonds().state[0].normal_force, 1.0, 1e-9);
  velocity_of(sim, 1) = Vec3(0, 1e-4, 0);  // ks * 1e-10 m per step = 3e-6 N per step
  double last_shear = 0, last_strength = 0;
  for (int s = 0; s < 1000000 && sim.intact_bond_count() == 1; ++s) {
    sim.step();
    if (sim.intact_bond_count() == 1) {
      last_shear = sim.bonds().state[0].shear_force.norm();
      // Sliding sideways opens the overlap a little (y^2 / 2l), so F_n and the strength drift.
      last_strength = a_s + sim.bonds().state[0].normal_force * mu;
    }
  }
  ASSERT_EQ(sim.cracks().size(), 1u);
  EXPECT_EQ(sim.cracks()[0].mode, BondBreak::kShear);
  EXPECT_NEAR(last_shear, last_strength, 1e-3 * last_strength);  // 0.1 %
  EXPECT_NEAR(last_strength, a_s + 1.0 * mu, 0.02);
  EXPECT_GT(sim.cracks()[0].shear_force, last_strength);
  // After the break the grains still overlap: the contact goes on as a frictional one, sliding at
  // the Coulomb limit F_n tan(phi) with the bond's stiffness and friction.
  sim.run_steps(1000);
  const ContactSlots& pairs = sim.pair_contacts();
  std::size_t active = 0;
  for (std::size_t e = 0; e < pairs.active.size(); ++e) {
    if (!pairs.active[e]) continue;
    ++active;
    EXPECT_NEAR(pairs.history[e].shear_force.norm(), mu * pairs.history[e].normal_force, 1e-9);
    EXPECT_NEAR(pairs.history[e].normal_force, 1.0, 0.03);  // continuous across the break
  }
  EXPECT_EQ(active, 1u);
  EXPECT_EQ(sim.intact_bond_count(), 0u);
}

TEST(Bond, BendingMomentSaturatesAtThePlasticLimit) {
  const double kn = 1e5, ks = 3e4, eta = 0.2;
  BondParameters p = bond(kn, ks, 10.0, 10.0, 0.5);
  p.rolling_stiffness = 1.0 * ks * kRadius * kRadius;
  p.rolling_limit_length = eta * kRadius;
  const double dt = 1e-6;
  Simulation sim = bonded_pair(p, 2 * kRadius - 1e-5, dt);  // F_n = k_n * 1e-5 = 1 N
  // Bend: spin sphere 2 about z (perpendicular to the bond axis).
  sim.particles().angular_velocity[sim.particles().index_of(1)] = Vec3(0, 0, 0.1);
  double previous = 0;
  bool rising_elastic = true;
  for (int s = 0; s < 100000; ++s) {  // the limit is reached after about 67 000 steps
    sim.step();
    const double m = sim.bonds().state[0].rolling_moment.norm();
    const double elastic = p.rolling_stiffness * 0.1 * dt * (s + 1);
    if (elastic < 0.5 * eta * kRadius * 1.0 && std::abs(m - elastic) > 1e-9 * elastic)
      rising_elastic = false;
    previous = m;
  }
  EXPECT_TRUE(rising_elastic);  // M = k_r * theta below the limit
  const double fn = std::abs(sim.bonds().state[0].normal_force);
  EXPECT_NEAR(previous, eta * kRadius * fn, 1e-9 * eta * kRadius * fn);
  EXPECT_EQ(sim.intact_bond_count(), 1u);  // YADE 2023.02a: moments never break a bond
}

TEST(Bond, MomentBreakageWhenEnabled) {
  const double kn = 1e5, ks = 3e4;
  BondParameters p = bond(kn, ks, 10.0, 10.0, 0.5);
  p.rolling_stiffness = ks * kRadius * kRadius;
  p.moment_breakage = true;
  p.rolling_adhesion = 1e-5;  // N m
  Simulation sim = bonded_pair(p, 2 * kRadius, 1e-6);
  // k_r w dt = 3e-9 N m per step: 3e-4 of the strength.
  sim.particles().angular_velocity[sim.particles().index_of(1)] = Vec3(0, 0, 0.1);
  double max_moment = 0;
  for (int s = 0; s < 100000 && sim.intact_bond_count() == 1; ++s) {
    sim.step();
    if (sim.intact_bond_count() == 1)
      max_moment = std::max(max_moment, sim.bonds().state[0].rolling_moment.norm());
  }
  ASSERT_EQ(sim.cracks().size(), 1u);
  EXPECT_EQ(sim.cracks()[0].mode, BondBreak::kMoment);
  EXPECT_NEAR(max_moment, 1e-5, 1e-3 * 1e-5);
}

TEST(Bond, YadeReferenceStartsInTensionAtAGap) {
  // reference = "yade": no stress-free reset; a bond made at a gap g pulls with k_n g at once.
  const double kn = 1e5, gap = 5e-6;
  MaterialTable materials({make_material(1e8, 0.3, 0.5)});
  ParticleStore p;
  p.add(Vec3(0, 0, 0), kRadius, kDensity, 0, Vec3::Zero(), Vec3::Zero(), true);
  p.add(Vec3(2 * kRadius + gap, 0, 0), kRadius, kDensity, 0, Vec3::Zero(), Vec3::Zero(), true);
  Simulation sim(materials, p, {}, make_settings(1e-6));
  BondCreation rule;
  rule.distance_factor = 1.01;
  rule.reference = BondCreation::Reference::kYade;
  ASSERT_EQ(
      sim.create_bonds(rule, [&](ParticleId, ParticleId) { return bond(kn, 3e4, 1.0, 1.0, 0.5); }),
      1u);
  sim.step();
  EXPECT_NEAR(sim.bonds().state[0].normal_force, -kn * gap, 1e-9);
  EXPECT_EQ(sim.intact_bond_count(), 1u);
}

TEST(Bond, CantileverDeflectsByTheElasticAmount) {
  // Sphere 1 clamped (fixed, no spin); sphere 2 bonded to it along x, free, under gravity -z.
  // Static equilibrium of sphere 2: shear force F_s = m g balances gravity; torque about its centre
  // r F_s = k_r theta balances the bending moment. With the YADE kinematics
  // (du_t = w + r theta), the tip deflection is w = -m g (1/k_s + r^2/k_r), theta = m g r / k_r.
  const double kn = 1e4, ks = 4e3, beta = 0.5;
  BondParameters p = bond(kn, ks, 1e3, 1e3, 0.5);
  p.rolling_stiffness = beta * ks * kRadius * kRadius;
  MaterialTable materials({make_material(1e8, 0.3, 0.5)});
  ParticleStore store;
  store.add(Vec3(0, 0, 0), kRadius, kDensity, 0, Vec3::Zero(), Vec3::Zero(), true);
  store.add(Vec3(2 * kRadius, 0, 0), kRadius, kDensity, 0);
  const double m = sphere_mass(kRadius, kDensity);
  const double g = 9.81;
  const double omega = std::sqrt(std::max(ks / m * 3.5, kn / m));
  Simulation sim(materials, store, {}, make_settings(0.05 / omega, Vec3(0, 0, -g), 0.3));
  BondCreation rule;
  ASSERT_EQ(sim.create_bonds(rule, [&](ParticleId, ParticleId) { return p; }), 1u);
  sim.run_steps(200000);
  const std::uint32_t tip = sim.particles().index_of(1);
  const double w = sim.particles().position[tip].z();
  const double expected = -m * g * (1.0 / ks + kRadius * kRadius / p.rolling_stiffness);
  // Small-deflection closed form: |w| ~ 1e-4 r here, so geometric terms are ~1e-4 relative.
  EXPECT_NEAR(w, expected, 1e-3 * std::abs(expected));
  EXPECT_LT(sim.particles().velocity[tip].norm(), 1e-9);
  EXPECT_EQ(sim.intact_bond_count(), 1u);
}

}  // namespace
}  // namespace micpdem::verification
