#pragma once
// Synthetic grain samples for the damage tests: a jittered cubic lattice cut to a cylinder.
#include <random>
#include <vector>

#include "core/types.hpp"

namespace micpdem::test {

struct Sample {
  std::vector<Vec3> position;
  std::vector<double> radius;
};

// Grains of radius `r` on a lattice of spacing 2r (touching), jittered by up to `jitter` (m),
// inside a vertical cylinder of radius R about the z axis, z in [0, height].
inline Sample cylinder_sample(double R, double height, double r, double jitter, unsigned seed) {
  Sample s;
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> u(-jitter, jitter);
  const double a = 2 * r;
  for (double z = r; z <= height - r; z += a) {
    for (double y = -R + r; y <= R - r; y += a) {
      for (double x = -R + r; x <= R - r; x += a) {
        if (x * x + y * y > (R - r) * (R - r)) continue;
        s.position.emplace_back(x + u(gen), y + u(gen), z + u(gen));
        s.radius.push_back(r);
      }
    }
  }
  return s;
}

}  // namespace micpdem::test
