// (d) Oblique impact of a non-rotating sphere on a frictional wall (Chung & Ooi 2011, tests 4-5),
// undamped (e = 1), k_s / k_n = 2/7, mu = 0.3.
//
// Kinematics: wall z = 0, sphere moving with (v_t, 0, -v_n), contact point below the centre, slip
// velocity v_c = v_x - R w_y. Friction impulse J (x) gives m dv_x = J, I dw_y = -R J, so
// dv_c = J (1/m + R^2/I) = 7 J / (2 m).
//
// Sliding regime (v_t / v_n = 25 > 7 mu: the slip never stops): every step is on the Coulomb cap,
// so J_t = mu J_n exactly and, with J_n = 2 m v_n,
//   v_t' = v_t - mu (1 + e) v_n,   w' = (5/2) mu (1 + e) v_n / R * (1 - pi delta / (8 R)),
// where the last factor is the engine's torque lever arm R - u_n/2 integrated over the half-sine
// overlap (delta = v_n / omega the peak overlap; the correction is 2.5e-4 here).
//
// Sticking regime: if the tangential spring never slips, the slip u_t obeys
// u_t'' = -(7 k_s / (2 m)) u_t; with k_s / k_n = 2/7 its frequency equals the normal one, so both
// forces are proportional to sin(omega t) with the constant ratio
//   |F_s| / F_n = (k_s / k_n) v_t / v_n,
// i.e. no slip as long as v_t / v_n <= 3.5 mu. The contact lasts exactly half a tangential period,
// so the slip velocity reverses: v_c' = -v_t, which gives v_x' = (3/7) v_t, w_y' = (10/7) v_t / R.
// Independently of the regime, the wall force passes through the contact point, so the angular
// momentum about it, m R v_x + I w_y, is conserved up to the lever-arm term  int (u_n/2) F_t dt,
// bounded by (delta / 2) |J_t|.
//
// Discretisation: dt = t_c / 1000. The sphere is placed so that the first overlapping step has
// u_n = 0.999 v_n dt, i.e. the contact starts within 0.1 % of a step before that step: the
// incremental shear spring then starts in phase with the normal spring (otherwise its first
// increment v_t dt would exceed the continuous one). Remaining errors: (omega dt)^2 ~ 1e-5, and
// the lever arm R - u_n/2 in the torque (vs R in the slip kinematics) which detunes the tangential
// oscillator by ~ (5/7) delta / (4 R) ~ 1e-4. Tolerances: 1e-3 relative on the sliding results,
// 0.5 % on the sticking results.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "verification_support.hpp"

namespace micpdem::verification {
namespace {

constexpr double kRadius = 0.01, kDensity = 2500.0, kModulus = 1e7, kMu = 0.3;
constexpr double kRatio = 2.0 / 7.0;

struct ObliqueResult {
  Vec3 v, w;
  double max_ratio_loaded = 0;  // max |F_s| / (mu F_n) over steps with F_n > 5 % of the peak
  double min_ratio = 1e300;     // min |F_s| / (mu F_n) over all contact steps
  int steps_on_cap = 0;
  int contact_steps = 0;
  double min_slip_velocity = 1e300;  // over the contact
  double max_penetration = 0;
  double dt = 0, omega = 0, m = 0, inertia = 0;
};

ObliqueResult run_oblique(double v_t, double v_n) {
  MaterialTable materials({make_material(kModulus, kRatio, kMu, 1.0, kDensity)});
  ObliqueResult out;
  out.m = sphere_mass(kRadius, kDensity);
  out.inertia = 0.4 * out.m * kRadius * kRadius;
  out.omega = std::sqrt(kModulus * kRadius / out.m);
  out.dt = (kPi / out.omega) / 1000.0;
  ParticleStore p;
  p.add(Vec3(0, 0, kRadius + 4.001 * v_n * out.dt), kRadius, kDensity, 0, Vec3(v_t, 0, -v_n));
  Simulation sim(materials, p, {plane_wall(Vec3::Zero(), Vec3::UnitZ())}, make_settings(out.dt));

  std::vector<double> fn, fs;
  bool seen = false;
  int after = 0;
  for (int s = 0; s < 20000 && after < 10; ++s) {
    sim.step();
    const ContactSlots& c = sim.wall_contacts();
    bool touching = false;
    for (std::size_t k = 0; k < c.active.size(); ++k) {
      if (!c.active[k]) continue;
      touching = true;
      fn.push_back(c.history[k].normal_force);
      fs.push_back(c.history[k].shear_force.norm());
      const double pen = kRadius - sim.particles().position[0].z();  // after this step's move
      out.max_penetration = std::max(out.max_penetration, pen);
    }
    if (touching) {
      seen = true;
      const auto& q = sim.particles();
      out.min_slip_velocity =
          std::min(out.min_slip_velocity, q.velocity[0].x() - kRadius * q.angular_velocity[0].y());
    } else if (seen) {
      ++after;
    }
  }
  EXPECT_TRUE(seen && after >= 10) << "impact did not complete";
  out.contact_steps = static_cast<int>(fn.size());
  const double fn_peak = *std::max_element(fn.begin(), fn.end());
  for (std::size_t k = 0; k < fn.size(); ++k) {
    const double ratio = fs[k] / (kMu * fn[k]);
    out.min_ratio = std::min(out.min_ratio, ratio);
    if (fn[k] > 0.05 * fn_peak) out.max_ratio_loaded = std::max(out.max_ratio_loaded, ratio);
    if (ratio >= 1.0 - 1e-12) ++out.steps_on_cap;
  }
  out.v = sim.particles().velocity[0];
  out.w = sim.particles().angular_velocity[0];
  return out;
}

double angular_momentum_about_contact(const ObliqueResult& r, const Vec3& v, const Vec3& w) {
  return r.m * kRadius * v.x() + r.inertia * w.y();
}

TEST(ObliqueImpact, SlidingRegime) {
  const double v_n = 0.02, v_t = 0.5;  // v_t / v_n = 25 > 7 mu = 2.1
  const ObliqueResult r = run_oblique(v_t, v_n);
  const double e = r.v.z() / v_n;
  const double delta = v_n / r.omega;
  const double v_t_expected = v_t - kMu * 2.0 * v_n;
  const double w_expected = 2.5 * kMu * 2.0 * v_n / kRadius * (1.0 - kPi * delta / (8.0 * kRadius));
  std::printf(
      "  sliding: e %.7f, v_t' %.7f vs %.7f, w' %.6f vs %.6f rad/s (%.4f %%), on cap %d/%d "
      "steps, min slip velocity %.4f m/s\n",
      e, r.v.x(), v_t_expected, r.w.y(), w_expected, 100.0 * (r.w.y() / w_expected - 1.0),
      r.steps_on_cap, r.contact_steps, r.min_slip_velocity);
  EXPECT_NEAR(e, 1.0, 1e-3);
  // Coulomb cap at every step: tangential impulse = mu * normal impulse (exact identity).
  EXPECT_EQ(r.steps_on_cap, r.contact_steps);
  EXPECT_NEAR(r.m * (v_t - r.v.x()), kMu * r.m * (r.v.z() + v_n), 1e-9 * r.m * v_n);
  EXPECT_GT(r.min_slip_velocity, 0.0);
  EXPECT_NEAR(r.v.x(), v_t_expected, 1e-3 * (v_t - v_t_expected));
  EXPECT_NEAR(r.w.y(), w_expected, 1e-3 * w_expected);
  EXPECT_NEAR(r.w.x(), 0.0, 1e-12);
  EXPECT_NEAR(r.w.z(), 0.0, 1e-12);
  EXPECT_NEAR(r.v.y(), 0.0, 1e-15);
}

TEST(ObliqueImpact, StickingRegime) {
  const double v_n = 0.02;
  const double v_t = 0.5 * 3.5 * kMu * v_n;  // |F_s| / (mu F_n) = 0.5 throughout, if sticking
  const ObliqueResult r = run_oblique(v_t, v_n);
  const double e = r.v.z() / v_n;
  const double slip_after = r.v.x() - kRadius * r.w.y();
  std::printf(
      "  sticking: e %.7f, slip velocity %.6e -> %.6e (ratio %.5f), v_x' %.6e vs %.6e, "
      "w' %.6f vs %.6f, max |Fs|/(mu Fn) %.4f (loaded), steps on cap %d/%d\n",
      e, v_t, slip_after, slip_after / v_t, r.v.x(), 3.0 / 7.0 * v_t, r.w.y(),
      10.0 / 7.0 * v_t / kRadius, r.max_ratio_loaded, r.steps_on_cap, r.contact_steps);
  EXPECT_NEAR(e, 1.0, 1e-3);
  // No slip while the contact is loaded; the designed ratio is 0.5. It drifts as F_n -> 0 (here:
  // down to 5 % of the peak, omega t = pi - 0.05) because the tangential oscillator is detuned by
  // eps ~ 1e-4 (lever arm R - u_n/2): ratio ~ 0.5 (1 + pi eps / 0.05) ~ 0.5 (1 + 0.006); the first
  // step adds 0.1 % (u_n = 0.999 v_n dt). Tolerance 2 %. Only the very last step(s), where
  // F_n -> 0, may reach the cap.
  EXPECT_LT(r.max_ratio_loaded, 0.5 * 1.02);
  EXPECT_LT(r.max_ratio_loaded, 1.0);
  EXPECT_NEAR(slip_after, -v_t, 5e-3 * v_t);
  EXPECT_NEAR(r.v.x(), 3.0 / 7.0 * v_t, 5e-3 * (3.0 / 7.0 * v_t));
  EXPECT_NEAR(r.w.y(), 10.0 / 7.0 * v_t / kRadius, 5e-3 * (10.0 / 7.0 * v_t / kRadius));
  // Angular momentum about the contact point.
  const double l0 = angular_momentum_about_contact(r, Vec3(v_t, 0, -v_n), Vec3::Zero());
  const double l1 = angular_momentum_about_contact(r, r.v, r.w);
  const double j_t = r.m * std::abs(r.v.x() - v_t);
  const double bound = 0.5 * 1.01 * (v_n / r.omega) * j_t;
  std::printf("  sticking: angular momentum about the contact point %.9e -> %.9e (bound %.2e)\n",
              l0, l1, bound);
  EXPECT_NEAR(l1, l0, bound);
}

// The same conservation law in the sliding regime.
TEST(ObliqueImpact, AngularMomentumAboutContactPointSliding) {
  const double v_n = 0.02, v_t = 0.5;
  const ObliqueResult r = run_oblique(v_t, v_n);
  const double l0 = angular_momentum_about_contact(r, Vec3(v_t, 0, -v_n), Vec3::Zero());
  const double l1 = angular_momentum_about_contact(r, r.v, r.w);
  const double j_t = r.m * std::abs(r.v.x() - v_t);
  EXPECT_NEAR(l1, l0, 0.5 * 1.01 * (v_n / r.omega) * j_t);
}

// The pair path (body 1 / body 2 orientation, torques on both spheres) in the sliding regime: two
// equal free spheres, sphere 2 above sphere 1, relative velocity (-u_t, 0, -u_n). Normal impulse
// J_n = m_eff (1 + e) u_n = m u_n (e = 1, m_eff = m/2), tangential impulse mu J_n on each sphere,
// both spheres spin the same way about -y with w = mu J_n (R - <u_n/2>) / I
// = (5/2) mu u_n / R (1 - pi delta / (8 R)), delta = u_n sqrt(m_eff / k_n) the peak overlap.
// Unlike a plane, the line of centres turns while the spheres slide past each other (by
// ~ u_t t_c / (2R)), so the tangential motion feeds the normal one by ~ u_t^2 t_c / (2 R u_n)
// relative; the velocities are chosen so that this is 4e-4 (at u_n = 0.02, u_t = 0.5 it would be
// 0.45 and e would read 0.59: geometry, not an error of the law). Tolerance 1e-3.
TEST(ObliqueImpact, SlidingRegimeSphereSphere) {
  MaterialTable materials({make_material(kModulus, kRatio, kMu, 1.0, kDensity)});
  const double m = sphere_mass(kRadius, kDensity), inertia = 0.4 * m * kRadius * kRadius;
  const double omega = std::sqrt(kModulus * kRadius / (0.5 * m));
  const double dt = (kPi / omega) / 1000.0;
  const double u_n = 1e-4, u_t = 1e-3;  // slip stays > 0: it drops by 7 mu u_n = 2.1 u_n only
  ParticleStore p;
  p.add(Vec3(0, 0, 0), kRadius, kDensity, 0, Vec3(0.5 * u_t, 0, 0.5 * u_n));
  p.add(Vec3(0, 0, 2 * kRadius + 4.001 * u_n * dt), kRadius, kDensity, 0,
        Vec3(-0.5 * u_t, 0, -0.5 * u_n));
  Simulation sim(materials, p, {}, make_settings(dt));
  int contact_steps = 0, on_cap = 0;
  bool seen = false;
  int after = 0;
  for (int s = 0; s < 20000 && after < 10; ++s) {
    sim.step();
    const ContactSlots& c = sim.pair_contacts();
    bool touching = false;
    for (std::size_t k = 0; k < c.active.size(); ++k) {
      if (!c.active[k]) continue;
      touching = true;
      ++contact_steps;
      if (c.history[k].shear_force.norm() >= (1.0 - 1e-12) * kMu * c.history[k].normal_force)
        ++on_cap;
    }
    if (touching) {
      seen = true;
    } else if (seen) {
      ++after;
    }
  }
  ASSERT_TRUE(seen && after >= 10);
  const auto& q = sim.particles();
  const Vec3 v1 = q.velocity[q.index_of(0)], v2 = q.velocity[q.index_of(1)];
  const Vec3 w1 = q.angular_velocity[q.index_of(0)], w2 = q.angular_velocity[q.index_of(1)];
  const double e = (v2.z() - v1.z()) / u_n;
  const double j_n = m * (v2.z() + 0.5 * u_n);  // impulse on sphere 2 along +z
  const double delta = u_n / omega;
  const double w_expected = -2.5 * kMu * u_n / kRadius * (1.0 - kPi * delta / (8.0 * kRadius));
  std::printf(
      "  sphere-sphere sliding: e %.7f, v2x' %.7f vs %.7f, w1y %.6f, w2y %.6f vs %.6f, on "
      "cap %d/%d\n",
      e, v2.x(), -0.5 * u_t + kMu * u_n, w1.y(), w2.y(), w_expected, on_cap, contact_steps);
  EXPECT_NEAR(e, 1.0, 1e-3);
  EXPECT_EQ(on_cap, contact_steps);
  // Tangential impulse = mu * normal impulse (every step on the cap), up to the mixing of the x and
  // z components as the line of centres turns (angle ~ u_t t_c / (4R) ~ 1e-5, divided by mu).
  EXPECT_NEAR(m * (v2.x() + 0.5 * u_t), kMu * j_n, 1e-3 * kMu * j_n);
  EXPECT_NEAR(v2.x(), -0.5 * u_t + kMu * u_n, 1e-3 * kMu * u_n);
  EXPECT_NEAR(v1.x(), 0.5 * u_t - kMu * u_n, 1e-3 * kMu * u_n);
  EXPECT_NEAR(w1.y(), w_expected, 1e-3 * std::abs(w_expected));
  EXPECT_NEAR(w2.y(), w_expected, 1e-3 * std::abs(w_expected));
  // Momentum conserved.
  EXPECT_NEAR((v1 + v2).norm(), 0.0, 1e-12);
}

}  // namespace
}  // namespace micpdem::verification
