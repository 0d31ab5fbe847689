#pragma once
#include <Eigen/Core>
#include <array>

#include "unitcell/mesh.hpp"

namespace micpdem::unitcell {

// Tet10 with the 4-point Gauss rule (degree 2, as Abaqus/CalculiX C3D10).
inline constexpr int kGaussPoints = 4;

// Reference coordinates (xi, eta, zeta) of Gauss point q and its weight (volume 1/6 in total).
std::array<double, 3> gauss_point(int q);
inline constexpr double kGaussWeight = 1.0 / 24.0;

// Shape functions N_a and their reference derivatives dN_a/dxi_j at a reference point.
Eigen::Matrix<double, 10, 1> shape_functions(const std::array<double, 3>& xi);
Eigen::Matrix<double, 10, 3> shape_derivatives(const std::array<double, 3>& xi);

// Physical gradients dN_a/dx_j at Gauss point q of an element and det J there.
struct GaussGeometry {
  Eigen::Matrix<double, 10, 3> gradients;
  double det_j = 0;
};
GaussGeometry gauss_geometry(const Mesh& mesh, const Tet10& element, int q);

}  // namespace micpdem::unitcell
