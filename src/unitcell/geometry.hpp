#pragma once
#include <string>

namespace micpdem::unitcell {

// How a cementation level (% of the pore space filled with calcite) becomes a bridge radius.
enum class LevelMapping {
  // a / R = level / 100: "the bridge width grows with the level"; 100 % is the bridge that fills
  // the pore between the spheres inside the cylinder of radius R.
  kRadiusFraction,
  // level = bridging_fraction-weighted cement volume V(a) / V(R) of that fully filled bridge.
  kPoreVolume,
  // Dvorkin & Nur contact cement (scheme 1): the cement filling level % of the pore space,
  // times bridging_fraction, shared evenly by the coordination_number contacts of a grain.
  kDvorkinContact,
};

struct LevelMappingConfig {
  LevelMapping mapping = LevelMapping::kRadiusFraction;
  double bridging_fraction = 1.0;         // share of the calcite that sits in the bridges, (0, 1]
  double porosity = 0.4;                  // initial porosity of the packing (Dvorkin mapping)
  double coordination_number = 6.0;       // contacts per grain (Dvorkin mapping)
  double max_bridge_radius_ratio = 0.97;  // a/R cap: a = R is geometrically degenerate
};

// Cement volume of the bridge of radius a between two spheres of radius R at gap g (the cylinder
// of radius a between the centres, minus the spheres), closed form.
double bridge_volume(double grain_radius, double gap, double bridge_radius);

// a/R for a level in [0, 100] %; throws std::invalid_argument outside. Monotonic in the level.
double bridge_radius_ratio(double level_percent, const LevelMappingConfig& config,
                           double gap_ratio);

std::string to_string(LevelMapping mapping);

}  // namespace micpdem::unitcell
