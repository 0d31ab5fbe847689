#pragma once
#include <cstddef>
#include <string>

#include "sim/simulation.hpp"

namespace micpdem {

// Index of the wall called `name`, or an InputError naming the table, the key, the value and the
// walls there are: `[table] key 'key' = "name": no wall has that name (walls: ...)`.
std::size_t find_wall(const Simulation& sim, const std::string& name, const std::string& table,
                      const std::string& key);

// What the lab tests need to know about the grains when loading starts.
struct SampleExtent {
  double top = 0;           // m: highest grain surface, max(z + r)
  double reach = 0;         // m: largest horizontal distance of a grain surface from the z axis
  double d50 = 0;           // m: mass median diameter
  double density = 0;       // kg/m^3: total mass / total sphere volume
  double solid_volume = 0;  // m^3: total sphere volume
};
SampleExtent measure_sample(const ParticleStore& p);

// Puts a platen on the sample's top (no idle travel) and lets it act and move from `time` on.
void place_platen(Wall& platen, double top, double time);

}  // namespace micpdem
