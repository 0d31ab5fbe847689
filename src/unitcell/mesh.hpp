#pragma once
#include <array>
#include <cstddef>
#include <vector>

#include "core/types.hpp"

namespace micpdem::unitcell {

// Quadratic tetrahedra (10 nodes) in Gmsh's local order: corners 0-3, then mid-edge nodes on
// edges 0-1, 1-2, 2-0, 3-0, 3-2, 3-1.
using Tet10 = std::array<int, 10>;

enum Region : int { kGrain1 = 0, kGrain2 = 1, kCement = 2 };

struct Mesh {
  std::vector<Vec3> nodes;  // m
  std::vector<Tet10> elements;
  std::vector<int> region;        // per element (Region for the unit cell; 0 for a single body)
  double min_jacobian_ratio = 0;  // min over elements and Gauss points of det J / mean det J
};

// Geometry of the unit cell: spheres of radius R centred at z = -(R + g/2) and z = +(R + g/2),
// so that the contact point (the middle of the gap) is the origin; a bridge of radius a around
// the z axis fills the space between them.
struct CellGeometry {
  double grain_radius = 1e-3;        // R, m
  double gap_ratio = 0.02;           // g/R, held fixed over levels (a point contact meshes badly)
  double bridge_radius_ratio = 0.5;  // a/R
  double centre_z() const { return grain_radius * (1.0 + 0.5 * gap_ratio); }
};

// Mesh sizes in units of R (the mesh is built for R = 1 and scaled, so the OpenCASCADE
// tolerances do not depend on the grain size).
struct MeshSizes {
  double size_max = 0.25;    // far field
  double size_min = 0.004;   // floor of the neck refinement
  double neck_factor = 1.0;  // element size ~ neck_factor x local cement thickness near the neck
  double rim_size = 0.04;    // element size at the rim circles of the bridge
  double growth = 0.5;       // d(size)/d(distance) away from the neck and rim
  // A thin bridge, bridge_size_ratio x a < rim_size (a: bridge radius), is meshed at
  // bridge_size_ratio x a throughout, so that it gets as many elements across as a wide one's rim
  // (mesh.cpp); 0: off.
  double bridge_size_ratio = 0.0;
};

// Meshes the two grains and the bridge (OpenCASCADE cut + fragment: conforming interfaces) with
// tet10 on one thread (bit-reproducible); checks every element's Jacobian (high-order
// optimisation is run when a curved element comes out inverted; throws std::runtime_error if
// one stays inverted).
Mesh mesh_unit_cell(const CellGeometry& geometry, const MeshSizes& sizes);

// A solid cylinder of radius r and length l along z from z = 0 (for verification), uniform size h.
Mesh mesh_cylinder(double radius, double length, double element_size);

// A box [0, lx] x [0, ly] x [0, lz] (for verification), uniform size h.
Mesh mesh_box(double lx, double ly, double lz, double element_size);

// det J at the 4 Gauss points, minimum over the mesh relative to each element's mean; < 0 means
// an inverted element.
double min_jacobian_ratio(const Mesh& mesh);

// Cement volume of a mesh (sum over region kCement), m^3.
double region_volume(const Mesh& mesh, int region);

}  // namespace micpdem::unitcell
