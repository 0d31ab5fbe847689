// (e) A sphere launched sliding on a plane (Chung & Ooi 2011 test 6 family) and (f) rolling
// resistance of a rolling sphere, both under gravity on a horizontal wall.
//
// The sphere starts at its static overlap delta = m g / k_n (so no normal bounce); delta / R =
// 1e-4.
//
// (e) Sliding phase: F = -mu m g, so v = v0 - mu g t and R w = (5/2) mu g t (I = 2/5 m R^2); the
// slip velocity vanishes at t_roll = 2 v0 / (7 mu g), after which the sphere rolls at 5/7 v0
// (angular momentum about the contact point, m R v + I w, is conserved). After the transition the
// tangential spring, loaded to mu m g, oscillates at sqrt(7 k_s / (2 m)) with velocity amplitude
// mu g / omega_t ~ 1e-3 m/s about the mean; the rolling velocity is therefore measured as the mean
// over 50 ms (~25 oscillation periods). Errors: the torque lever arm R - delta/2 (vs R in the slip
// kinematics) shifts t_roll by ~ (5/7) delta / (2R) ~ 4e-5; time resolution dt / t_roll ~ 1e-4.
// Tolerances: 0.5 % on the rolling velocity, 2 % on t_roll (the brief's).
//
// (f) Rolling without slip against a plastic rolling moment M = eta R |F_n| = eta R m g (wall
// contacts use the sphere radius on both sides, so the limit length is min(eta R, eta R) = eta R):
//   m a = F,  I alpha = -R F - M,  a = R alpha   =>   a = -M / (R (m + I/R^2)) = -(5/7) eta g.
// The sphere stops after t_stop = 7 v0 / (5 eta g) having travelled d = 7 v0^2 / (10 eta g).
// Errors: the elastic ramp of the rolling spring (theta_e = eta m g / (beta k_s R) ~ 2e-5 rad, a
// few microseconds), the tangential spring oscillation excited when the moment sets in (velocity
// amplitude ~ (5/7) eta g / omega_t ~ 2e-4 m/s, i.e. ~ 3e-4 s on t_stop), dt / t_stop < 1e-4.
// Tolerance: 2 % on t_stop and d (the brief's).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "verification_support.hpp"

namespace micpdem::verification {
namespace {

constexpr double kRadius = 0.01, kDensity = 2500.0, kModulus = 1e7, kG = 9.81;

Simulation make_resting_sphere(const Material& material, const Vec3& v, const Vec3& w, double& dt) {
  MaterialTable materials({material});
  const double m = sphere_mass(kRadius, kDensity);
  const double kn = kModulus * kRadius;
  dt = kPi * std::sqrt(m / kn) / 100.0;  // 1/100 of the normal contact duration
  ParticleStore p;
  p.add(Vec3(0, 0, kRadius - m * kG / kn), kRadius, kDensity, 0, v, w);
  return Simulation(materials, p, {plane_wall(Vec3::Zero(), Vec3::UnitZ())},
                    make_settings(dt, Vec3(0, 0, -kG)));
}

TEST(SlidingToRolling, FinalVelocityAndTimeToRolling) {
  const double mu = 0.3, v0 = 1.0;
  double dt;
  Simulation sim = make_resting_sphere(make_material(kModulus, 0.25, mu, 1.0, kDensity),
                                       Vec3(v0, 0, 0), Vec3::Zero(), dt);
  const double t_roll_expected = 2.0 * v0 / (7.0 * mu * kG);
  double t_roll = -1;
  const auto max_steps = static_cast<std::uint64_t>(3.0 * t_roll_expected / dt);
  for (std::uint64_t s = 0; s < max_steps; ++s) {
    const auto& q = sim.particles();
    const double slip = q.velocity[0].x() - kRadius * q.angular_velocity[0].y();
    sim.step();
    const double slip_after = q.velocity[0].x() - kRadius * q.angular_velocity[0].y();
    if (slip > 0.0 && slip_after <= 0.0) {
      // Velocities after step s+1 belong to t = (s + 1/2) dt; interpolate the zero crossing.
      const double frac = slip / (slip - slip_after);
      t_roll = (static_cast<double>(s) - 0.5 + frac) * dt;
      break;
    }
  }
  ASSERT_GT(t_roll, 0.0) << "the sphere never started rolling";
  // Let the transition settle, then average the velocity over 50 ms.
  sim.run_steps(static_cast<std::uint64_t>(0.02 / dt));
  double v_sum = 0, w_sum = 0;
  const auto window = static_cast<std::uint64_t>(0.05 / dt);
  for (std::uint64_t s = 0; s < window; ++s) {
    sim.step();
    v_sum += sim.particles().velocity[0].x();
    w_sum += sim.particles().angular_velocity[0].y();
  }
  const double v_roll = v_sum / static_cast<double>(window);
  const double w_roll = w_sum / static_cast<double>(window);
  std::printf(
      "  sliding->rolling: v %.6f vs 5/7 v0 = %.6f (%.4f %%), R w %.6f, t_roll %.6f s vs "
      "%.6f s (%.4f %%)\n",
      v_roll, 5.0 / 7.0 * v0, 100.0 * (v_roll / (5.0 / 7.0 * v0) - 1.0), kRadius * w_roll, t_roll,
      t_roll_expected, 100.0 * (t_roll / t_roll_expected - 1.0));
  EXPECT_NEAR(v_roll, 5.0 / 7.0 * v0, 0.005 * 5.0 / 7.0 * v0);
  EXPECT_NEAR(kRadius * w_roll, 5.0 / 7.0 * v0, 0.005 * 5.0 / 7.0 * v0);
  EXPECT_NEAR(t_roll, t_roll_expected, 0.02 * t_roll_expected);
  // The sphere stays on the plane: no bounce was excited.
  EXPECT_NEAR(sim.particles().position[0].z(), kRadius, 1e-3 * kRadius);
}

TEST(RollingResistance, StoppingTimeAndDistance) {
  const double mu = 0.5, eta = 0.1, beta = 1.0, v0 = 0.2;
  Material mat = make_material(kModulus, 0.25, mu, 1.0, kDensity);
  mat.rolling_stiffness_coefficient = beta;
  mat.rolling_friction_coefficient = eta;
  double dt;
  Simulation sim = make_resting_sphere(mat, Vec3(v0, 0, 0), Vec3(0, v0 / kRadius, 0), dt);
  const double a = 5.0 / 7.0 * eta * kG;
  const double t_stop_expected = v0 / a;
  const double d_expected = v0 * v0 / (2.0 * a);
  const double x0 = sim.particles().position[0].x();
  double t_stop = -1, d_stop = 0;
  double max_slip = 0;
  const auto max_steps = static_cast<std::uint64_t>(2.0 * t_stop_expected / dt);
  for (std::uint64_t s = 0; s < max_steps; ++s) {
    const double v_before = sim.particles().velocity[0].x();
    sim.step();
    const auto& q = sim.particles();
    max_slip =
        std::max(max_slip, std::abs(q.velocity[0].x() - kRadius * q.angular_velocity[0].y()));
    const double v_after = q.velocity[0].x();
    if (v_before > 0.0 && v_after <= 0.0) {
      const double frac = v_before / (v_before - v_after);
      t_stop = (static_cast<double>(s) - 0.5 + frac) * dt;
      // Position after the step is x((s+1) dt); the velocity is that of the last interval.
      d_stop = q.position[0].x() - x0;
      break;
    }
  }
  ASSERT_GT(t_stop, 0.0) << "the sphere did not stop";
  std::printf(
      "  rolling resistance: t_stop %.6f s vs %.6f s (%.4f %%), distance %.6e m vs %.6e m "
      "(%.4f %%), max slip velocity %.2e m/s\n",
      t_stop, t_stop_expected, 100.0 * (t_stop / t_stop_expected - 1.0), d_stop, d_expected,
      100.0 * (d_stop / d_expected - 1.0), max_slip);
  EXPECT_NEAR(t_stop, t_stop_expected, 0.02 * t_stop_expected);
  EXPECT_NEAR(d_stop, d_expected, 0.02 * d_expected);
  // Rolling without slip throughout (friction needed: (5/7) eta m g < mu m g).
  EXPECT_LT(max_slip, 0.01 * v0);
}

}  // namespace
}  // namespace micpdem::verification
