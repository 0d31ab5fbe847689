// Shared helpers for the physics verification suite (Chung & Ooi 2011 style benchmarks).
#pragma once
#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

#include "bonds/bond_law.hpp"
#include "materials/material.hpp"
#include "particles/particle_store.hpp"
#include "sim/simulation.hpp"
#include "walls/wall.hpp"

namespace micpdem::verification {

inline constexpr double kPi = std::numbers::pi;

inline double sphere_mass(double radius, double density) {
  return density * 4.0 / 3.0 * kPi * radius * radius * radius;
}

// A CohFrictMat-like material; everything not given keeps the Material defaults (no rolling or
// twisting stiffness, elastic moment limits).
inline Material make_material(double contact_modulus, double stiffness_ratio,
                              double friction_coefficient, double normal_restitution = 1.0,
                              double density = 2500.0) {
  Material m;
  m.density = density;
  m.contact_modulus = contact_modulus;
  m.stiffness_ratio = stiffness_ratio;
  m.friction_angle = std::atan(friction_coefficient);
  m.normal_restitution = normal_restitution;
  return m;
}

// Bond parameters given directly (stiffnesses N/m, adhesions N), level 50 %.
inline BondParameters make_bond(double kn, double ks, double normal_adhesion, double shear_adhesion,
                                double friction, double level = 50) {
  BondParameters p;
  p.normal_stiffness = kn;
  p.shear_stiffness = ks;
  p.normal_adhesion = normal_adhesion;
  p.shear_adhesion = shear_adhesion;
  p.friction_coefficient = friction;
  p.level = level;
  return p;
}

inline Wall plane_wall(const Vec3& origin, const Vec3& normal, MaterialIndex material = 0) {
  Wall w;
  w.shape = WallShape::kPlane;
  w.origin = origin;
  w.normal = normal.normalized();
  w.material = material;
  return w;
}

inline SimulationSettings make_settings(double dt, const Vec3& gravity = Vec3::Zero(),
                                        double local_damping = 0.0) {
  SimulationSettings s;
  s.time_step = dt;
  s.gravity = gravity;
  s.local_damping = local_damping;
  return s;
}

// Result of stepping a scene through one isolated collision.
struct ImpactRecord {
  std::uint64_t contact_steps = 0;  // steps whose force evaluation found an overlap
  std::uint64_t first_step = 0;     // step_count() after the first step in contact
  std::uint64_t last_step = 0;      // step_count() after the last step in contact
  bool separated = false;
  double max_normal_force = 0;
};

// Steps until a contact has appeared and then been gone for `after` steps (or max_steps).
inline ImpactRecord run_through_impact(Simulation& sim, std::uint64_t max_steps,
                                       std::uint64_t after = 10) {
  ImpactRecord rec;
  std::uint64_t since_separation = 0;
  for (std::uint64_t s = 0; s < max_steps; ++s) {
    sim.step();
    const ContactStatistics cs = sim.contact_statistics();
    if (cs.contact_count > 0) {
      if (rec.contact_steps == 0) rec.first_step = sim.step_count();
      rec.last_step = sim.step_count();
      ++rec.contact_steps;
      rec.max_normal_force = std::max(rec.max_normal_force, cs.mean_contact_force);
      since_separation = 0;
    } else if (rec.contact_steps > 0) {
      if (++since_separation >= after) {
        rec.separated = true;
        break;
      }
    }
  }
  return rec;
}

// Closed form for a linear spring-dashpot normal impact whose force is clipped at zero
// (repulsive only), as the engine does. Free oscillator m x'' + c x' + k x = 0 with
// zeta = c / (2 sqrt(k m)), x(0) = 0, x'(0) = v0. The clipped contact loses the force when
// k x + c x' = 0, i.e. when x'' = 0; that happens at omega_d t* = pi - 2 asin(zeta) and there
// x'(t*) = -v0 exp(-zeta omega t*) exactly. After that the bodies fly apart at constant speed and
// the overlap closes after a further x(t*)/|x'(t*)| = 2 zeta / omega.
struct ClippedDashpotImpact {
  double restitution;       // |x'(t*)| / v0 = exp(-zeta (pi - 2 asin zeta) / sqrt(1 - zeta^2))
  double force_duration;    // t*
  double overlap_duration;  // t* + 2 zeta / omega
};

// Closed form of the clipped linear spring-dashpot impact (written independently of the engine's
// inverse, which solves the restitution relation numerically). theta/s continues analytically to
// 2 acosh(zeta)/sqrt(zeta^2 - 1) in the over-damped case.
inline ClippedDashpotImpact clipped_dashpot_impact(double zeta, double omega) {
  double theta_over_s;
  if (zeta < 1.0) {
    theta_over_s = (kPi - 2.0 * std::asin(zeta)) / std::sqrt(1.0 - zeta * zeta);
  } else if (zeta == 1.0) {
    theta_over_s = 2.0;
  } else {
    theta_over_s = 2.0 * std::acosh(zeta) / std::sqrt(zeta * zeta - 1.0);
  }
  ClippedDashpotImpact out;
  out.restitution = std::exp(-zeta * theta_over_s);
  out.force_duration = theta_over_s / omega;
  out.overlap_duration = out.force_duration + 2.0 * zeta / omega;
  return out;
}

}  // namespace micpdem::verification
