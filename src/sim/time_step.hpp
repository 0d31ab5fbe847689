#pragma once
#include <vector>

#include "materials/material.hpp"
#include "particles/particle_store.hpp"
#include "walls/wall.hpp"

namespace micpdem {

struct CriticalTimeStep {
  double value = 0;       // s, the smaller of the two below
  double normal = 0;      // s, min over particles of 1/omega_n, with the damping factors
  double tangential = 0;  // s, min over particles of 1/omega_t (shear spring + rolling/twist)
  // A contact stiffness or frequency overflowed (e.g. an absurd contact_modulus): no step is safe,
  // value = 0.
  bool overflow = false;
};

// Critical time step of the explicit scheme, estimated per particle from its mass, inertia and
// the stiffest contact it can have: with the largest sphere of any material present, or with any
// wall. Normal mode omega_n^2 = k_n/m, reduced by the dashpot (sqrt(1+zeta^2) - zeta) and by
// Cundall damping 1/sqrt(1+lambda); tangential mode omega_t^2 = k_s (1/m + r^2/I) + (k_r+k_tw)/I.
// See docs/time-step.md for why, and which safety factor goes with it.
CriticalTimeStep estimate_critical_time_step(const ParticleStore& particles,
                                             const MaterialTable& materials,
                                             const std::vector<Wall>& walls,
                                             double local_damping = 0.0);

// The same bound for the bonds of a simulation: each grain against each of its bonds (normal mode
// k_n/m, tangential k_s (1/m + r^2/I) + (k_r + k_tw)/I), for the check after bonding. +inf without
// bonds.
double estimate_bond_critical_time_step(const class Simulation& simulation);

}  // namespace micpdem
