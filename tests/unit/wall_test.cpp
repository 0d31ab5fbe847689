// Closest-point queries of the three wall shapes.
#include "walls/wall.hpp"

#include <gtest/gtest.h>

using namespace micpdem;

TEST(WallGeometry, PlaneIsOneSidedAndSigned) {
  Wall w;
  w.shape = WallShape::kPlane;
  w.origin = Vec3(0, 0, 1);
  w.normal = Vec3(0, 0, 1);
  Vec3 n;
  double d;
  ASSERT_TRUE(w.closest(Vec3(5, -3, 1.5), 1.0, n, d));
  EXPECT_DOUBLE_EQ(d, 0.5);
  EXPECT_EQ(n, Vec3(0, 0, 1));
  ASSERT_TRUE(w.closest(Vec3(0, 0, 0.9), 1.0, n, d));  // centre behind: pushed back out
  EXPECT_NEAR(d, -0.1, 1e-15);
  EXPECT_FALSE(w.closest(Vec3(0, 0, 2.5), 1.0, n, d));
  EXPECT_FALSE(w.closest(Vec3(0, 0, -0.5), 1.0, n, d));  // more than a radius behind: not ours
}

TEST(WallGeometry, PlateFaceEdgeAndBack) {
  Wall w;
  w.shape = WallShape::kPlate;
  w.origin = Vec3::Zero();
  w.normal = Vec3::UnitZ();
  w.axis_u = Vec3::UnitX();
  w.axis_v = Vec3::UnitY();
  w.half_extent_u = 1.0;
  w.half_extent_v = 2.0;
  Vec3 n;
  double d;
  ASSERT_TRUE(w.closest(Vec3(0.5, 1.5, 0.3), 0.5, n, d));  // over the face
  EXPECT_NEAR(d, 0.3, 1e-15);
  EXPECT_EQ(n, Vec3::UnitZ());
  ASSERT_TRUE(w.closest(Vec3(1.3, 0, 0.4), 0.6, n, d));  // beside the edge: distance to the rim
  EXPECT_NEAR(d, 0.5, 1e-15);
  EXPECT_NEAR(n.x(), 0.6, 1e-15);
  EXPECT_NEAR(n.z(), 0.8, 1e-15);
  EXPECT_FALSE(w.closest(Vec3(1.3, 0, 0.7), 0.6, n, d));  // out of reach of the rim
  // A thin two-sided sheet: from behind, the back face and the rim, continuous round the edge.
  ASSERT_TRUE(w.closest(Vec3(0, 0, -0.1), 0.6, n, d));
  EXPECT_NEAR(d, 0.1, 1e-15);
  EXPECT_EQ(n, -Vec3::UnitZ());
  ASSERT_TRUE(w.closest(Vec3(1.3, 0, -0.4), 0.6, n, d));
  EXPECT_NEAR(d, 0.5, 1e-15);
  EXPECT_NEAR(n.z(), -0.8, 1e-15);
  double d_above, d_below;
  ASSERT_TRUE(w.closest(Vec3(1.2, 0, 1e-9), 0.6, n, d_above));
  ASSERT_TRUE(w.closest(Vec3(1.2, 0, -1e-9), 0.6, n, d_below));
  EXPECT_NEAR(d_above, d_below, 1e-12);
}

TEST(WallGeometry, CylinderInsideAndRim) {
  Wall w;
  w.shape = WallShape::kCylinder;
  w.origin = Vec3(1, 1, 0);
  w.normal = Vec3::UnitZ();  // axis
  w.radius = 2.0;
  w.height = 3.0;
  Vec3 n;
  double d;
  ASSERT_TRUE(w.closest(Vec3(2.5, 1, 1), 1.0, n, d));  // 1.5 from the axis, 0.5 from the wall
  EXPECT_NEAR(d, 0.5, 1e-15);
  EXPECT_NEAR(n.x(), -1.0, 1e-15);  // towards the axis
  EXPECT_FALSE(w.closest(Vec3(1.5, 1, 1), 1.0, n, d));
  // A thin shell: a grain outside touches its outer face.
  ASSERT_TRUE(w.closest(Vec3(3.5, 1, 1), 1.0, n, d));
  EXPECT_NEAR(d, 0.5, 1e-15);
  EXPECT_NEAR(n.x(), 1.0, 1e-15);
  EXPECT_FALSE(w.closest(Vec3(1, 1, 1), 1.0, n, d));  // on the axis
  // Below the open bottom end, next to the rim: contact with the rim circle.
  ASSERT_TRUE(w.closest(Vec3(2.7, 1, -0.4), 1.0, n, d));
  EXPECT_NEAR(d, 0.5, 1e-12);
  EXPECT_NEAR(n.x(), -0.6, 1e-12);
  EXPECT_NEAR(n.z(), -0.8, 1e-12);
  // Just inside and just outside the radius, below the end: the same rim distance (no jump).
  double d_in, d_out;
  ASSERT_TRUE(w.closest(Vec3(3 - 1e-9, 1, -0.3), 1.0, n, d_in));
  ASSERT_TRUE(w.closest(Vec3(3 + 1e-9, 1, -0.3), 1.0, n, d_out));
  EXPECT_NEAR(d_in, d_out, 1e-8);
}
