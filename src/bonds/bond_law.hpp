#pragma once
#include <cmath>
#include <cstdint>
#include <limits>

#include "contact/contact_law.hpp"
#include "core/types.hpp"

namespace micpdem {

// Parameters of one cemented bond, fixed at bonding (every bond may carry its own cementation
// level).
struct BondParameters {
  double normal_stiffness = 0;   // k_n, N/m
  double shear_stiffness = 0;    // k_s, N/m
  double rolling_stiffness = 0;  // k_r, N m/rad
  double twist_stiffness = 0;    // k_tw, N m/rad
  double normal_adhesion = 0;    // a_n = C_n min(R1,R2)^2: tensile strength, N
  double shear_adhesion = 0;     // a_s = C_s min(R1,R2)^2: cohesive part of the shear strength, N
  double friction_coefficient =
      0;  // tan(phi): frictional part of the shear strength, and after breaking
  double rolling_limit_length =
      std::numeric_limits<double>::infinity();  // eta R: |M_r| <= this |F_n|
  double twist_limit_length = std::numeric_limits<double>::infinity();
  // Moment breakage (later YADE): the bond breaks when |M_r| > rolling_adhesion + eta R F_n (or the
  // twist analogue). Off when moment_breakage is false (YADE 2023.02a: moments never break).
  bool moment_breakage = false;
  double rolling_adhesion = 0;  // N m
  double twist_adhesion = 0;    // N m
  double level = 0;             // cementation level of the bond, % of the pore space
};

// Per-bond state carried from step to step (YADE CohFrictPhys + ScGeom6D history).
struct BondState {
  Vec3 normal = Vec3::Zero();  // previous step's unit normal (zero: freshly bonded)
  Vec3 shear_force = Vec3::Zero();
  Vec3 rolling_moment = Vec3::Zero();
  Vec3 twist_moment = Vec3::Zero();
  double normal_force = 0;           // signed, compression positive (tension is negative)
  double reference_penetration = 0;  // u_n at which the bond carries no normal force (YADE "unp")
};

enum class BondBreak : std::uint8_t { kNone = 0, kTension, kShear, kMoment };

struct BondForce {
  ContactForce force;  // on body 2
  BondBreak broken = BondBreak::kNone;
  double trial_shear_force = 0;   // |F_s| before any cap, N (recorded at a break)
  double trial_normal_force = 0;  // signed F_n before a shear break zeroes a tension, N
};

// YADE 2023.02a Law2_ScGeom6D_CohFrictPhys_CohesionMoment for a fragile bond, incremental moment
// form: tension is checked first, on F_n alone; then the shear force against the Coulomb line with
// cohesion a_s + F_n tan(phi) (signed F_n); a bond that exceeds either breaks for good. A shear
// break projects the shear force onto the frictional limit in the same step, and a negative normal
// force is then not applied (reference section 2.3, steps 3-7). Moments act on intact bonds, with
// the plastic limit eta R |F_n|, unless moment breakage is on.
inline BondForce evaluate_bond(const BondParameters& p, const ContactKinematics& k, BondState& s,
                               double dt) {
  BondForce out;
  const Vec3& n = k.normal;
  double fn = p.normal_stiffness * (k.penetration - s.reference_penetration);
  out.trial_normal_force = fn;
  if (-fn > p.normal_adhesion) {
    // Tensile failure: YADE deletes the interaction in this step; nothing is applied.
    out.broken = BondBreak::kTension;
    out.force = {Vec3::Zero(), Vec3::Zero()};
    s.normal_force = fn;
    return out;
  }
  Vec3 fs = s.shear_force;
  const bool fresh = s.normal.isZero(0.0);
  Vec3 rotation_axis = Vec3::Zero(), twist_axis = Vec3::Zero();
  if (!fresh) {
    rotation_axis = s.normal.cross(n);
    twist_axis = (0.5 * dt * s.normal.dot(k.angular_velocity_1 + k.angular_velocity_2)) * s.normal;
    fs -= fs.cross(rotation_axis);
    fs -= fs.cross(twist_axis);
  }
  const Vec3 tangential_velocity = k.relative_velocity - n.dot(k.relative_velocity) * n;
  fs -= (p.shear_stiffness * dt) * tangential_velocity;
  double fs_max = std::max(0.0, p.shear_adhesion + fn * p.friction_coefficient);
  const double fs_norm = fs.norm();
  out.trial_shear_force = fs_norm;
  if (fs_norm > fs_max) {
    out.broken = BondBreak::kShear;
    fs_max = std::max(0.0, fn * p.friction_coefficient);  // purely frictional from now on
    fs *= fs_max / fs_norm;
    if (fn < 0.0) fn = 0.0;  // YADE 2023.02a: no tension is applied while sliding
  }
  s.shear_force = fs;
  s.normal = n;
  s.normal_force = fn;
  out.force = {fn * n + fs, Vec3::Zero()};
  if (out.broken != BondBreak::kNone) return out;  // moments act on intact bonds only

  if (p.rolling_stiffness > 0.0 || p.twist_stiffness > 0.0) {
    const Vec3 relative_spin = k.angular_velocity_2 - k.angular_velocity_1;
    const Vec3 spin_normal = n.dot(relative_spin) * n;
    const Vec3 spin_bending = relative_spin - spin_normal;
    Vec3 mb = s.rolling_moment, mt = s.twist_moment;
    if (!fresh) {
      mb -= mb.cross(rotation_axis);
      mb -= mb.cross(twist_axis);
      mt -= mt.cross(rotation_axis);
      mt -= mt.cross(twist_axis);
    }
    mb -= (p.rolling_stiffness * dt) * spin_bending;
    mt -= (p.twist_stiffness * dt) * spin_normal;
    if (p.moment_breakage) {
      const double roll_strength =
          p.rolling_adhesion +
          (std::isfinite(p.rolling_limit_length) ? p.rolling_limit_length * fn : 0.0);
      const double twist_strength =
          p.twist_adhesion +
          (std::isfinite(p.twist_limit_length) ? p.twist_limit_length * fn : 0.0);
      if ((p.rolling_stiffness > 0.0 && mb.norm() > std::max(0.0, roll_strength)) ||
          (p.twist_stiffness > 0.0 && mt.norm() > std::max(0.0, twist_strength))) {
        out.broken = BondBreak::kMoment;
        // The contact continues as a frictional one: shear onto the frictional limit.
        const double limit = std::max(0.0, fn * p.friction_coefficient);
        const double norm = s.shear_force.norm();
        if (norm > limit) s.shear_force *= limit / norm;
        if (fn < 0.0) fn = 0.0;
        s.normal_force = fn;
        out.force = {fn * n + s.shear_force, Vec3::Zero()};
        return out;
      }
    } else {
      const double abs_fn = std::abs(fn);  // YADE 2023.02a caps moments with |F_n|
      if (std::isfinite(p.rolling_limit_length)) {
        const double m_max = p.rolling_limit_length * abs_fn;
        const double m2 = mb.squaredNorm();
        if (m2 > m_max * m_max) mb *= m_max / std::sqrt(m2);
      }
      if (std::isfinite(p.twist_limit_length)) {
        const double m_max = p.twist_limit_length * abs_fn;
        const double m2 = mt.squaredNorm();
        if (m2 > m_max * m_max) mt *= m_max / std::sqrt(m2);
      }
    }
    s.rolling_moment = mb;
    s.twist_moment = mt;
    out.force.moment = mb + mt;
  }
  return out;
}

}  // namespace micpdem
