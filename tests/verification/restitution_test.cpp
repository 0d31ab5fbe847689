// (b) Viscous normal damping set from normal_restitution (Chung & Ooi 2011, test 2).
//
// The normal force k x + c x' is clipped at zero (repulsive only), so the contact releases the
// bodies when k x + c x' = 0, before the overlap closes. The restitution of that model is
//   e(zeta) = exp(-zeta (pi - 2 asin zeta) / sqrt(1 - zeta^2))   (continued for zeta >= 1)
// (YADE ViscElMat's definition of en as well). The engine inverts it numerically to find the
// damping ratio for the requested restitution; the closed form here is written independently.
//
// What is asserted: the measured restitution is the requested one, and the overlap duration is
// t* + 2 zeta / omega. Discretisation: dt = t_c / 4000. The dashpot force jumps to c v0 at first
// touch, so the first step carries an impulse error of up to c v0 dt / 2, i.e. a relative error in
// e of about zeta omega dt / (1 + e) < 1e-3 (e = 0.1, zeta ~ 1.3; < 2e-4 for 0.5). The peak
// overlap is ~2e-3 R, and the engine feeds the dashpot the plain (v2 - v1).n.
// Tolerance on e: 0.3 %. The duration is counted in whole steps: tolerance 2 steps (0.05 %).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "verification_support.hpp"

namespace micpdem::verification {
namespace {

constexpr double kModulus = 1e7;
constexpr double kDensity = 2500.0;

struct Measured {
  double restitution;
  double overlap_duration;
  double dt;
  ClippedDashpotImpact expected;
};

// Two equal free spheres (m_eff = m/2) or a sphere on a wall (m_eff = m).
Measured measure(double requested, bool against_wall) {
  const double r = 0.01, u = 0.1;  // approach speed: peak overlap ~ 2e-3 R
  MaterialTable materials({make_material(kModulus, 0.25, 0.5, requested, kDensity)});
  const double m = sphere_mass(r, kDensity);
  const double m_eff = against_wall ? m : 0.5 * m;
  const double kn = kModulus * r;
  const double omega = std::sqrt(kn / m_eff);
  const double dt = (kPi / omega) / 4000.0;
  const double zeta = damping_ratio_from_restitution(requested);
  EXPECT_NEAR(clipped_dashpot_impact(zeta, omega).restitution, requested, 1e-12 * requested);

  ParticleStore p;
  std::vector<Wall> walls;
  if (against_wall) {
    p.add(Vec3(0, 0, r + 20.5 * u * dt), r, kDensity, 0, Vec3(0, 0, -u));
    walls.push_back(plane_wall(Vec3::Zero(), Vec3::UnitZ()));
  } else {
    p.add(Vec3(0, 0, 0), r, kDensity, 0, Vec3(0.5 * u, 0, 0));
    p.add(Vec3(2 * r + 20.5 * u * dt, 0, 0), r, kDensity, 0, Vec3(-0.5 * u, 0, 0));
  }
  Simulation sim(materials, p, walls, make_settings(dt));
  const ImpactRecord rec = run_through_impact(sim, 40000);
  EXPECT_TRUE(rec.separated);
  EXPECT_EQ(rec.last_step - rec.first_step + 1, rec.contact_steps);
  const auto& q = sim.particles();
  const double e = against_wall
                       ? q.velocity[0].z() / u
                       : (q.velocity[q.index_of(1)].x() - q.velocity[q.index_of(0)].x()) / u;
  return {e, static_cast<double>(rec.contact_steps) * dt, dt, clipped_dashpot_impact(zeta, omega)};
}

class ViscousRestitution : public ::testing::TestWithParam<std::tuple<double, bool>> {};

TEST_P(ViscousRestitution, ReproducesRequestedRestitution) {
  const auto [requested, wall] = GetParam();
  const Measured m = measure(requested, wall);
  std::printf(
      "  %s e_req=%.2f: e measured %.6f, clipped closed form %.6f (%.4f %%), requested "
      "deviation %+.3f %%; overlap %.6e s vs %.6e s\n",
      wall ? "sphere-wall  " : "sphere-sphere", requested, m.restitution, m.expected.restitution,
      100.0 * (m.restitution / m.expected.restitution - 1.0),
      100.0 * (m.restitution / requested - 1.0), m.overlap_duration, m.expected.overlap_duration);
  EXPECT_NEAR(m.restitution, requested, 3e-3 * requested);
  EXPECT_NEAR(m.overlap_duration, m.expected.overlap_duration, 2.0 * m.dt);
}

INSTANTIATE_TEST_SUITE_P(RestitutionAndBody, ViscousRestitution,
                         ::testing::Combine(::testing::Values(0.1, 0.5, 0.8), ::testing::Bool()));

}  // namespace
}  // namespace micpdem::verification
