// Meshes shared by the unit-cell verification tests.
#pragma once
#include <array>
#include <functional>
#include <utility>

#include "unitcell/mesh.hpp"

namespace micpdem::unitcell::test_meshes {

// A bar of nz layers of height dz along z, each one width x width square prism cut into the six
// tetrahedra of Kuhn's triangulation (straight-edged tet10); layer k has region region_of(k).
inline Mesh prism_bar(double width, double dz, int nz, const std::function<int(int)>& region_of) {
  Mesh m;
  auto id = [](int i, int j, int k) { return i + 3 * (j + 3 * k); };  // half-spacing grid
  for (int k = 0; k <= 2 * nz; ++k) {
    for (int j = 0; j <= 2; ++j) {
      for (int i = 0; i <= 2; ++i) {
        m.nodes.emplace_back(0.5 * width * i, 0.5 * width * j, 0.5 * dz * k);
      }
    }
  }
  const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  const int edge[6][2] = {{0, 1}, {1, 2}, {2, 0}, {3, 0}, {3, 2}, {3, 1}};
  for (int layer = 0; layer < nz; ++layer) {
    for (const auto& p : perms) {
      std::array<std::array<int, 3>, 4> v{};
      v[0] = {0, 0, 2 * layer};
      for (int s = 0; s < 3; ++s) {
        v[s + 1] = v[s];
        v[s + 1][p[s]] += 2;
      }
      Vec3 x[4];
      for (int a = 0; a < 4; ++a) x[a] = m.nodes[id(v[a][0], v[a][1], v[a][2])];
      if ((x[1] - x[0]).cross(x[2] - x[0]).dot(x[3] - x[0]) < 0) std::swap(v[1], v[2]);
      Tet10 t;
      for (int a = 0; a < 4; ++a) t[a] = id(v[a][0], v[a][1], v[a][2]);
      for (int e = 0; e < 6; ++e) {
        const auto& p0 = v[edge[e][0]];
        const auto& p1 = v[edge[e][1]];
        t[4 + e] = id((p0[0] + p1[0]) / 2, (p0[1] + p1[1]) / 2, (p0[2] + p1[2]) / 2);
      }
      m.elements.push_back(t);
      m.region.push_back(region_of(layer));
    }
  }
  return m;
}

}  // namespace micpdem::unitcell::test_meshes
