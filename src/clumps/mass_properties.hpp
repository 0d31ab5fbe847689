#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "core/types.hpp"

namespace micpdem {

// One sphere of a rigid clump.
struct ClumpMember {
  Vec3 center;     // m, global
  double radius;   // m, > 0
  double density;  // kg/m^3, > 0
};

// Mass properties of a clump taken as the UNION of its spheres: a point covered by several
// members counts once (YADE's default sums the member masses and so counts overlaps twice,
// reference section 5.1). Where members overlap, the shared region takes the density of the member
// with the lowest index that covers it (members normally share one density).
struct ClumpMassProperties {
  double mass = 0;                                    // kg
  double volume = 0;                                  // m^3 of the union
  Vec3 center_of_mass = Vec3::Zero();                 // m, global
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  // kg m^2 about the centre, global axes
  Vec3 principal_inertia = Vec3::Zero();              // kg m^2, eigenvalues, ascending
  // Body (principal) frame -> global, a proper rotation: column k of its matrix is the axis of
  // principal_inertia[k], so that R^T inertia R is diagonal.
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  std::vector<Vec3> body_offsets;  // member centres in the body frame: conj(q) (x_m - x_c)
  bool overlaps = false;           // some pair of members overlaps (touching does not count)
  bool exact = true;               // closed form; false when the voxel fallback was used
};

// Mass, centre of mass, inertia and principal frame of the union of `members`.
//
// Exact route: moments of the union = sum over the spheres minus sum over the pairwise overlap
// lenses (a lens is a solid of revolution about the line of centres, integrated slice by slice
// with 3-point Gauss-Legendre on each of its two caps, exact for these degree-4 polynomials; a
// sphere inside another makes the lens the smaller sphere). The lens is subtracted with the
// density of the member with the higher index, so the overlap keeps the lower index's density.
// This is exact as long as no three members share a region of positive volume; the test is
// geometric (distance from the lens of two members to the centre of the third), so three
// pairwise-overlapping members with an empty common region stay exact.
//
// Fallback (a region covered three or more times): voxel integration, as
// detail::clump_mass_properties_voxel with dx = (smallest radius) / 40, coarsened if needed so
// that no axis of the bounding box has more than 4096 cells; `exact` is then false.
//
// Pairs closer to touching than 1e-10 of the smaller radius count as touching (not overlapping),
// so rounding in the member positions does not create needle-thin lenses or spurious triples.
//
// A single member gives the sphere itself with the identity orientation.
// Throws std::invalid_argument (one-line message) for no members, or a member whose radius or
// density is not a finite positive number or whose centre is not finite.
ClumpMassProperties clump_mass_properties(const std::vector<ClumpMember>& members);

namespace detail {

// The voxel route on its own, for tests and cross-checks: a uniform grid of cubic cells of edge
// dx over the bounding box of the spheres (centred on it); a cell whose centre lies inside a
// sphere counts once, with the density of the first member containing it, and adds its own
// self inertia (m dx^2/6 about each axis). Rows of cells are filled interval by interval, so the
// cost is (number of rows) x (members), not (number of cells). Validates like
// clump_mass_properties; also throws std::invalid_argument for dx not finite and > 0, or a grid
// with more than 65536 cells along an axis or more than 2^26 rows. `exact` is false.
ClumpMassProperties clump_mass_properties_voxel(const std::vector<ClumpMember>& members, double dx);

}  // namespace detail

}  // namespace micpdem
