// (a) Undamped elastic normal impact (Chung & Ooi 2011, test 1): sphere-sphere and sphere-wall.
//
// Linear spring k_n, no dashpot, no gravity: the overlap is a half sine of the oscillator
// sqrt(k_n / m_eff), so the contact lasts t_c = pi sqrt(m_eff / k_n) and the restitution is 1.
//
// Discretisation: dt = t_c / 203.7 (a non-integer ratio, so that the step count is not trivially
// exact). The contact is counted in whole steps (steps whose force
// evaluation sees an overlap), so the measured duration n*dt differs from t_c by less than one
// step (0.5 %) plus the leapfrog frequency error (omega dt)^2 / 24 ~ 1e-5. Tolerance: 2 steps (1
// %). The leapfrog scheme is symplectic; the only energy error comes from the two instants where
// the force switches on and off between grid points, of order (omega dt)^2 ~ 2.5e-4 in energy, i.e.
// ~1e-4 in e. Tolerance on e: 1e-3.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "verification_support.hpp"

namespace micpdem::verification {
namespace {

constexpr double kModulus = 1e7;  // Pa: k_n = E R = 1e5 N/m for R = 1 cm
constexpr double kDensity = 2500.0;

void check_sphere_sphere(double r1, double r2, double approach_speed) {
  MaterialTable materials({make_material(kModulus, 0.25, 0.5, 1.0, kDensity)});
  const double m1 = sphere_mass(r1, kDensity), m2 = sphere_mass(r2, kDensity);
  const double m_eff = m1 * m2 / (m1 + m2);
  const double kn = 2.0 * kModulus * r1 * r2 / (r1 + r2);
  const double t_c = kPi * std::sqrt(m_eff / kn);
  const double dt = t_c / 203.7;

  // Momentum-free approach: v1 = +u m2/(m1+m2), v2 = -u m1/(m1+m2) along x; a small gap.
  const double v1 = approach_speed * m2 / (m1 + m2);
  const double v2 = -approach_speed * m1 / (m1 + m2);
  const double gap = 20.5 * approach_speed * dt;
  ParticleStore p;
  p.add(Vec3(0, 0, 0), r1, kDensity, 0, Vec3(v1, 0, 0));
  p.add(Vec3(r1 + r2 + gap, 0, 0), r2, kDensity, 0, Vec3(v2, 0, 0));
  Simulation sim(materials, p, {}, make_settings(dt));

  const ImpactRecord rec = run_through_impact(sim, 2000);
  ASSERT_TRUE(rec.separated);
  EXPECT_EQ(rec.last_step - rec.first_step + 1, rec.contact_steps) << "contact not contiguous";
  const double duration = static_cast<double>(rec.contact_steps) * dt;
  const auto& q = sim.particles();
  const double v1_after = q.velocity[q.index_of(0)].x();
  const double v2_after = q.velocity[q.index_of(1)].x();
  const double e = (v2_after - v1_after) / approach_speed;
  std::printf(
      "  sphere-sphere r1=%g r2=%g: t_c measured %.6e s, closed form %.6e s (%.3f %%), e = %.7f\n",
      r1, r2, duration, t_c, 100.0 * (duration / t_c - 1.0), e);
  EXPECT_NEAR(duration, t_c, 2.0 * dt);
  EXPECT_NEAR(e, 1.0, 1e-3);
  // Central impact: no rotation, no lateral motion, momentum conserved.
  EXPECT_NEAR(m1 * v1_after + m2 * v2_after, 0.0, 1e-12 * m1 * approach_speed);
  EXPECT_EQ(q.angular_velocity[0].norm(), 0.0);
  EXPECT_EQ(q.angular_velocity[1].norm(), 0.0);
}

TEST(ElasticNormalImpact, SphereSphereEqualRadii) {
  check_sphere_sphere(0.01, 0.01, 0.2);
}

// Unequal radii exercise k_n = 2 E R1 R2 / (R1 + R2) and m_eff = m1 m2 / (m1 + m2).
TEST(ElasticNormalImpact, SphereSphereUnequalRadii) {
  check_sphere_sphere(0.01, 0.015, 0.2);
}

TEST(ElasticNormalImpact, SphereWall) {
  const double r = 0.01, v0 = 0.2;
  MaterialTable materials({make_material(kModulus, 0.25, 0.5, 1.0, kDensity)});
  const double m = sphere_mass(r, kDensity);
  const double kn = kModulus * r;              // the wall takes the sphere radius on both sides
  const double t_c = kPi * std::sqrt(m / kn);  // a wall is an infinite mass
  const double dt = t_c / 203.7;
  ParticleStore p;
  p.add(Vec3(0, 0, r + 20.5 * v0 * dt), r, kDensity, 0, Vec3(0, 0, -v0));
  Simulation sim(materials, p, {plane_wall(Vec3::Zero(), Vec3::UnitZ())}, make_settings(dt));

  const ImpactRecord rec = run_through_impact(sim, 2000);
  ASSERT_TRUE(rec.separated);
  EXPECT_EQ(rec.last_step - rec.first_step + 1, rec.contact_steps);
  const double duration = static_cast<double>(rec.contact_steps) * dt;
  const double e = sim.particles().velocity[0].z() / v0;
  std::printf("  sphere-wall: t_c measured %.6e s, closed form %.6e s (%.3f %%), e = %.7f\n",
              duration, t_c, 100.0 * (duration / t_c - 1.0), e);
  EXPECT_NEAR(duration, t_c, 2.0 * dt);
  EXPECT_NEAR(e, 1.0, 1e-3);
  // Peak force of the half sine: k_n * v0 / omega = v0 sqrt(k_n m) (to ~(omega dt)^2).
  EXPECT_NEAR(rec.max_normal_force, v0 * std::sqrt(kn * m), 1e-3 * v0 * std::sqrt(kn * m));
}

}  // namespace
}  // namespace micpdem::verification
