#include "lab/lab_support.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "core/error.hpp"
#include "sample/size_distribution.hpp"

namespace micpdem {

std::size_t find_wall(const Simulation& sim, const std::string& name, const std::string& table,
                      const std::string& key) {
  std::string names;
  for (std::size_t w = 0; w < sim.walls().size(); ++w) {
    if (sim.walls()[w].name == name) return w;
    if (!names.empty()) names += ", ";
    names += sim.walls()[w].name;
  }
  throw InputError(fmt::format("[{}] key '{}' = \"{}\": no wall has that name (walls: {})", table,
                               key, name, names.empty() ? "none" : names));
}

SampleExtent measure_sample(const ParticleStore& p) {
  SampleExtent e;
  e.top = -1e300;
  double mass = 0;
  std::vector<double> d(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    e.top = std::max(e.top, p.position[i].z() + p.radius[i]);
    e.reach = std::max(e.reach, std::hypot(p.position[i].x(), p.position[i].y()) + p.radius[i]);
    d[i] = 2.0 * p.radius[i];
    mass += p.mass[i];
    e.solid_volume += 4.0 / 3.0 * std::numbers::pi * std::pow(p.radius[i], 3);
  }
  e.d50 = mass_median_diameter(d);
  e.density = e.solid_volume > 0 ? mass / e.solid_volume : 0.0;
  return e;
}

void place_platen(Wall& platen, double top, double time) {
  platen.origin.z() = top;
  platen.activation_time = std::min(platen.activation_time, time);
  platen.motion_start_time = time;
}

}  // namespace micpdem
