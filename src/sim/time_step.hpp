#pragma once
#include <vector>

#include "materials/material.hpp"
#include "particles/particle_store.hpp"
#include "walls/wall.hpp"

namespace micpdem {

struct CriticalTimeStep {
  double value = 0;           // s
  double translational = 0;   // s, min sqrt(m / k_n,max)
  double rotational = 0;      // s, min sqrt(I / (k_s,max r^2 + k_r,max))
};

// Critical time step of the explicit scheme, estimated per particle from its mass and the stiffest
// contact it can have: with the largest sphere of any material present, or with any wall. See
// docs/time-step.md for why this bound and which safety factor goes with it.
CriticalTimeStep estimate_critical_time_step(const ParticleStore& particles,
                                             const MaterialTable& materials,
                                             const std::vector<Wall>& walls);

}  // namespace micpdem
