#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "damage/failure_modes.hpp"
#include "damage/grain_strain.hpp"
#include "damage/pair_distance.hpp"

namespace micpdem {

// Two views of the column surface, as a camera and DIC would see it, in the reference state
// (Lagrangian, like DIC's reference image):
//  kUnrolled: the lateral surface unrolled, u = R theta (arc length, theta from +x about +z);
//  kFace: the face seen by a camera on the -y side looking along +y, u = x (to the right).
// Height z upwards in both.
enum class SurfaceView { kUnrolled, kFace };
const char* view_name(SurfaceView view);

// Which grains are on the surface and in which cell, fixed in the reference state. A cell's
// surface grains are those within one mean grain diameter of the outermost grain of that cell
// (radial distance for kUnrolled, -y for kFace), so a grain hidden behind others is not seen.
struct SurfaceLayout {
  SurfaceView view = SurfaceView::kUnrolled;
  std::size_t columns = 0, rows = 0;
  double u_min = 0, u_max = 0, z_min = 0, z_max = 0;  // m
  std::vector<std::int32_t> cell_of_grain;            // row * columns + column, -1: not seen
  std::vector<Vec3> horizontal;  // per grain: the in-surface horizontal unit vector
  double cell_u() const { return (u_max - u_min) / static_cast<double>(columns); }
  double cell_z() const { return (z_max - z_min) / static_cast<double>(rows); }
};
SurfaceLayout surface_layout(const std::vector<Vec3>& reference, const ColumnGeometry& column,
                             SurfaceView view, double cell_size);

// Cell values: the mean of the surface grains' finite values in each cell, NaN where there is none.
struct SurfaceGrid {
  std::vector<double> value;          // rows x columns, row 0 at the bottom
  std::vector<std::uint32_t> grains;  // surface grains per cell
};
SurfaceGrid map_values(const SurfaceLayout& layout, const std::vector<double>& grain_value);

// Horizontal normal strain in the surface, h^T E h, per grain (0 off the surface).
std::vector<double> horizontal_strain(const SurfaceLayout& layout,
                                      const std::vector<GrainStrain>& strains);

// The inter-grain network on the surface, as the study's damage figures draw it: every reference
// pair whose two grains are both surface grains of the layout, as a segment between the grains'
// reference positions in the view (u, z). On the unrolled view a pair that straddles the seam at
// theta = 0 is left out (its segment would cross the whole map).
struct SurfaceSegment {
  double u_1 = 0, z_1 = 0, u_2 = 0, z_2 = 0;  // m
  std::size_t pair = 0;                       // index into the reference pairs
};
std::vector<SurfaceSegment> surface_pair_segments(const SurfaceLayout& layout,
                                                  const ColumnGeometry& column,
                                                  const std::vector<Vec3>& reference,
                                                  const std::vector<ReferencePair>& pairs);

// One row per segment: u_1, z_1, u_2, z_2 [m], the pair's relative distance change and whether
// it is separated (a crack).
std::string surface_network_csv(const SurfaceLayout& layout,
                                const std::vector<SurfaceSegment>& segments,
                                const std::vector<double>& change,
                                const std::vector<std::uint8_t>& separated);

// u [m], z [m] of each cell centre, value, grains: one row per cell, NaN for empty cells.
std::string surface_grid_csv(const SurfaceLayout& layout, const SurfaceGrid& grid,
                             const std::string& value_column);

}  // namespace micpdem
