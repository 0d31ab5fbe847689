#include "walls/wall.hpp"

#include <algorithm>
#include <cmath>

namespace micpdem {

bool Wall::closest(const Vec3& x, double reach, Vec3& to_sphere, double& distance) const {
  const Vec3 rel = x - origin;
  switch (shape) {
    case WallShape::kPlane: {
      // One-sided: a centre up to `reach` behind the surface is still pushed back out, one further
      // behind is not touched (it is not in this domain).
      distance = rel.dot(normal);
      to_sphere = normal;
      return distance < reach && distance > -reach;
    }
    case WallShape::kPlate: {
      // A thin two-sided sheet: the distance to the closest point of the rectangle is continuous
      // as a grain slides over the face, round the rim and underneath (no jumps in force, and the
      // Verlet criterion holds).
      const double h = rel.dot(normal);
      if (h >= reach || h <= -reach) return false;
      const double u = rel.dot(axis_u);
      const double v = rel.dot(axis_v);
      const double cu = std::clamp(u, -half_extent_u, half_extent_u);
      const double cv = std::clamp(v, -half_extent_v, half_extent_v);
      const Vec3 d = h * normal + (u - cu) * axis_u + (v - cv) * axis_v;
      distance = d.norm();
      if (distance >= reach) return false;
      to_sphere = distance > 0.0 ? Vec3(d / distance) : normal;  // centre on the sheet: front side
      return true;
    }
    case WallShape::kCylinder: {
      // A thin two-sided shell with open ends: grains inside touch its inner face, grains outside
      // its outer face, grains beyond an end its rim circle.
      const double s = rel.dot(normal);  // axial coordinate
      const Vec3 radial = rel - s * normal;
      const double rho = radial.norm();
      // On the axis the shell is `radius` away in every direction: no unique normal, and a grain
      // that fits in the mould does not reach it.
      if (rho == 0.0) return false;
      const Vec3 outward = radial / rho;
      const double cs = std::clamp(s, 0.0, height);
      const Vec3 d = (s - cs) * normal + (rho - radius) * outward;
      distance = d.norm();
      if (distance >= reach) return false;
      if (distance > 0.0) {
        to_sphere = d / distance;
      } else {
        to_sphere = -outward;  // centre on the shell: inside by convention
      }
      return true;
    }
  }
  return false;
}

}  // namespace micpdem
