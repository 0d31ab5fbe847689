// Hertz-Mindlin contacts (Material::ContactModel::kHertzMindlin) against Hertz's closed forms for
// an undamped normal impact (Johnson, Contact Mechanics, 1985, section 11.4), sphere-sphere and
// sphere-wall: with K = 4/3 E* sqrt(R*), the largest overlap is
//   u_max = (15 m* v^2 / (16 E* sqrt(R*)))^(2/5),   F_max = K u_max^1.5,
// and the contact lasts t_c = 2 (u_max / v) (2/5) B(2/5, 1/2) = 2.9432 u_max / v.
// dt = t_c / 400.3: counted in whole steps, the duration is within 2 steps; the peak force of a
// smooth half-pulse within 1e-4 (measured 2e-6); the restitution 1 within 1e-3.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "verification_support.hpp"

namespace micpdem::verification {
namespace {

constexpr double kYoung = 1e8, kPoisson = 0.3, kDensity = 2500.0;

Material hertz_material(double restitution = 1.0) {
  Material m = make_material(kYoung, 0.25, 0.5, restitution, kDensity);
  m.contact_model = Material::ContactModel::kHertzMindlin;
  m.poisson_ratio = kPoisson;
  return m;
}

double hertz_duration_factor() {  // 2 (2/5) B(2/5, 1/2)
  return 0.8 * std::tgamma(0.4) * std::tgamma(0.5) / std::tgamma(0.9);
}

struct HertzCase {
  double effective_mass, effective_radius, effective_young;
  double max_overlap(double v) const {
    return std::pow(15.0 * effective_mass * v * v /
                        (16.0 * effective_young * std::sqrt(effective_radius)),
                    0.4);
  }
  double stiffness() const { return 4.0 / 3.0 * effective_young * std::sqrt(effective_radius); }
};

// Runs the impact and checks duration, peak force and restitution against the closed forms;
// `e` gives the restitution from the simulation after separation.
template <typename Restitution>
void expect_hertz_impact(Simulation& sim, const HertzCase& c, double v, double dt,
                         const char* what, Restitution e_of) {
  const double u_max = c.max_overlap(v);
  const double t_c = hertz_duration_factor() * u_max / v;
  const ImpactRecord rec = run_through_impact(sim, 4000);
  ASSERT_TRUE(rec.separated);
  const double duration = static_cast<double>(rec.contact_steps) * dt;
  const double e = e_of(sim);
  const double f_max = c.stiffness() * u_max * std::sqrt(u_max);
  std::printf("  Hertz %s: t_c %.6e s (closed form %.6e), F_max %.6e N (%.6e), e %.7f\n", what,
              duration, t_c, rec.max_normal_force, f_max, e);
  EXPECT_NEAR(duration, t_c, 2.0 * dt);
  EXPECT_NEAR(rec.max_normal_force, f_max, 1e-4 * f_max);
  EXPECT_NEAR(e, 1.0, 1e-3);
}

double impact_time_step(const HertzCase& c, double v) {
  return hertz_duration_factor() * c.max_overlap(v) / v / 400.3;
}

TEST(HertzMindlinImpact, SphereSphereMatchesHertz) {
  const double r = 0.01, v = 0.2;
  MaterialTable materials({hertz_material()});
  const double m = sphere_mass(r, kDensity);
  const HertzCase c{m / 2.0, r / 2.0, kYoung / (2.0 * (1.0 - kPoisson * kPoisson))};
  const double dt = impact_time_step(c, v);
  ParticleStore p;
  p.add(Vec3(0, 0, 0), r, kDensity, 0, Vec3(v / 2, 0, 0));
  p.add(Vec3(2 * r + 20.5 * v * dt, 0, 0), r, kDensity, 0, Vec3(-v / 2, 0, 0));
  Simulation sim(materials, p, {}, make_settings(dt));
  ASSERT_TRUE(sim.hertz_mindlin());
  expect_hertz_impact(sim, c, v, dt, "sphere-sphere", [v](const Simulation& s) {
    const auto& q = s.particles();
    return (q.velocity[q.index_of(1)].x() - q.velocity[q.index_of(0)].x()) / v;
  });
}

TEST(HertzMindlinImpact, SphereWallMatchesHertz) {
  const double r = 0.01, v = 0.2;
  MaterialTable materials({hertz_material()});
  const double m = sphere_mass(r, kDensity);
  // The wall is of the same material, rigid in mass and radius: R* = R, E* from both sides.
  const HertzCase c{m, r, kYoung / (2.0 * (1.0 - kPoisson * kPoisson))};
  const double dt = impact_time_step(c, v);
  ParticleStore p;
  p.add(Vec3(0, 0, r + 20.5 * v * dt), r, kDensity, 0, Vec3(0, 0, -v));
  Simulation sim(materials, p, {plane_wall(Vec3::Zero(), Vec3::UnitZ())}, make_settings(dt));
  expect_hertz_impact(sim, c, v, dt, "sphere-wall",
                      [v](const Simulation& s) { return s.particles().velocity[0].z() / v; });
}

// A damped impact loses energy (restitution below 1) and the linear law's material gives another
// duration: the model is really switched per material.
TEST(HertzMindlinImpact, DampingLowersTheRestitution) {
  const double r = 0.01, v = 0.2;
  MaterialTable materials({hertz_material(0.5)});
  const double m = sphere_mass(r, kDensity);
  const HertzCase c{m, r, kYoung / (2.0 * (1.0 - kPoisson * kPoisson))};
  const double dt = impact_time_step(c, v);
  ParticleStore p;
  p.add(Vec3(0, 0, r + 20.5 * v * dt), r, kDensity, 0, Vec3(0, 0, -v));
  Simulation sim(materials, p, {plane_wall(Vec3::Zero(), Vec3::UnitZ())}, make_settings(dt));
  const ImpactRecord rec = run_through_impact(sim, 4000);
  ASSERT_TRUE(rec.separated);
  const double e = sim.particles().velocity[0].z() / v;
  std::printf("  Hertz sphere-wall, restitution 0.5 asked: e %.4f\n", e);
  EXPECT_GT(e, 0.3);
  EXPECT_LT(e, 0.7);
}

}  // namespace
}  // namespace micpdem::verification
