#pragma once
#include <cmath>

#include "core/types.hpp"
#include "materials/material.hpp"

namespace micpdem {

// Parameters of one contact, fixed when the contact is created (YADE's "phys"): stiffnesses from
// the two materials and radii, so every contact may carry its own values. Stored in two parts so
// that the hot loop of a scene without moments touches 32 bytes of parameters per contact.
struct NormalShearParameters {
  double normal_stiffness = 0;      // k_n, N/m
  double shear_stiffness = 0;       // k_s, N/m
  double normal_damping = 0;        // c_n, N s/m (0 = no viscous damping)
  double friction_coefficient = 0;  // tan(phi)
};
struct MomentParameters {
  double rolling_stiffness = 0;     // k_r, N m/rad (0 = no rolling moment)
  double twist_stiffness = 0;       // k_tw, N m/rad (0 = no twisting moment)
  double rolling_limit_length = 0;  // |M_r| <= this * |F_n|; +inf = elastic
  double twist_limit_length = 0;    // |M_tw| <= this * |F_n|; +inf = elastic
  bool any() const { return rolling_stiffness > 0.0 || twist_stiffness > 0.0; }
};
struct ContactParameters : NormalShearParameters, MomentParameters {};

// Per-contact state carried from step to step. Global-frame vectors; forces and moments act on
// body 2 (body 1 receives the opposite), as in YADE. 64 bytes: one cache line.
struct ContactHistory {
  Vec3 normal = Vec3::Zero();       // unit normal of the previous step (zero: fresh contact)
  Vec3 shear_force = Vec3::Zero();  // elastic-plastic tangential force
  double normal_force = 0;          // scalar F_n of the last evaluation (dashpot included)
  double penetration = 0;           // overlap u_n of the last evaluation, m
};
struct MomentHistory {
  Vec3 rolling_moment = Vec3::Zero();  // incremental bending moment
  Vec3 twist_moment = Vec3::Zero();    // incremental twisting moment (along the normal)
};

// Kinematics of one contact at time t (positions at t, velocities at t - dt/2), produced by a
// geometry adapter (sphere-sphere or sphere-wall) so that one law serves both.
struct ContactKinematics {
  Vec3 normal;             // unit, from body 1 to body 2
  double penetration;      // overlap u_n > 0
  Vec3 relative_velocity;  // velocity of body 2 relative to body 1 at the contact point
  double normal_velocity;  // (v2 - v1) . n, > 0 when separating (feeds the dashpot)
  Vec3 angular_velocity_1;
  Vec3 angular_velocity_2;
};

struct ContactForce {
  Vec3 force;   // on body 2: F_n * n + F_s
  Vec3 moment;  // on body 2 (rolling + twist); body 1 receives -moment
};

// Combines two materials and two radii into contact parameters with YADE 2023.02a
// Ip2_CohFrictMat_CohFrictMat_CohFrictPhys rules (harmonic means, min friction angle, min eta*R).
// `effective_mass` is m1*m2/(m1+m2), or the sphere mass against a wall (`against_wall`: the wall
// passes the sphere's radius twice, as YADE's Ig2_Wall_Sphere). For a Hertz-Mindlin pair the
// fields hold the model's constants instead (evaluate_hertz_mindlin_contact): normal_stiffness
// 4/3 E* sqrt(R*) (F_n = that u_n^1.5), shear_stiffness 8 G* sqrt(R*) (k_t = that u_n^0.5),
// normal_damping 2 sqrt(5/6) |beta| sqrt(2 E* sqrt(R*) m*) (c_n = that u_n^0.25), with
// R* = R1 R2 / (R1 + R2), or R against a wall; no rolling or twisting moment.
ContactParameters make_contact_parameters(const MaterialPair& pair, double radius_1,
                                          double radius_2, double effective_mass,
                                          bool against_wall = false);

// The frictional contact law: linear normal spring (+ viscous dashpot, repulsive only), incremental
// tangential spring rotated with the contact and capped by Coulomb, incremental elastic-perfectly
// plastic rolling and twisting moments (YADE Law2_ScGeom6D_CohFrictPhys_CohesionMoment with
// useIncrementalForm = true, for unbonded contacts). Pure apart from the history it updates.
// How the contact frame turned since the previous step, for the objective first-order rotation of
// stored vectors (YADE ScGeom::rotate): with the contact plane (n_old x n_new), then about the
// normal by dt/2 (n_old . (w1 + w2)). No renormalisation, as in the reference.
struct ContactRotation {
  bool fresh = true;
  Vec3 rotation_axis = Vec3::Zero();
  Vec3 twist_axis = Vec3::Zero();
  [[gnu::always_inline]] ContactRotation(const Vec3& previous_normal, const ContactKinematics& k,
                                         double dt)
      : fresh(previous_normal.isZero(0.0)) {
    if (fresh) return;
    rotation_axis = previous_normal.cross(k.normal);
    twist_axis = (0.5 * dt * previous_normal.dot(k.angular_velocity_1 + k.angular_velocity_2)) *
                 previous_normal;
  }
  [[gnu::always_inline]] void apply(Vec3& v) const {
    if (fresh) return;
    v -= v.cross(rotation_axis);
    v -= v.cross(twist_axis);
  }
};

// Scales v down to |v| <= limit (nothing for an infinite limit).
inline void cap_magnitude(Vec3& v, double limit) {
  if (!std::isfinite(limit)) return;
  const double squared = v.squaredNorm();
  if (squared > limit * limit) v *= limit / std::sqrt(squared);
}

// Plastic moment cap |M| <= limit_length * |F_n|; an infinite limit length means elastic (tested
// explicitly so that inf * 0 never decides it).
inline void cap_moment(Vec3& moment, double limit_length, double abs_normal_force) {
  if (std::isfinite(limit_length)) cap_magnitude(moment, limit_length * abs_normal_force);
}

// Incremental bending and twisting moments (on body 2): rotated with the contact, then
// M_r -= k_r w_bending dt and M_tw -= k_tw w_normal dt with the relative spin w2 - w1.
[[gnu::always_inline]] inline void increment_moments(double rolling_stiffness,
                                                    double twist_stiffness,
                                                    const ContactKinematics& k,
                                                    const ContactRotation& rotation, double dt,
                                                    Vec3& rolling_moment, Vec3& twist_moment) {
  const Vec3 relative_spin = k.angular_velocity_2 - k.angular_velocity_1;
  const Vec3 spin_normal = k.normal.dot(relative_spin) * k.normal;
  rotation.apply(rolling_moment);
  rotation.apply(twist_moment);
  rolling_moment -= (rolling_stiffness * dt) * (relative_spin - spin_normal);
  twist_moment -= (twist_stiffness * dt) * spin_normal;
}

// `mp` and `mh` may be null: no rolling or twisting moment.
[[gnu::always_inline]] inline ContactForce evaluate_contact(const NormalShearParameters& p,
                                                            const MomentParameters* mp,
                                                            const ContactKinematics& k,
                                                            ContactHistory& h, MomentHistory* mh,
                                                            double dt) {
  const Vec3& n = k.normal;
  double fn = p.normal_stiffness * k.penetration - p.normal_damping * k.normal_velocity;
  if (fn < 0.0) fn = 0.0;  // an unbonded contact never pulls

  const ContactRotation rotation(h.normal, k, dt);
  Vec3 fs = h.shear_force;
  rotation.apply(fs);
  const Vec3 tangential_velocity = k.relative_velocity - n.dot(k.relative_velocity) * n;
  fs -= (p.shear_stiffness * dt) * tangential_velocity;
  // The Coulomb cap uses the total normal force, dashpot included (as LAMMPS/LIGGGHTS do; YADE's
  // frictional law has no dashpot).
  cap_magnitude(fs, p.friction_coefficient * fn);
  h.shear_force = fs;
  h.normal = n;
  h.normal_force = fn;
  h.penetration = k.penetration;

  ContactForce out{fn * n + fs, Vec3::Zero()};
  if (mp != nullptr && mp->any()) {
    Vec3 mb = mh->rolling_moment, mt = mh->twist_moment;
    increment_moments(mp->rolling_stiffness, mp->twist_stiffness, k, rotation, dt, mb, mt);
    // Plastic limits on |F_n| (YADE 2023.02a uses the absolute normal force; here F_n >= 0).
    cap_moment(mb, mp->rolling_limit_length, fn);
    cap_moment(mt, mp->twist_limit_length, fn);
    mh->rolling_moment = mb;
    mh->twist_moment = mt;
    out.moment = mb + mt;
  }
  return out;
}

// Hertz-Mindlin (no-slip Mindlin stiffness, incremental, as LIGGGHTS' hertz / tangential
// history): F_n = K_n u^1.5 - c_n u^0.25 v_n >= 0 and k_t = K_t u^0.5 with the constants of
// make_contact_parameters; the shear force is rotated with the contact and capped by Coulomb.
[[gnu::always_inline]] inline ContactForce evaluate_hertz_mindlin_contact(
    const NormalShearParameters& p, const ContactKinematics& k, ContactHistory& h, double dt) {
  const Vec3& n = k.normal;
  const double root = std::sqrt(k.penetration);
  double fn = p.normal_stiffness * k.penetration * root -
              p.normal_damping * std::sqrt(root) * k.normal_velocity;
  if (fn < 0.0) fn = 0.0;
  const ContactRotation rotation(h.normal, k, dt);
  Vec3 fs = h.shear_force;
  rotation.apply(fs);
  const Vec3 tangential_velocity = k.relative_velocity - n.dot(k.relative_velocity) * n;
  fs -= (p.shear_stiffness * root * dt) * tangential_velocity;
  cap_magnitude(fs, p.friction_coefficient * fn);
  h.shear_force = fs;
  h.normal = n;
  h.normal_force = fn;
  h.penetration = k.penetration;
  return {fn * n + fs, Vec3::Zero()};
}

}  // namespace micpdem
