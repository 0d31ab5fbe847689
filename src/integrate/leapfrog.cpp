#include "integrate/leapfrog.hpp"

namespace micpdem {

void integrate_leapfrog(ParticleStore& p, double dt, const Vec3& g, double lambda) {
  const std::size_t n = p.size();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    if (p.clump[i] != kNoClump) continue;  // moved with its clump
    if (!p.fixed[i]) {
      Vec3 a = p.force[i] * p.inverse_mass[i] + g;
      Vec3 alpha = p.torque[i] * p.inverse_inertia[i];
      Vec3& v = p.velocity[i];
      Vec3& w = p.angular_velocity[i];
      if (lambda != 0.0) {
        for (int c = 0; c < 3; ++c) {
          a[c] = cundall_damped(a[c], v[c], dt, lambda);
          alpha[c] = cundall_damped(alpha[c], w[c], dt, lambda);
        }
      }
      v += dt * a;
      w += dt * alpha;
    }
    p.position[i] += dt * p.velocity[i];
  }
}

}  // namespace micpdem
