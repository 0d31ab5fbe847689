#pragma once
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "core/types.hpp"
#include "particles/particle_store.hpp"

namespace micpdem {

// Rigid clumps of spheres in structure-of-arrays form. The member spheres stay in the
// ParticleStore (they collide like any sphere); a clump only owns their rigid motion. Members are
// listed by stable id, so re-sorting the particle store does not touch this store.
struct ClumpStore {
  std::vector<Vec3> position;                   // centre of mass, m
  std::vector<Eigen::Quaterniond> orientation;  // principal (body) frame -> global
  std::vector<Vec3> velocity;                   // m/s, at t - dt/2
  std::vector<Vec3> angular_momentum;           // global, kg m^2/s, at t - dt/2
  std::vector<Vec3> angular_velocity;           // global, rad/s, at t - dt/2
  std::vector<double> mass;                     // kg, of the union of the members
  std::vector<double> volume;                   // m^3, of the union
  std::vector<Vec3> principal_inertia;          // kg m^2, body frame
  std::vector<std::uint32_t> member_start;      // members of clump c: [start[c], start[c+1])
  std::vector<ParticleId> member_id;
  std::vector<Vec3> member_offset;  // member centre in the body frame, m

  std::size_t size() const { return position.size(); }
  std::size_t member_count(std::size_t c) const { return member_start[c + 1] - member_start[c]; }
};

// One leapfrog step of every clump (YADE NewtonIntegrator semantics, reference section 3): the
// member forces and torques are summed on the clump (T += (x_m - x_c) x F_m), gravity and Cundall
// damping (force: second-order form with the velocity; torque: first-order form with the angular
// velocity) are applied, the centre moves with the half-step velocity, and the orientation is
// advanced by a symplectic splitting of the free rotation (clump_store.cpp says why it differs
// from YADE's scheme) that leaves the angular momentum of a torque-free body unchanged. Then the
// members are placed: x_m = x_c + q p_m, v_m = v_c + w x (x_m - x_c), w_m = w.
void integrate_clumps(ClumpStore& clumps, ParticleStore& particles, double dt, const Vec3& gravity,
                      double lambda);

// Places the members of clump c from the clump's state (after creation or a user change).
void place_clump_members(const ClumpStore& clumps, std::size_t c, ParticleStore& particles);

// Kinetic energy of clump c: translation plus (1/2) w . L.
double clump_kinetic_energy(const ClumpStore& clumps, std::size_t c);

}  // namespace micpdem
