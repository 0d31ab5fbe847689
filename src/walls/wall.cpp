#include "walls/wall.hpp"

#include <algorithm>
#include <cmath>

namespace micpdem {

bool Wall::closest(const Vec3& x, double reach, Vec3& to_sphere, double& distance) const {
  const Vec3 rel = x - origin;
  switch (shape) {
    case WallShape::kPlane: {
      distance = rel.dot(normal);
      to_sphere = normal;
      return distance < reach;
    }
    case WallShape::kPlate: {
      const double h = rel.dot(normal);
      if (h >= reach || h <= -reach) return false;
      const double u = rel.dot(axis_u);
      const double v = rel.dot(axis_v);
      const double cu = std::clamp(u, -half_extent_u, half_extent_u);
      const double cv = std::clamp(v, -half_extent_v, half_extent_v);
      const Vec3 in_plane = (u - cu) * axis_u + (v - cv) * axis_v;
      if (h <= 0.0) {
        // Behind the front face: only a centre over the face itself is pushed back out; grains
        // behind the plate near its edges do not see it (one-sided, so nothing tunnels through).
        if (cu != u || cv != v) return false;
        distance = h;
        to_sphere = normal;
        return true;
      }
      const double lateral2 = in_plane.squaredNorm();
      if (lateral2 == 0.0) {
        distance = h;
        to_sphere = normal;
        return h < reach;
      }
      const Vec3 d = h * normal + in_plane;  // from the closest point on the rim/face to x
      distance = d.norm();
      if (distance >= reach) return false;
      to_sphere = d / distance;
      return true;
    }
    case WallShape::kCylinder: {
      const double s = rel.dot(normal);  // axial coordinate
      const Vec3 radial = rel - s * normal;
      const double rho = radial.norm();
      if (rho == 0.0 || rho > radius) return false;  // on the axis, or outside: no contact
      const Vec3 outward = radial / rho;
      if (s >= 0.0 && s <= height) {
        distance = radius - rho;
        to_sphere = -outward;
        return distance < reach;
      }
      // Beyond an open end: the grain can still touch the rim circle (e.g. under a lifted mould).
      const double cs = std::clamp(s, 0.0, height);
      const Vec3 d = (s - cs) * normal - (radius - rho) * outward;
      distance = d.norm();
      if (distance >= reach || distance == 0.0) return false;
      to_sphere = d / distance;
      return true;
    }
  }
  return false;
}

}  // namespace micpdem
