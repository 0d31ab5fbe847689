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
