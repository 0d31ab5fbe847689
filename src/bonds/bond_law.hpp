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
  // YADE's fragile flag. A non-fragile (ductile) bond does not break at its strengths: it slides
  // at a_s + F_n tan(phi), yields in tension at a_n (its reference moves), and caps its moments
  // at their strengths; it breaks only once its plastic separation exceeds
  // max_plastic_separation (YADE unpMax; +inf: never).
  bool fragile = true;
  double max_plastic_separation = std::numeric_limits<double>::infinity();  // m
};

// Per-bond state carried from step to step (YADE CohFrictPhys + ScGeom6D history).
struct BondState {
  Vec3 normal = Vec3::Zero();  // previous step's unit normal (zero: freshly bonded)
  Vec3 shear_force = Vec3::Zero();
  Vec3 rolling_moment = Vec3::Zero();
  Vec3 twist_moment = Vec3::Zero();
  double normal_force = 0;           // signed, compression positive (tension is negative)
  double reference_penetration = 0;  // u_n at which the bond carries no normal force (YADE "unp")
  double plastic_separation = 0;     // non-fragile: how far plastic tension moved the reference, m
};

enum class BondBreak : std::uint8_t { kNone = 0, kTension, kShear, kMoment };

struct BondForce {
  ContactForce force;  // on body 2
  BondBreak broken = BondBreak::kNone;
  double trial_shear_force = 0;   // |F_s| before any cap, N (recorded at a break)
  double trial_normal_force = 0;  // signed F_n before a shear break zeroes a tension, N
  // |M_b| and |M_tw| of this step (the previous step's where the break came before the moments),
  // N m: set when the bond breaks only (0 otherwise; the square roots cost every step).
  double trial_bending_moment = 0;
  double trial_twist_moment = 0;
};

// At a break before this step's moments: the moments of the previous step, for the crack record.
[[gnu::always_inline]] inline void record_previous_moments(const BondState& s, BondForce& out) {
  out.trial_bending_moment = s.rolling_moment.norm();
  out.trial_twist_moment = s.twist_moment.norm();
}

// The shear force of this step before any cap: last step's, rotated with the contact, then
// incremented by -k_s v_t dt.
inline Vec3 trial_shear_force(const BondParameters& p, const ContactKinematics& k,
                              const BondState& s, const ContactRotation& rotation, double dt) {
  Vec3 fs = s.shear_force;
  rotation.apply(fs);
  const Vec3 tangential_velocity =
      k.relative_velocity - k.normal.dot(k.relative_velocity) * k.normal;
  fs -= (p.shear_stiffness * dt) * tangential_velocity;
  return fs;
}

// With moment breakage: the bending and twisting strengths, cohesion + eta R F_n (signed F_n).
inline double rolling_strength(const BondParameters& p, double fn) {
  return p.rolling_adhesion +
         (std::isfinite(p.rolling_limit_length) ? p.rolling_limit_length * fn : 0.0);
}
inline double twist_strength(const BondParameters& p, double fn) {
  return p.twist_adhesion + (std::isfinite(p.twist_limit_length) ? p.twist_limit_length * fn : 0.0);
}

// Without moment breakage (YADE 2023.02a): moments capped at eta R |F_n|.
inline void cap_moments_by_normal_force(const BondParameters& p, double fn, Vec3& mb, Vec3& mt) {
  cap_moment(mb, p.rolling_limit_length, std::abs(fn));
  cap_moment(mt, p.twist_limit_length, std::abs(fn));
}

// A non-fragile bond (YADE fragile = false, reference section 2.3): in tension beyond a_n the
// normal force stays at -a_n and the reference follows (plastic separation, YADE's unp), and the
// bond breaks once that separation exceeds max_plastic_separation; in shear it slides at
// a_s + F_n tan(phi) with its cohesion kept (a negative F_n is then not applied, as YADE); its
// moments are capped at their strengths (with moment breakage) or at eta R |F_n| (without).
inline BondForce evaluate_ductile_bond(const BondParameters& p, const ContactKinematics& k,
                                       BondState& s, double dt, double fn, BondForce out) {
  const Vec3& n = k.normal;
  if (-fn > p.normal_adhesion) {
    const double moved = -(p.normal_adhesion + fn) / p.normal_stiffness;  // > 0
    s.reference_penetration -= moved;
    s.plastic_separation += moved;
    fn = -p.normal_adhesion;
    if (s.plastic_separation > p.max_plastic_separation) {
      out.broken = BondBreak::kTension;
      record_previous_moments(s, out);
      out.force = {Vec3::Zero(), Vec3::Zero()};
      s.normal_force = fn;
      return out;
    }
  }
  const ContactRotation rotation(s.normal, k, dt);
  Vec3 fs = trial_shear_force(p, k, s, rotation, dt);
  const double fs_max = std::max(0.0, p.shear_adhesion + fn * p.friction_coefficient);
  const double fs_norm = fs.norm();
  out.trial_shear_force = fs_norm;
  if (fs_norm > fs_max) {
    fs *= fs_max / fs_norm;
    if (fn < 0.0) fn = 0.0;  // YADE 2023.02a: no tension is applied while sliding
  }
  s.shear_force = fs;
  s.normal = n;
  s.normal_force = fn;
  out.force = {fn * n + fs, Vec3::Zero()};
  if (p.rolling_stiffness > 0.0 || p.twist_stiffness > 0.0) {
    Vec3 mb = s.rolling_moment, mt = s.twist_moment;
    increment_moments(p.rolling_stiffness, p.twist_stiffness, k, rotation, dt, mb, mt);
    if (p.moment_breakage) {
      cap_magnitude(mb, std::max(0.0, rolling_strength(p, fn)));
      cap_magnitude(mt, std::max(0.0, twist_strength(p, fn)));
    } else {
      cap_moments_by_normal_force(p, fn, mb, mt);
    }
    s.rolling_moment = mb;
    s.twist_moment = mt;
    out.force.moment = mb + mt;
  }
  return out;
}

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
  if (!p.fragile) return evaluate_ductile_bond(p, k, s, dt, fn, out);
  if (-fn > p.normal_adhesion) {
    // Tensile failure: YADE deletes the interaction in this step; nothing is applied.
    out.broken = BondBreak::kTension;
    record_previous_moments(s, out);
    out.force = {Vec3::Zero(), Vec3::Zero()};
    s.normal_force = fn;
    return out;
  }
  const ContactRotation rotation(s.normal, k, dt);
  Vec3 fs = trial_shear_force(p, k, s, rotation, dt);
  double fs_max = std::max(0.0, p.shear_adhesion + fn * p.friction_coefficient);
  const double fs_norm = fs.norm();
  out.trial_shear_force = fs_norm;
  if (fs_norm > fs_max) {
    out.broken = BondBreak::kShear;
    record_previous_moments(s, out);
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
    Vec3 mb = s.rolling_moment, mt = s.twist_moment;
    increment_moments(p.rolling_stiffness, p.twist_stiffness, k, rotation, dt, mb, mt);
    if (p.moment_breakage) {
      const double mb_norm = mb.norm(), mt_norm = mt.norm();
      if ((p.rolling_stiffness > 0.0 && mb_norm > std::max(0.0, rolling_strength(p, fn))) ||
          (p.twist_stiffness > 0.0 && mt_norm > std::max(0.0, twist_strength(p, fn)))) {
        out.broken = BondBreak::kMoment;
        out.trial_bending_moment = mb_norm;
        out.trial_twist_moment = mt_norm;
        // The contact continues as a frictional one: shear onto the frictional limit.
        cap_magnitude(s.shear_force, std::max(0.0, fn * p.friction_coefficient));
        if (fn < 0.0) fn = 0.0;
        s.normal_force = fn;
        out.force = {fn * n + s.shear_force, Vec3::Zero()};
        return out;
      }
    } else {
      cap_moments_by_normal_force(p, fn, mb, mt);
    }
    s.rolling_moment = mb;
    s.twist_moment = mt;
    out.force.moment = mb + mt;
  }
  return out;
}

// A bond broken in shear or bending whose normal reference u_ref is not zero goes on as the
// frictional contact of the same interaction, as YADE keeps its CohFrictPhys and `unp` (reference
// section 2.3, "after a bond breaks"): F_n = k_n (u_n - u_ref) >= 0, |F_s| <= F_n tan(phi) with
// the bond's stiffnesses and friction (`p`, no dashpot), and the moments of the pair's unbonded law
// (`moments`, may be null). Returns false, applying nothing, once u_n < u_ref: YADE then erases
// the interaction and a later contact starts afresh.
inline bool evaluate_sliding_bond(const NormalShearParameters& p, const MomentParameters* moments,
                                  const ContactKinematics& k, BondState& s, double dt,
                                  ContactForce& out) {
  if (k.penetration < s.reference_penetration) return false;
  ContactKinematics shifted = k;
  shifted.penetration = k.penetration - s.reference_penetration;
  ContactHistory h{s.normal, s.shear_force, s.normal_force, shifted.penetration};
  MomentHistory mh{s.rolling_moment, s.twist_moment};
  const bool with_moments = moments != nullptr && moments->any();
  out = evaluate_contact(p, with_moments ? moments : nullptr, shifted, h,
                         with_moments ? &mh : nullptr, dt);
  s.normal = h.normal;
  s.shear_force = h.shear_force;
  s.normal_force = h.normal_force;
  s.rolling_moment = mh.rolling_moment;
  s.twist_moment = mh.twist_moment;
  return true;
}

}  // namespace micpdem
