#pragma once
#include "core/types.hpp"
#include "particles/particle_store.hpp"

namespace micpdem {

// YADE NewtonIntegrator for spheres: v(t+dt/2) = v(t-dt/2) + dt a(t), x(t+dt) = x(t) + dt
// v(t+dt/2), the same for angular velocity with the scalar sphere inertia; Cundall local damping
// per global component (gravity included in the damped acceleration, YADE's dampGravity = true).
// Fixed particles are not accelerated but move with their velocity.
void integrate_leapfrog(ParticleStore& particles, double dt, const Vec3& gravity,
                        double local_damping);

// Cundall's non-viscous local damping on one component (YADE's "2nd order" form): the
// acceleration is reduced or amplified by lambda depending on whether it works with or against
// the mid-step velocity estimate v(t-dt/2) + dt/2 a. sign(0) = 0.
inline double cundall_damped(double a, double v, double dt, double lambda) {
  const double s = a * (v + 0.5 * dt * a);
  return s > 0.0 ? a * (1.0 - lambda) : (s < 0.0 ? a * (1.0 + lambda) : a);
}

}  // namespace micpdem
