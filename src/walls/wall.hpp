#pragma once
#include <limits>
#include <string>
#include <vector>

#include "core/types.hpp"
#include "core/vector_path.hpp"
#include "materials/material.hpp"

namespace micpdem {

enum class WallShape { kPlane, kPlate, kCylinder };

// A rigid boundary. Walls are few, so they are plain objects; the hot loop sees only the
// closest-point query below. The wall is body 1 of each sphere-wall contact (normal from the wall
// into the sphere), so the particle law applies unchanged.
struct Wall {
  std::string name;
  WallShape shape = WallShape::kPlane;
  MaterialIndex material = 0;
  // Plane: a point on it and the unit normal pointing into the domain (one-sided).
  // Plate: centre, unit normal of its front face, in-plane unit axes and half extents; a thin
  //        two-sided sheet.
  // Cylinder: centre of the bottom circle, unit axis (stored in `normal`), radius and height; a
  //        thin two-sided shell with open ends (grains normally live inside).
  Vec3 origin = Vec3::Zero();
  Vec3 normal = Vec3::UnitZ();
  Vec3 axis_u = Vec3::UnitX();
  Vec3 axis_v = Vec3::UnitY();
  double half_extent_u = 0, half_extent_v = 0;
  double radius = 0, height = 0;

  Vec3 velocity = Vec3::Zero();  // m/s, prescribed translation (Newton moves it by v*dt)
  double motion_start_time = 0;  // s: the wall stays put before this time
  // Prescribed velocity as a function of time (empty: `velocity` stays as set). Sampled at the
  // middle of each step, so a piecewise-linear path moves the wall by its exact integral.
  VectorPath velocity_path;
  double activation_time = 0;    // s: the wall acts from this time on
  double removal_time = std::numeric_limits<double>::infinity();  // s: and up to this time
  bool active = true;

  // Diagnostics, refreshed every step: the force the grains exert on the wall (N) and, for a
  // cylinder, the sum of the outward radial contact forces (N).
  Vec3 force = Vec3::Zero();
  Vec3 torque = Vec3::Zero();  // N m, of the grains' forces and moments about `origin`
  double radial_force = 0;
  Vec3 displacement = Vec3::Zero();  // since the start, m

  // Closest-point query for a sphere centre x. Returns false when x cannot touch the wall within
  // `reach` (sphere radius + skin). Otherwise `to_sphere` is the unit normal from the wall towards
  // the sphere and `distance` the distance from the wall surface to the centre along it (negative
  // when the centre has passed a one-sided surface).
  bool closest(const Vec3& x, double reach, Vec3& to_sphere, double& distance) const;
};

}  // namespace micpdem
