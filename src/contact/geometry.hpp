#pragma once
#include <cstddef>

#include "contact/contact_law.hpp"
#include "core/types.hpp"
#include "particles/particle_store.hpp"
#include "walls/wall.hpp"

namespace micpdem {

// The geometry adapters: positions and velocities of two bodies -> the ContactKinematics that
// every contact and bond law takes (docs/ARCHITECTURE.md, "The contact law").

// Spheres i and j (storage indices) at centre offset d = x_j - x_i of length `distance`: body 1
// is i, the normal points from i to j.
[[gnu::always_inline]] inline ContactKinematics sphere_sphere_kinematics(const ParticleStore& p,
                                                                        std::size_t i,
                                                                        std::size_t j,
                                                                        const Vec3& d,
                                                                        double distance) {
  const double r1 = p.radius[i], r2 = p.radius[j];
  const double sum = r1 + r2;
  ContactKinematics k;
  // d / l rather than d * (1/l): an axis-aligned pair then has an exactly axial normal, as in
  // YADE (a multiply by the reciprocal leaves ~1e-16 sideways components, i.e. spurious shear).
  k.normal = d.squaredNorm() > 0.0 ? Vec3(d / distance) : Vec3::UnitZ();
  k.penetration = sum - distance;
  // YADE's objective form (avoidGranularRatcheting): translational part scaled by (r1+r2)/l,
  // rotational part with the radii as lever arms.
  const double alpha = sum / distance;
  k.angular_velocity_1 = p.angular_velocity[i];
  k.angular_velocity_2 = p.angular_velocity[j];
  const Vec3 dv = p.velocity[j] - p.velocity[i];
  k.normal_velocity = dv.dot(k.normal);
  k.relative_velocity =
      alpha * dv - (r1 * k.angular_velocity_1 + r2 * k.angular_velocity_2).cross(k.normal);
  return k;
}

// Sphere i against a wall whose closest point lies `distance` from its centre along `normal`
// (wall to sphere). The wall is body 1 and does not spin; it moves at its velocity once its
// motion has started (at `time` or later).
[[gnu::always_inline]] inline ContactKinematics sphere_wall_kinematics(const ParticleStore& p,
                                                                      std::size_t i,
                                                                      const Wall& wall,
                                                                      const Vec3& normal,
                                                                      double distance,
                                                                      double time) {
  const double r = p.radius[i];
  ContactKinematics k;
  k.normal = normal;
  k.penetration = r - distance;
  k.angular_velocity_1 = Vec3::Zero();
  k.angular_velocity_2 = p.angular_velocity[i];
  const Vec3 dv = p.velocity[i] - (time >= wall.motion_start_time ? wall.velocity : Vec3::Zero());
  k.normal_velocity = dv.dot(normal);
  k.relative_velocity = dv - r * k.angular_velocity_2.cross(normal);
  return k;
}

}  // namespace micpdem
