#pragma once
// A small, lively scene shared by the checkpoint and energy-check tests: 300 grains of random
// sizes and velocities with rolling resistance falling into a box whose floor rises slowly, a
// clump, re-sorting every 2 builds (so that storage order and counters matter).
#include <cmath>
#include <random>
#include <utility>
#include <vector>

#include "sim/simulation.hpp"
#include "sim/time_step.hpp"

namespace micpdem::test_scenes {

inline Material grain_material() {
  Material m;
  m.density = 2650;
  m.contact_modulus = 1e7;
  m.stiffness_ratio = 0.3;
  m.friction_angle = std::atan(0.5);
  m.rolling_stiffness_coefficient = 0.5;
  m.rolling_friction_coefficient = 0.1;
  return m;
}

// dt_factor: the time step as a fraction of the critical one.
inline Simulation make_scene(double dt_factor = 0.2) {
  MaterialTable materials({grain_material()});
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  ParticleStore p;
  const double r0 = 0.001;
  for (int k = 0; k < 12; ++k) {
    for (int j = 0; j < 5; ++j) {
      for (int i = 0; i < 5; ++i) {
        const double r = r0 * (1.0 + 0.1 * unit(rng));
        p.add(2.3 * r0 * Vec3(i + 0.5, j + 0.5, k + 0.5), r, 2650, 0,
              0.3 * Vec3(unit(rng), unit(rng), unit(rng)), Vec3(unit(rng), 0, 0));
      }
    }
  }
  std::vector<Wall> walls(3);
  walls[0].origin = Vec3::Zero();
  walls[0].normal = Vec3::UnitZ();
  walls[0].velocity = Vec3(0, 0, 0.01);
  walls[1].normal = Vec3::UnitX();
  walls[2].origin = Vec3(5 * 2.3 * r0, 0, 0);
  walls[2].normal = -Vec3::UnitX();
  SimulationSettings settings;
  settings.time_step =
      dt_factor * estimate_critical_time_step(p, materials, walls, 0.2).value;
  settings.gravity = Vec3(0, 0, -9.81);
  settings.local_damping = 0.2;
  settings.sort_interval = 2;
  Simulation sim(materials, std::move(p), walls, settings);
  sim.add_clump({0, 1});
  return sim;
}

}  // namespace micpdem::test_scenes
