// Non-fragile (ductile) bonds against YADE 2023.02a (reference-yade-law.md section 2.3 and
// appendix A): plastic tension holds -a_n and moves the reference (unp), unpMax deletes the bond,
// sliding keeps the cohesion and applies no tension, and moments are capped instead of breaking.
#include <gtest/gtest.h>

#include <cmath>

#include "bonds/bond_law.hpp"
#include "verification_support.hpp"

namespace micpdem::verification {
namespace {

ContactKinematics along_x(double penetration, const Vec3& relative_velocity = Vec3::Zero()) {
  ContactKinematics k;
  k.normal = Vec3(1, 0, 0);
  k.penetration = penetration;
  k.relative_velocity = relative_velocity;
  k.normal_velocity = relative_velocity.x();
  k.angular_velocity_1 = Vec3::Zero();
  k.angular_velocity_2 = Vec3::Zero();
  return k;
}

BondParameters ductile(double max_plastic_separation) {
  BondParameters p = make_bond(1e5, 3e4, 1.0, 1.0, std::tan(0.5));
  p.fragile = false;
  p.max_plastic_separation = max_plastic_separation;
  return p;
}

// YADE: non-fragile, unpMax = -1, pulled to a gap of 2e-5 with k_n = 1e5, a_n = 1 N: Fn = -1 N,
// unp = -1e-5. Unloading is elastic from the moved reference.
TEST(DuctileBond, PlasticTensionHoldsTheAdhesionAndMovesTheReference) {
  const BondParameters p = ductile(std::numeric_limits<double>::infinity());
  BondState s;
  s.normal = Vec3(1, 0, 0);
  const BondForce f = evaluate_bond(p, along_x(-2e-5), s, 1e-6);
  EXPECT_EQ(f.broken, BondBreak::kNone);
  EXPECT_NEAR(f.force.force.x(), -1.0, 1e-12);
  EXPECT_NEAR(s.reference_penetration, -1e-5, 1e-18);
  EXPECT_NEAR(s.plastic_separation, 1e-5, 1e-18);
  const BondForce back = evaluate_bond(p, along_x(-1.5e-5), s, 1e-6);
  EXPECT_NEAR(back.force.force.x(), -0.5, 1e-9);
  EXPECT_NEAR(s.plastic_separation, 1e-5, 1e-18);  // unloading adds no plastic separation
}

// YADE's default unpMax = 0 deletes a non-fragile bond at its first plastic step; a positive limit
// lets it stretch that far first.
TEST(DuctileBond, BreaksOncePlasticSeparationExceedsItsLimit) {
  BondState s0;
  s0.normal = Vec3(1, 0, 0);
  EXPECT_EQ(evaluate_bond(ductile(0.0), along_x(-2e-5), s0, 1e-6).broken, BondBreak::kTension);

  const BondParameters p = ductile(2e-5);
  BondState s;
  s.normal = Vec3(1, 0, 0);
  EXPECT_EQ(evaluate_bond(p, along_x(-2.9e-5), s, 1e-6).broken, BondBreak::kNone);  // 1.9e-5
  EXPECT_NEAR(s.plastic_separation, 1.9e-5, 1e-17);
  EXPECT_EQ(evaluate_bond(p, along_x(-3.1e-5), s, 1e-6).broken, BondBreak::kTension);
}

// YADE: sliding under tension, Fn_trial = -0.521 N, a_s = 1 N, phi = 0.5 rad: |Fs| = a_s + Fn tan
// phi = 0.7153 and the applied normal force is 0. The bond keeps its cohesion: the next step
// slides at the same limit, not at the frictional one.
TEST(DuctileBond, SlidesAtTheCohesiveLimitWithoutBreaking) {
  const BondParameters p = ductile(std::numeric_limits<double>::infinity());
  BondState s;
  s.normal = Vec3(1, 0, 0);
  const double dt = 1e-6;
  const Vec3 sliding(0, 1.0, 0);  // k_s v dt = 0.03 N per step: far past the limit in 100 steps
  BondForce f;
  for (int i = 0; i < 100; ++i) f = evaluate_bond(p, along_x(-0.521e-5, sliding), s, dt);
  EXPECT_EQ(f.broken, BondBreak::kNone);
  const double limit = 1.0 - 0.521 * std::tan(0.5);
  EXPECT_NEAR(limit, 0.7154, 1e-4);
  EXPECT_NEAR(s.shear_force.norm(), limit, 1e-12);
  EXPECT_NEAR(f.force.force.x(), 0.0, 1e-15);  // no tension applied while sliding
  EXPECT_NEAR(std::abs(f.force.force.y()), limit, 1e-12);

  // The same history on a fragile bond breaks, and then slides at the frictional limit (0 here).
  BondParameters fragile = p;
  fragile.fragile = true;
  BondState t;
  t.normal = Vec3(1, 0, 0);
  BondBreak broke = BondBreak::kNone;
  for (int i = 0; i < 100 && broke == BondBreak::kNone; ++i) {
    broke = evaluate_bond(fragile, along_x(-0.521e-5, sliding), t, dt).broken;
  }
  EXPECT_EQ(broke, BondBreak::kShear);
}

// With moment breakage a fragile bond breaks at its bending strength; a non-fragile one holds the
// moment there.
TEST(DuctileBond, MomentsAreCappedAtTheirStrengthInsteadOfBreaking) {
  BondParameters p = ductile(std::numeric_limits<double>::infinity());
  p.rolling_stiffness = p.twist_stiffness = 1e-3;
  p.moment_breakage = true;
  p.rolling_adhesion = 2e-6;
  p.twist_adhesion = 3e-6;
  p.rolling_limit_length = p.twist_limit_length = 0.0;
  BondState s;
  s.normal = Vec3(1, 0, 0);
  ContactKinematics k = along_x(1e-6);
  k.angular_velocity_2 = Vec3(1.0, 1.0, 0);  // twist about x, bending about y
  BondForce f;
  for (int i = 0; i < 150; ++i) f = evaluate_bond(p, k, s, 1e-5);  // k theta = 1.5e-6: elastic
  EXPECT_EQ(f.broken, BondBreak::kNone);
  EXPECT_NEAR(s.rolling_moment.norm(), 1.5e-6, 1e-12);
  EXPECT_NEAR(s.twist_moment.norm(), 1.5e-6, 1e-12);
  for (int i = 0; i < 250; ++i) f = evaluate_bond(p, k, s, 1e-5);  // 4e-6 elastic: both capped
  EXPECT_EQ(f.broken, BondBreak::kNone);
  EXPECT_NEAR(s.rolling_moment.norm(), 2e-6, 1e-15);
  EXPECT_NEAR(s.twist_moment.norm(), 3e-6, 1e-15);

  BondParameters fragile = p;
  fragile.fragile = true;
  BondState t;
  t.normal = Vec3(1, 0, 0);
  BondBreak broke = BondBreak::kNone;
  for (int i = 0; i < 400 && broke == BondBreak::kNone; ++i) {
    broke = evaluate_bond(fragile, k, t, 1e-5).broken;
  }
  EXPECT_EQ(broke, BondBreak::kMoment);
}

}  // namespace
}  // namespace micpdem::verification
