// Unit cell building blocks against closed forms: tet10 shape functions, the level -> bridge
// radius mappings, the bridge volume, the return mapping's consistency.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>

#include "unitcell/element.hpp"
#include "unitcell/geometry.hpp"
#include "unitcell/material.hpp"
#include "unitcell/mesh.hpp"

using namespace micpdem::unitcell;

TEST(UnitCellElement, ShapeFunctionsAreKroneckerAndSumToOne) {
  const double corner[4][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  const int edge[6][2] = {{0, 1}, {1, 2}, {2, 0}, {3, 0}, {3, 2}, {3, 1}};
  std::array<std::array<double, 3>, 10> nodes;
  for (int i = 0; i < 4; ++i) nodes[i] = {corner[i][0], corner[i][1], corner[i][2]};
  for (int e = 0; e < 6; ++e) {
    for (int j = 0; j < 3; ++j) {
      nodes[4 + e][j] = 0.5 * (corner[edge[e][0]][j] + corner[edge[e][1]][j]);
    }
  }
  for (int a = 0; a < 10; ++a) {
    const auto n = shape_functions(nodes[a]);
    for (int b = 0; b < 10; ++b) EXPECT_NEAR(n[b], a == b ? 1.0 : 0.0, 1e-14);
  }
  const auto d = shape_derivatives({0.2, 0.3, 0.1});
  for (int j = 0; j < 3; ++j) EXPECT_NEAR(d.col(j).sum(), 0.0, 1e-14);
}

TEST(UnitCellGeometry, BridgeVolumeClosedForm) {
  // a = R, g = 0: the cylinder of radius R and height 2R minus two hemispheres: 2 pi R^3 / 3.
  EXPECT_NEAR(bridge_volume(1.0, 0.0, 1.0), 2.0 * M_PI / 3.0, 1e-12);
  // Small a: V = pi a^2 g + pi a^4 / (2R) + pi a^6 / (12 R^3) + ...
  EXPECT_NEAR(bridge_volume(1.0, 0.01, 0.05),
              M_PI * 0.0025 * 0.01 + M_PI * std::pow(0.05, 4) / 2 + M_PI * std::pow(0.05, 6) / 12,
              1e-10);
}

TEST(UnitCellGeometry, LevelMappingsFollowTheirDefinitions) {
  LevelMappingConfig c;
  c.max_bridge_radius_ratio = 1.0;
  c.mapping = LevelMapping::kRadiusFraction;
  EXPECT_DOUBLE_EQ(bridge_radius_ratio(60, c, 0.02), 0.6);
  // Pore volume, g -> 0: L = 3 a^2 - 2 + 2 (1 - a^2)^(3/2) (unitcell-notes 4.1 gives a = 0.701 at
  // 20 %).
  c.mapping = LevelMapping::kPoreVolume;
  const double a = bridge_radius_ratio(20, c, 1e-9);
  EXPECT_NEAR(3 * a * a - 2 + 2 * std::pow(1 - a * a, 1.5), 0.20, 1e-6);
  EXPECT_NEAR(a, 0.701, 1e-3);
  // Bridging fraction 30 %: the same cement volume as 30 % of the level.
  c.bridging_fraction = 0.3;
  EXPECT_NEAR(
      bridge_radius_ratio(100, c, 0.02),
      [&] {
        LevelMappingConfig d = c;
        d.bridging_fraction = 1.0;
        return bridge_radius_ratio(30, d, 0.02);
      }(),
      1e-12);
  // Dvorkin scheme 1: a = 2 [S / (3 n (1 - phi))]^(1/4), S = level x phi.
  c.mapping = LevelMapping::kDvorkinContact;
  c.bridging_fraction = 1.0;
  EXPECT_NEAR(bridge_radius_ratio(50, c, 0.02), 2 * std::pow(0.5 * 0.4 / (3 * 6 * 0.6), 0.25),
              1e-12);
  // Monotonic in the level, capped.
  c.max_bridge_radius_ratio = 0.97;
  for (auto m :
       {LevelMapping::kRadiusFraction, LevelMapping::kPoreVolume, LevelMapping::kDvorkinContact}) {
    c.mapping = m;
    double previous = 0;
    for (double level = 10; level <= 100; level += 10) {
      const double r = bridge_radius_ratio(level, c, 0.02);
      EXPECT_GE(r, previous);
      EXPECT_LE(r, 0.97);
      previous = r;
    }
  }
}

TEST(UnitCellMaterial, J2RankineEqualsRadialReturnWhereOnlyVonMisesYields) {
  // Deviatoric compression: Rankine stays inactive, so both models must give the same stress.
  MaterialParameters j2{MaterialModel::kJ2, 60e9, 0.3, 40e6, 4e6, 0, false};
  MaterialParameters both = j2;
  both.model = MaterialModel::kJ2Rankine;
  Vector6 strain;
  strain << -2e-3, -1e-3, -1.5e-3, 4e-4, -2e-4, 1e-4;
  PointState c, t1, t2;
  Matrix6 k1, k2;
  const Vector6 s1 = update_stress(j2, strain, c, t1, k1);
  const Vector6 s2 = update_stress(both, strain, c, t2, k2);
  ASSERT_TRUE(t1.plastic);
  ASSERT_TRUE(t2.plastic);
  EXPECT_LT((s1 - s2).norm(), 1e-6 * s1.norm());
  // The numerical tangent of the multi-surface return agrees with the analytic J2 one.
  EXPECT_LT((k1 - k2).norm(), 1e-4 * k1.norm());
  // Von Mises stress on the surface.
  const double mean = s1.head<3>().mean();
  Vector6 dev = s1;
  dev.head<3>().array() -= mean;
  const double q = std::sqrt(1.5 * (dev.head<3>().squaredNorm() + 2 * dev.tail<3>().squaredNorm()));
  EXPECT_NEAR(q, 40e6, 1e-3);
}

TEST(UnitCellMaterial, RankineCapsTheLargestPrincipalStress) {
  MaterialParameters m{MaterialModel::kJ2Rankine, 60e9, 0.3, 40e6, 4e6, 0, false};
  Vector6 strain;
  strain << 3e-4, 1e-4, -5e-5, 2e-4, 0, 0;
  PointState c, t;
  Matrix6 k;
  const Vector6 s = update_stress(m, strain, c, t, k);
  Eigen::Matrix3d tensor;
  tensor << s[0], s[3], s[5], s[3], s[1], s[4], s[5], s[4], s[2];
  const Eigen::Vector3d principal =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(tensor).eigenvalues();
  EXPECT_NEAR(principal.maxCoeff(), 4e6, 1e-3);
}

TEST(UnitCellMaterial, FullyCrackedPointCarriesNoTension) {
  // Past the ultimate tensile strain the strength is zero: any further stretch leaves no tensile
  // principal stress.
  MaterialParameters m{MaterialModel::kJ2Rankine, 60e9, 0.3, 40e6, 4e6, 0.35e-3, true};
  PointState cracked;
  cracked.tensile_plastic_strain = 1e-3;
  Vector6 strain;
  strain << 1e-4, -2e-5, 5e-4, 1e-5, 0, 3e-5;
  PointState t;
  Matrix6 k;
  const Vector6 s = update_stress(m, strain, cracked, t, k);
  Eigen::Matrix3d tensor;
  tensor << s[0], s[3], s[5], s[3], s[1], s[4], s[5], s[4], s[2];
  EXPECT_LT(Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(tensor).eigenvalues().maxCoeff(), 1e-3);
}
