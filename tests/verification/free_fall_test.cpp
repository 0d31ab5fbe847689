// (g) Free flight under gravity, no contacts: the leapfrog closed form.
//
// The engine's initial velocity is v(-dt/2); after n steps
//   v_n = v0 + n g dt,   x_n = x0 + n v0 dt + g dt^2 n (n + 1) / 2.
// These are the exact discrete solutions; the only error is floating-point rounding, ~n eps
// relative at worst (n = 2000: ~4e-13). Tolerance: 1e-12 relative (the brief's).
//
// With Cundall local damping (YADE dampGravity = true) a body falling from rest has a and
// v + dt a / 2 of the same sign at every step, so each step gains only (1 - lambda) g dt:
//   v_n = n (1 - lambda) g dt   (YADE check: v = -0.8 g dt per step for lambda = 0.2).
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "verification_support.hpp"

namespace micpdem::verification {
namespace {

TEST(FreeFall, LeapfrogClosedForm) {
  const double dt = 1e-4;
  const Vec3 g(0.3, -0.2, -9.81);
  MaterialTable materials({make_material(1e7, 0.25, 0.5)});
  ParticleStore p;
  // Three spheres far apart with different initial velocities and spins (spin stays constant).
  const Vec3 x0[3] = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)};
  const Vec3 v0[3] = {Vec3(0, 0, 0), Vec3(0.5, -1.0, 2.0), Vec3(-3.0, 0.25, -1.5)};
  const Vec3 w0(1.0, -2.0, 3.0);
  for (int k = 0; k < 3; ++k) p.add(x0[k], 0.01, 2500.0, 0, v0[k], w0);
  Simulation sim(materials, p, {}, make_settings(dt, g));
  const std::uint64_t n = 2000;
  for (std::uint64_t s = 0; s < n; ++s) {
    sim.step();
    ASSERT_EQ(sim.contact_statistics().contact_count, 0u);
  }
  const double nd = static_cast<double>(n);
  for (ParticleId id = 0; id < 3; ++id) {
    const std::uint32_t i = sim.particles().index_of(id);
    const Vec3 v_expected = v0[id] + nd * dt * g;
    const Vec3 x_expected = x0[id] + nd * dt * v0[id] + 0.5 * dt * dt * nd * (nd + 1.0) * g;
    const Vec3& v = sim.particles().velocity[i];
    const Vec3& x = sim.particles().position[i];
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(v[c], v_expected[c], 1e-12 * v_expected.norm()) << "particle " << id;
      EXPECT_NEAR(x[c], x_expected[c], 1e-12 * std::max(1.0, x_expected.norm()))
          << "particle " << id;
    }
    EXPECT_EQ(sim.particles().angular_velocity[i], w0);
  }
  EXPECT_NEAR(sim.time(), nd * dt, 1e-15);
}

// A time-step change (Simulation::set_time_step, used by [bonds] time_step) keeps time continuous
// and the leapfrog update exact in free flight: n1 steps of dt1, then n2 of dt2 give
//   v = v0 + g (n1 dt1 + n2 dt2),
//   x = x1 + n2 v1 dt2 + g dt2^2 n2 (n2 + 1) / 2 with x1, v1 the state after the first part.
TEST(FreeFall, TimeStepChangeKeepsTimeAndLeapfrogExact) {
  const double dt1 = 1e-4, dt2 = 3e-6;
  const Vec3 g(0, 0, -9.81), v0(0.5, 0, 1.0);
  MaterialTable materials({make_material(1e7, 0.25, 0.5)});
  ParticleStore p;
  p.add(Vec3::Zero(), 0.01, 2500.0, 0, v0, Vec3::Zero());
  Simulation sim(materials, p, {}, make_settings(dt1, g));
  const std::uint64_t n1 = 700, n2 = 1300;
  sim.run_steps(n1);
  const Vec3 x1 = sim.particles().position[0], v1 = sim.particles().velocity[0];
  sim.set_time_step(dt2);
  EXPECT_EQ(sim.time_step(), dt2);
  EXPECT_NEAR(sim.time(), n1 * dt1, 1e-15);
  sim.run_steps(n2);
  const double t = static_cast<double>(n1) * dt1 + static_cast<double>(n2) * dt2;
  EXPECT_NEAR(sim.time(), t, 1e-15);
  EXPECT_EQ(sim.step_count(), n1 + n2);
  const double m = static_cast<double>(n2);
  const Vec3 v_expected = v0 + t * g;
  const Vec3 x_expected = x1 + m * dt2 * v1 + 0.5 * dt2 * dt2 * m * (m + 1.0) * g;
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(sim.particles().velocity[0][c], v_expected[c], 1e-12 * v_expected.norm());
    EXPECT_NEAR(sim.particles().position[0][c], x_expected[c], 1e-12);
  }
  EXPECT_THROW(sim.set_time_step(0.0), std::invalid_argument);
}

TEST(FreeFall, LocalDampingReducesGravityByOneMinusLambda) {
  const double dt = 1e-4, lambda = 0.2;
  const Vec3 g(0, 0, -9.81);
  MaterialTable materials({make_material(1e7, 0.25, 0.5)});
  ParticleStore p;
  p.add(Vec3::Zero(), 0.01, 2500.0, 0);
  Simulation sim(materials, p, {}, make_settings(dt, g, lambda));
  const std::uint64_t n = 1000;
  sim.run_steps(n);
  const double v_expected = static_cast<double>(n) * (1.0 - lambda) * g.z() * dt;
  EXPECT_NEAR(sim.particles().velocity[0].z(), v_expected, 1e-12 * std::abs(v_expected));
}

}  // namespace
}  // namespace micpdem::verification
