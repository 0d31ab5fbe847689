// Contact-parameter combination rules against the values YADE 2023.02a printed for the same
// inputs (shared/docs/reference-yade-law.md, Appendix A).
#include <gtest/gtest.h>

#include <cmath>

#include "contact/contact_law.hpp"
#include "materials/material.hpp"

using namespace micpdem;

namespace {
Material make(double young, double ratio, double angle, double alpha_r, double alpha_tw,
              double eta_r, double eta_tw) {
  Material m;
  m.contact_modulus = young;
  m.stiffness_ratio = ratio;
  m.friction_angle = angle;
  m.rolling_stiffness_coefficient = alpha_r;
  m.twist_stiffness_coefficient = alpha_tw;
  m.rolling_friction_coefficient = eta_r;
  m.twist_friction_coefficient = eta_tw;
  return m;
}
}  // namespace

TEST(ContactParameters, MatchYadeAppendixA) {
  // YADE: E = 1e8 / 2e8, R = 1 / 2 mm, poisson 0.3 / 0.2, alphaKr 2 / 4, alphaKtw 1 / 3,
  // frictionAngle 0.6 / 0.4, etaRoll 0.1 / 0.3, etaTwist 0.2 / 0.05.
  MaterialTable table(
      {make(1e8, 0.3, 0.6, 2.0, 1.0, 0.1, 0.2), make(2e8, 0.2, 0.4, 4.0, 3.0, 0.3, 0.05)});
  const ContactParameters p = make_contact_parameters(table.pair(0, 1), 1e-3, 2e-3, 1.0);
  EXPECT_NEAR(p.normal_stiffness, 160000.0, 1e-9 * 160000.0);
  EXPECT_NEAR(p.shear_stiffness, 43636.36, 0.01);
  EXPECT_NEAR(p.rolling_stiffness, 0.232727, 1e-6);
  EXPECT_NEAR(p.twist_stiffness, 0.130909, 1e-6);
  EXPECT_DOUBLE_EQ(p.friction_coefficient, std::tan(0.4));
  EXPECT_NEAR(p.rolling_limit_length, 1e-4, 1e-15);  // min(0.1 * 1 mm, 0.3 * 2 mm)
  EXPECT_NEAR(p.twist_limit_length, 1e-4, 1e-15);    // min(0.2 * 1 mm, 0.05 * 2 mm)
  // Symmetric in the two sides.
  const ContactParameters q = make_contact_parameters(table.pair(1, 0), 2e-3, 1e-3, 1.0);
  EXPECT_DOUBLE_EQ(q.normal_stiffness, p.normal_stiffness);
  EXPECT_DOUBLE_EQ(q.shear_stiffness, p.shear_stiffness);
}

TEST(ContactParameters, EqualSpheresGiveEtimesR) {
  MaterialTable table({make(5e6, 0.5, 0.46, 0, 0, INFINITY, INFINITY)});
  const ContactParameters p = make_contact_parameters(table.pair(0, 0), 1e-3, 1e-3, 1.0);
  EXPECT_DOUBLE_EQ(p.normal_stiffness, 5000.0);
  EXPECT_DOUBLE_EQ(p.shear_stiffness, 2500.0);
  EXPECT_EQ(p.rolling_stiffness, 0.0);
  EXPECT_TRUE(std::isinf(p.rolling_limit_length));
  EXPECT_EQ(p.normal_damping, 0.0);  // restitution 1
}

TEST(ContactParameters, ZeroRatioOrCoefficientDisablesTheSpring) {
  MaterialTable table({make(1e8, 0.0, 0.5, 2.0, 2.0, 1, 1), make(1e8, 0.3, 0.5, 0.0, 2.0, 1, 1)});
  EXPECT_EQ(make_contact_parameters(table.pair(0, 1), 1e-3, 1e-3, 1.0).shear_stiffness, 0.0);
  const ContactParameters p = make_contact_parameters(table.pair(1, 1), 1e-3, 1e-3, 1.0);
  EXPECT_EQ(p.rolling_stiffness, 0.0);
  EXPECT_GT(p.twist_stiffness, 0.0);
}

TEST(ContactParameters, DampingFromRestitution) {
  // Force-clipped oscillator: e = exp(-zeta (pi - 2 asin zeta) / sqrt(1 - zeta^2)); YADE ViscElMat
  // gives zeta = 0.25528 for en = 0.5 by the same definition.
  for (double e : {0.01, 0.1, 0.5, 0.9}) {
    const double zeta = damping_ratio_from_restitution(e);
    EXPECT_NEAR(clipped_dashpot_restitution(zeta), e, 1e-12) << e;
  }
  EXPECT_NEAR(damping_ratio_from_restitution(0.5), 0.25528, 1e-5);
  EXPECT_GT(damping_ratio_from_restitution(0.1), 1.0);                         // over-damped branch
  EXPECT_NEAR(clipped_dashpot_restitution(1.0 - 1e-9), std::exp(-2.0), 1e-6);  // continuous at 1
  EXPECT_NEAR(clipped_dashpot_restitution(1.0 + 1e-9), std::exp(-2.0), 1e-6);
  EXPECT_EQ(damping_ratio_from_restitution(1.0), 0.0);
  Material m = make(5e6, 0.5, 0.46, 0, 0, INFINITY, INFINITY);
  m.normal_restitution = 0.5;
  MaterialTable table({m});
  // c_n = 2 zeta sqrt(k_n m_eff) for two 1 mm, 2500 kg/m^3 spheres, k_n = 5000 N/m.
  const double mass = 2500.0 * 4.0 / 3.0 * M_PI * 1e-9;
  const ContactParameters p = make_contact_parameters(table.pair(0, 0), 1e-3, 1e-3, mass / 2);
  EXPECT_NEAR(p.normal_damping,
              2 * damping_ratio_from_restitution(0.5) * std::sqrt(5000 * mass / 2), 1e-15);
}
