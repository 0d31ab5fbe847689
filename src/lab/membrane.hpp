#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "sim/simulation.hpp"

namespace micpdem {

class StateArchive;

// A flexible lateral boundary for a column: a confining pressure applied as forces on the
// column's outermost grains (docs/triaxial.md). The column between two heights is cut into
// `slices` horizontal slices and each slice into `sectors` equal angular sectors about the
// slice's own centroid axis. The membrane's enclosed volume is
//   V = sum over slices k of (sectors / filled_k) sum over its filled bins b of 1/2 dtheta rho_b^2 dz
// where rho_b is a smooth maximum (log-sum-exp, width tau = 0.1 R) of the reaches (distance
// from the slice axis + radius) of the bin's outermost grains, and filled_k the slice's bins
// that hold a grain (empty bins count as the slice's mean). The forces are f_i = -p dV/dx_i: the
// outermost grain of a bin carries its share p dtheta rho dz, grains of nearly equal reach share
// it smoothly. Because the forces derive from the potential p V, the membrane does work only
// when the volume changes: a load that jumped from grain to grain would pump energy into grains
// rattling in and out of the surface (measured: surface grains driven to 13 m/s in a loose
// 10 000-grain sample before this form). Every bin moves on its own, so the column can bulge,
// neck or shear: unlike a rigid cylinder. Related to YADE's alpha-shape confinement
// (reference-yade-law.md 7.4), with bins instead of a triangulation.
class PressureMembrane {
 public:
  PressureMembrane(int slices, int sectors);

  // Chooses each bin's candidate grains (those reaching within 6 tau of the bin's outermost)
  // and each slice's axis, for the column between z_bottom and z_top (m).
  void select(const Simulation& sim, double z_bottom, double z_top);
  // Forces (N, on the candidate grains) for `pressure` (Pa) at the grains' current positions;
  // also updates the geometry below. z_bottom, z_top: the current ends (platens).
  std::vector<Simulation::ExternalForce> forces(const Simulation& sim, double pressure,
                                                double z_bottom, double z_top);

  // Geometry at the last forces() call.
  double volume() const { return volume_; }  // m^3, V above
  // m: radius of each slice's cross-section (area-equivalent), bottom to top.
  const std::vector<double>& slice_radius() const { return slice_radius_; }
  double total_radial_force() const { return total_radial_force_; }  // N, inward
  double coverage() const;  // fraction of the bins that hold a grain
  // sum over loaded grains of (branch from contact point to centre) (x) (force), symmetrised,
  // N m: the membrane's term of the Love-Weber sum (divide by the volume; compression positive).
  const Eigen::Matrix3d& love_weber_term() const { return love_weber_term_; }
  int slices() const { return slices_; }
  int sectors() const { return sectors_; }
  void checkpoint(StateArchive& archive);  // every member (io/checkpoint.cpp)

  static constexpr double kSoftness = 0.1;  // tau / R of the bin's outermost grain
  static constexpr double kCandidateDepth = 6.0;  // candidates reach within this x tau

 private:
  struct Bin {
    int slice = 0;
    double tau = 0;  // m
    std::vector<ParticleId> grains;
  };
  int slices_, sectors_;
  std::vector<Bin> bins_;              // the filled bins, in bin order
  std::vector<int> filled_;            // filled bins per slice
  std::vector<Eigen::Vector2d> axis_;  // centroid (x, y) of each slice at select()
  std::vector<double> slice_radius_;
  double volume_ = 0, total_radial_force_ = 0;
  Eigen::Matrix3d love_weber_term_ = Eigen::Matrix3d::Zero();
};

}  // namespace micpdem
