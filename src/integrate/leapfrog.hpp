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
// Branch-free (the sign of s is unpredictable, so branches mispredict about half the time); the
// bits equal the branching form's: 1 - lambda * (+-1 or 0) is exactly 1 -+ lambda or 1.
inline double cundall_damped(double a, double v, double dt, double lambda) {
  const double s = a * (v + 0.5 * dt * a);
  const double sign = static_cast<double>((s > 0.0) - (s < 0.0));
  return a * (1.0 - lambda * sign);
}

}  // namespace micpdem
