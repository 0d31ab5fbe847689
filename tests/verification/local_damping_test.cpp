// (c) Cundall non-viscous local damping in a normal impact on a wall, no viscosity, no gravity.
//
// During loading the acceleration opposes the velocity and is amplified by (1 + lambda); during
// unloading it is reduced by (1 - lambda). With a linear spring the work-energy balance of each
// half gives  v0^2 = (1 + lambda) k x_max^2 / m  and  v1^2 = (1 - lambda) k x_max^2 / m, so
//   e = sqrt((1 - lambda) / (1 + lambda))      (YADE: 0.9045 / 0.8165 / 0.6547 for 0.1 / 0.2 /
//   0.4).
//
// Discretisation: dt = t_c / 1000 (t_c of the undamped contact). The switch between the two
// factors happens at the turning point where v ~ 0, so misclassifying one step changes the energy
// by ~ lambda m (a dt)^2, i.e. ~ lambda (omega dt)^2 ~ 1e-5 relative; the on/off switching error of
// the spring is ~ (omega dt)^2 ~ 1e-5. Tolerance: 1 % (the brief's), far above both.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "verification_support.hpp"

namespace micpdem::verification {
namespace {

class LocalDampingRestitution : public ::testing::TestWithParam<double> {};

TEST_P(LocalDampingRestitution, SphereOnWall) {
  const double lambda = GetParam();
  const double r = 0.01, v0 = 0.1, density = 2500.0, modulus = 1e7;
  MaterialTable materials({make_material(modulus, 0.25, 0.5, 1.0, density)});
  const double m = sphere_mass(r, density);
  const double dt = kPi * std::sqrt(m / (modulus * r)) / 1000.0;
  ParticleStore p;
  p.add(Vec3(0, 0, r + 20.5 * v0 * dt), r, density, 0, Vec3(0, 0, -v0));
  Simulation sim(materials, p, {plane_wall(Vec3::Zero(), Vec3::UnitZ())},
                 make_settings(dt, Vec3::Zero(), lambda));
  const ImpactRecord rec = run_through_impact(sim, 10000);
  ASSERT_TRUE(rec.separated);
  const double e = sim.particles().velocity[0].z() / v0;
  const double expected = std::sqrt((1.0 - lambda) / (1.0 + lambda));
  std::printf("  lambda = %.1f: e measured %.6f, closed form %.6f (%.4f %%)\n", lambda, e, expected,
              100.0 * (e / expected - 1.0));
  EXPECT_NEAR(e, expected, 0.01 * expected);
  // Damping acts on each component separately: nothing appears in x, y or in rotation.
  EXPECT_EQ(sim.particles().velocity[0].x(), 0.0);
  EXPECT_EQ(sim.particles().velocity[0].y(), 0.0);
  EXPECT_EQ(sim.particles().angular_velocity[0].norm(), 0.0);
}

INSTANTIATE_TEST_SUITE_P(Lambda, LocalDampingRestitution, ::testing::Values(0.1, 0.2, 0.4));

}  // namespace
}  // namespace micpdem::verification
