#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "core/types.hpp"
#include "materials/material.hpp"
#include "walls/wall.hpp"

namespace micpdem {

class StateArchive;

// The vessel a sample is generated in. A cylinder stands on z = 0 with its axis on z; a box spans
// [-size_x/2, size_x/2] x [-size_y/2, size_y/2] x [0, size_z].
struct Container {
  enum class Shape { kCylinder, kBox };
  Shape shape = Shape::kCylinder;
  double diameter = 0;       // m (cylinder)
  double height = 0;         // m (cylinder)
  Vec3 size = Vec3::Zero();  // m (box)
  double volume() const;
  double top() const { return shape == Shape::kCylinder ? height : size.z(); }
  // Smallest outer dimension (cylinder: min(diameter, height)), for the sample-to-grain ratio.
  double smallest_dimension() const;
  // Volume of the container and part of a sphere lying outside it (for the porosity of a packing
  // whose grains press slightly into the walls), approximated per wall as the spherical cap beyond
  // the wall surface (exact for one wall, a plane, a sphere not cut twice).
  double volume_outside(const Vec3& center, double radius) const;
  // The container's walls: cylinder "mould" (shell) + "bottom" and "top" planes; box "x_min",
  // "x_max", "y_min", "y_max", "bottom", "top" planes. Normals point into the sample.
  std::vector<Wall> walls(MaterialIndex material) const;
  std::string describe() const;  // e.g. "cylinder d = 50 mm, h = 100 mm"
};

// A rigid grain shape made of spheres (relative centres and radii, any length unit). Inserted
// grains chosen at random become this clump, scaled so that its union volume equals the grain's
// volume, in a random orientation.
struct ClumpTemplate {
  std::string name;
  std::vector<Vec3> positions;
  std::vector<double> radii;
  static ClumpTemplate row(int spheres);  // equal spheres touching on a line
  static ClumpTemplate triangle();        // three equal spheres touching in a triangle
};

struct PackingSettings {
  double target_porosity = 0.4;
  // Loose random insertion at this solid fraction (radii shrunk), then radius growth.
  double insertion_solid_fraction = 0.25;
  // Frictionless growth in a stiff, damped scene: only the geometry of the result matters.
  double contact_modulus = 1e8;  // Pa
  double density = 2650;         // kg/m^3 (only sets the time scale)
  double local_damping = 0.5;
  std::uint64_t growth_steps = 12000;
  std::uint64_t max_relaxation_steps = 60000;
  // Accepted when the largest grain-grain or grain-wall overlap is below this fraction of the
  // smaller radius (and the growth is complete).
  double overlap_tolerance = 5e-3;
  // Pairs closer than this fraction of the smaller radius count as touching (coordination).
  double touching_gap = 0.01;
  std::uint64_t seed = 1;
  // Fraction of the grains (by count) inserted as `clump_template` instead of spheres.
  double template_fraction = 0;
  ClumpTemplate clump_template;
};

struct PackedSample {
  // Spheres: free grains and the members of template clumps.
  std::vector<Vec3> centers;         // m
  std::vector<double> radii;         // m
  std::vector<std::uint32_t> clump;  // per sphere: 0 free, k > 0 member of template clump k
  std::size_t template_clumps = 0;
  // Per grain (a free sphere or a template clump): volume-equivalent diameter, m.
  std::vector<double> grain_diameters;
  double porosity = 0;          // 1 - (sum of grain volumes - pair overlaps - parts outside) / V
  double nominal_porosity = 0;  // 1 - sum of grain volumes / V (what the growth aims at)
  double max_overlap = 0;       // largest overlap / smaller radius at the end
  // 2 * touching sphere pairs of different grains / grains (walls not counted)
  double coordination_number = 0;
  std::uint64_t steps = 0;  // DEM steps of growth and relaxation
  double seconds = 0;       // wall-clock time of the generation
  double scale_factor = 1;  // factor applied to the requested diameters to fill the container

  // Every field, so that a checkpoint can carry the packing and a resume skips the generation.
  void checkpoint(StateArchive& a);
};

// Generates a packing of spheres with the given diameters in the container at the target
// porosity: the diameters are first scaled (all by one factor) so that their volume fills the
// container at that porosity, inserted at random without overlaps at a reduced size, then grown
// back to full size in a frictionless DEM scene with the container walls and relaxed until no
// overlap exceeds the tolerance. Deterministic for a given seed and thread count (the DEM engine
// gives the same bits at any thread count). Throws InputError when the target is too dense for
// the distribution (the grains jam before they are full size: the message gives the porosity at
// which they jammed) or too loose to insert.
// `scale_factor` receives the factor applied to the diameters (1 when they already fill it).
PackedSample generate_packing(const Container& container, std::vector<double> diameters,
                              const PackingSettings& settings, double* scale_factor = nullptr);

// Porosity of spheres in a container, as in PackedSample::porosity; `pairs` are index pairs that
// overlap (others are ignored).
double packing_porosity(const Container& container, const std::vector<Vec3>& centers,
                        const std::vector<double>& radii);

// Volume of the lens common to two spheres at centre distance d.
double lens_volume(double r1, double r2, double d);

}  // namespace micpdem
