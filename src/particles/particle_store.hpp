#pragma once
#include <cstdint>
#include <vector>

#include "core/types.hpp"
#include "materials/material.hpp"

namespace micpdem {

class StateArchive;

inline constexpr std::int32_t kNoClump = -1;

// Spheres in structure-of-arrays form. The storage index changes when the store is re-sorted for
// locality; the ParticleId never does, and contact history and outputs are keyed by it.
class ParticleStore {
 public:
  std::vector<ParticleId> id;
  std::vector<Vec3> position;           // m, at time t
  std::vector<Vec3> velocity;           // m/s, at t - dt/2 before a step's integration
  std::vector<Vec3> angular_velocity;   // rad/s, likewise
  std::vector<Vec3> force;              // N, contact forces of the current step
  std::vector<Vec3> torque;             // N m
  std::vector<double> radius;           // m
  std::vector<double> mass;             // kg
  std::vector<double> inertia;          // kg m^2 (2/5 m r^2 for a sphere)
  std::vector<double> inverse_mass;     // 1/kg (the integrator multiplies rather than divides)
  std::vector<double> inverse_inertia;  // 1/(kg m^2)
  std::vector<MaterialIndex> material;
  // 1: the particle is not accelerated by forces but still moves with its (prescribed) velocity.
  std::vector<std::uint8_t> fixed;
  // Index of the rigid clump the sphere belongs to, or kNoClump. A member is moved by its clump
  // (Simulation integrates the clump), never by the sphere integrator.
  std::vector<std::int32_t> clump;

  std::size_t size() const { return id.size(); }
  // Appends a sphere; its mass and inertia follow from the density. Returns its id.
  ParticleId add(const Vec3& x, double r, double density, MaterialIndex mat,
                 const Vec3& v = Vec3::Zero(), const Vec3& w = Vec3::Zero(), bool is_fixed = false);
  // Storage index of a stable id.
  std::uint32_t index_of(ParticleId pid) const { return index_of_id_[pid]; }
  const std::vector<std::uint32_t>& index_of_id() const { return index_of_id_; }
  // Reorders storage: new index i holds what was at old index order[i]. In place: the arrays'
  // addresses do not change (only add() may move them).
  void permute(const std::vector<std::uint32_t>& order);
  // Every array and the id -> index map (io/checkpoint.cpp).
  void checkpoint(StateArchive& archive);

 private:
  std::vector<std::uint32_t> index_of_id_;
};

}  // namespace micpdem
