#include "unitcell/element.hpp"

#include <Eigen/Dense>

namespace micpdem::unitcell {

namespace {
// Barycentric coordinates of the reference tetrahedron (0,0,0), (1,0,0), (0,1,0), (0,0,1).
constexpr int kEdge[6][2] = {{0, 1}, {1, 2}, {2, 0}, {3, 0}, {3, 2}, {3, 1}};
}  // namespace

std::array<double, 3> gauss_point(int q) {
  constexpr double a = 0.5854101966249685, b = 0.1381966011250105;
  switch (q) {
    case 0:
      return {b, b, b};
    case 1:
      return {a, b, b};
    case 2:
      return {b, a, b};
    default:
      return {b, b, a};
  }
}

Eigen::Matrix<double, 10, 1> shape_functions(const std::array<double, 3>& xi) {
  const double l[4] = {1.0 - xi[0] - xi[1] - xi[2], xi[0], xi[1], xi[2]};
  Eigen::Matrix<double, 10, 1> n;
  for (int i = 0; i < 4; ++i) n[i] = l[i] * (2.0 * l[i] - 1.0);
  for (int e = 0; e < 6; ++e) n[4 + e] = 4.0 * l[kEdge[e][0]] * l[kEdge[e][1]];
  return n;
}

Eigen::Matrix<double, 10, 3> shape_derivatives(const std::array<double, 3>& xi) {
  const double l[4] = {1.0 - xi[0] - xi[1] - xi[2], xi[0], xi[1], xi[2]};
  // dL_i / dxi_j
  const double dl[4][3] = {{-1, -1, -1}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  Eigen::Matrix<double, 10, 3> d;
  for (int j = 0; j < 3; ++j) {
    for (int i = 0; i < 4; ++i) d(i, j) = (4.0 * l[i] - 1.0) * dl[i][j];
    for (int e = 0; e < 6; ++e) {
      const int p = kEdge[e][0], r = kEdge[e][1];
      d(4 + e, j) = 4.0 * (dl[p][j] * l[r] + l[p] * dl[r][j]);
    }
  }
  return d;
}

GaussGeometry gauss_geometry(const Mesh& mesh, const Tet10& element, int q) {
  static const std::array<Eigen::Matrix<double, 10, 3>, 4> reference = {
      shape_derivatives(gauss_point(0)), shape_derivatives(gauss_point(1)),
      shape_derivatives(gauss_point(2)), shape_derivatives(gauss_point(3))};
  Eigen::Matrix<double, 10, 3> x;
  for (int a = 0; a < 10; ++a) x.row(a) = mesh.nodes[element[a]].transpose();
  const Eigen::Matrix3d jac = x.transpose() * reference[q];  // dx_i / dxi_j
  GaussGeometry g;
  g.det_j = jac.determinant();
  g.gradients = reference[q] * jac.inverse();
  return g;
}

}  // namespace micpdem::unitcell
