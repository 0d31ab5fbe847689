#include "clumps/clump_store.hpp"

#include "integrate/leapfrog.hpp"

namespace micpdem {

void place_clump_members(const ClumpStore& clumps, std::size_t c, ParticleStore& particles) {
  const Eigen::Matrix3d rotation = clumps.orientation[c].toRotationMatrix();
  const Vec3& xc = clumps.position[c];
  const Vec3& w = clumps.angular_velocity[c];
  for (std::uint32_t k = clumps.member_start[c]; k < clumps.member_start[c + 1]; ++k) {
    const std::uint32_t i = particles.index_of(clumps.member_id[k]);
    const Vec3 arm = rotation * clumps.member_offset[k];
    particles.position[i] = xc + arm;
    particles.velocity[i] = clumps.velocity[c] + w.cross(arm);
    particles.angular_velocity[i] = w;
  }
}

void integrate_clumps(ClumpStore& clumps, ParticleStore& particles, double dt, const Vec3& gravity,
                      double lambda) {
  const std::size_t n = clumps.size();
#pragma omp parallel for schedule(static)
  for (std::size_t c = 0; c < n; ++c) {
    // Forces and torques of the members, in member order (fixed summation order).
    Vec3 force = Vec3::Zero(), torque = Vec3::Zero();
    for (std::uint32_t k = clumps.member_start[c]; k < clumps.member_start[c + 1]; ++k) {
      const std::uint32_t i = particles.index_of(clumps.member_id[k]);
      force += particles.force[i];
      torque += particles.torque[i] +
                (particles.position[i] - clumps.position[c]).cross(particles.force[i]);
    }
    Vec3 a = force / clumps.mass[c] + gravity;
    Vec3& v = clumps.velocity[c];
    if (lambda != 0.0) {
      for (int d = 0; d < 3; ++d) {
        a[d] = cundall_damped(a[d], v[d], dt, lambda);
        // First-order form on the torque (YADE's aspherical bodies).
        const double s = torque[d] * clumps.angular_velocity[c][d];
        torque[d] *= s > 0.0 ? 1.0 - lambda : (s < 0.0 ? 1.0 + lambda : 1.0);
      }
    }
    v += dt * a;
    clumps.position[c] += dt * v;

    // Rotation: kick the global angular momentum with the torque at time n (L at half steps, as
    // the velocities), then rotate freely for one step with that L, by the symmetric splitting of
    // Dullweber, Leimkuhler & McLachlan (1997): exact rotations about the body axes 1, 2, 3, 2, 1.
    // Each sub-rotation keeps |L| and the global L exactly, and the splitting is symplectic, so
    // the energy error of a free body stays bounded (no drift). YADE 2023.02a's scheme (reference
    // section 3.4) drifts: 3.6e-3 relative energy over 1e5 steps at |w| dt = 8e-4 in our test,
    // against the 1e-6.
    Eigen::Quaterniond& q = clumps.orientation[c];
    const Vec3& inertia = clumps.principal_inertia[c];
    Vec3& angular_momentum = clumps.angular_momentum[c];
    angular_momentum += dt * torque;
    Vec3 body = q.conjugate() * angular_momentum;
    auto rotate_about = [&](int k, double h) {
      const double angle = h * body[k] / inertia[k];
      const Eigen::AngleAxisd turn(angle, Vec3::Unit(k));
      body = turn.inverse() * body;
      q = q * Eigen::Quaterniond(turn);
    };
    rotate_about(0, 0.5 * dt);
    rotate_about(1, 0.5 * dt);
    rotate_about(2, dt);
    rotate_about(1, 0.5 * dt);
    rotate_about(0, 0.5 * dt);
    q.normalize();
    const Vec3 body_rate_half = body.cwiseQuotient(inertia);
    clumps.angular_velocity[c] = q.toRotationMatrix() * body_rate_half;
  }
  // Members are placed after every clump has moved (members of different clumps are disjoint,
  // so this loop is race-free too).
#pragma omp parallel for schedule(static)
  for (std::size_t c = 0; c < n; ++c) place_clump_members(clumps, c, particles);
}

double clump_kinetic_energy(const ClumpStore& clumps, std::size_t c) {
  return 0.5 * clumps.mass[c] * clumps.velocity[c].squaredNorm() +
         0.5 * clumps.angular_velocity[c].dot(clumps.angular_momentum[c]);
}

}  // namespace micpdem
