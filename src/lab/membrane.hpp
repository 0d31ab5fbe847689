#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "sim/simulation.hpp"

namespace micpdem {

// A flexible lateral boundary for a column: a confining pressure applied as forces on the
// column's outermost grains (docs/triaxial.md). The column between two heights is cut into
// `slices` horizontal slices and each slice into `sectors` equal angular sectors about the
// slice's own centroid axis; in every (slice, sector) bin the grain reaching furthest out
// (centre distance + radius) carries the bin's share of the pressure, p * dtheta * rho * dz,
// along its radial direction. The set of outer grains is re-chosen now and then (select()), the
// forces follow the grains every step (forces()). Because every bin moves on its own, the
// column can bulge, neck or shear: unlike a rigid cylinder. Related to YADE's alpha-shape
// confinement (reference-yade-law.md 7.4), with bins instead of a triangulation.
class PressureMembrane {
 public:
  PressureMembrane(int slices, int sectors);

  // Chooses the outermost grain of every bin for the column between z_bottom and z_top (m).
  void select(const Simulation& sim, double z_bottom, double z_top);
  // Forces (N, on the chosen grains) for `pressure` (Pa) at the grains' current positions; also
  // updates the geometry below. z_bottom, z_top: the current ends (platens).
  std::vector<Simulation::ExternalForce> forces(const Simulation& sim, double pressure,
                                                double z_bottom, double z_top);

  // Geometry at the last forces() call.
  double volume() const { return volume_; }  // m^3 inside the membrane (rho of every bin)
  // m: radius of each slice's cross-section (area-equivalent), bottom to top.
  const std::vector<double>& slice_radius() const { return slice_radius_; }
  double total_radial_force() const { return total_radial_force_; }  // N, inward
  double loaded_area() const { return loaded_area_; }                // m^2, sum of bin areas
  double coverage() const;  // fraction of the bins that hold a grain
  // sum over loaded grains of (branch from contact point to centre) (x) (force), symmetrised,
  // N m: the membrane's term of the Love-Weber sum (divide by the volume; compression positive).
  const Eigen::Matrix3d& love_weber_term() const { return love_weber_term_; }
  int slices() const { return slices_; }
  int sectors() const { return sectors_; }

 private:
  struct Entry {
    ParticleId id;
    int slice;
  };
  int slices_, sectors_;
  std::vector<Entry> entries_;
  std::vector<std::int64_t> previous_;  // grain id of each bin at the last choice, -1: none
  std::vector<Eigen::Vector2d> axis_;  // centroid (x, y) of each slice at select()
  std::vector<double> slice_radius_;
  double volume_ = 0, total_radial_force_ = 0, loaded_area_ = 0;
  Eigen::Matrix3d love_weber_term_ = Eigen::Matrix3d::Zero();
};

}  // namespace micpdem
