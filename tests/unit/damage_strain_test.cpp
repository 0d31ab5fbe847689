// The grain-scale strain measure (best-fit local deformation gradient) must recover a prescribed
// homogeneous deformation exactly: F itself, E = (F^T F - I) / 2 and a zero non-affine residual.
#include <gtest/gtest.h>

#include "damage/grain_strain.hpp"
#include "damage_test_samples.hpp"

namespace micpdem {
namespace {

std::vector<Vec3> deform(const std::vector<Vec3>& x, const Mat3& F, const Vec3& shift) {
  std::vector<Vec3> out;
  for (const Vec3& p : x) out.push_back(F * p + shift);
  return out;
}

TEST(DamageStrain, RecoversAGeneralHomogeneousDeformationExactly) {
  const test::Sample s = test::cylinder_sample(0.006, 0.012, 0.0005, 0.00005, 3);
  ASSERT_GT(s.position.size(), 300u);
  const Neighbourhood h =
      make_neighbourhood(s.position.size(), pairs_within(s.position, s.radius, 1.5));
  Mat3 F;                  // stretch, shear and a rotation together: not symmetric
  F << 1.02, 0.03, -0.01,  //
      -0.015, 0.97, 0.02,  //
      0.01, 0.04, 1.05;
  const Vec3 shift(0.001, -0.002, 0.0005);
  const std::vector<GrainStrain> g = grain_strains(s.position, deform(s.position, F, shift), h);
  const Mat3 E = 0.5 * (F.transpose() * F - Mat3::Identity());
  std::size_t valid = 0;
  for (const GrainStrain& e : g) {
    if (!e.valid) continue;
    ++valid;
    EXPECT_LT((e.deformation_gradient - F).cwiseAbs().maxCoeff(), 1e-10);
    EXPECT_LT((e.green_lagrange - E).cwiseAbs().maxCoeff(), 1e-10);
    EXPECT_LT(e.nonaffine_residual, 1e-20);
  }
  // Every grain has neighbours in 3D in a lattice packing.
  EXPECT_EQ(valid, g.size());
}

TEST(DamageStrain, ARigidRotationHasNoStrain) {
  const test::Sample s = test::cylinder_sample(0.004, 0.008, 0.0005, 0.00005, 4);
  const Neighbourhood h =
      make_neighbourhood(s.position.size(), pairs_within(s.position, s.radius, 1.5));
  const Mat3 R = Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  for (const GrainStrain& e : grain_strains(s.position, deform(s.position, R, Vec3(1, 0, 0)), h)) {
    ASSERT_TRUE(e.valid);
    EXPECT_LT(e.green_lagrange.cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST(DamageStrain, NonAffineMotionShowsInTheResidual) {
  // One grain displaced by half a radius inside a homogeneously stretched sample: its own fit
  // and its neighbours' see a residual, the rest does not.
  const test::Sample s = test::cylinder_sample(0.004, 0.008, 0.0005, 0.00005, 5);
  const Neighbourhood h =
      make_neighbourhood(s.position.size(), pairs_within(s.position, s.radius, 1.5));
  std::vector<Vec3> x =
      deform(s.position, Mat3(Eigen::Vector3d(1.01, 1.01, 0.98).asDiagonal()), Vec3::Zero());
  x[s.position.size() / 2] += Vec3(0.00025, 0, 0);
  const std::vector<GrainStrain> g = grain_strains(s.position, x, h);
  EXPECT_GT(g[s.position.size() / 2].nonaffine_residual, 1e-3);
  std::size_t clean = 0;
  for (const GrainStrain& e : g) clean += e.nonaffine_residual < 1e-20;
  EXPECT_GT(clean, g.size() - 30);
}

TEST(DamageStrain, NeighboursInOnePlaneLeaveTheStrainUndetermined) {
  // A flat layer of grains: no neighbour out of the plane, so F is not determined along z.
  std::vector<Vec3> x;
  std::vector<double> r;
  for (int i = 0; i < 5; ++i) {
    for (int j = 0; j < 5; ++j) {
      x.emplace_back(0.001 * i, 0.001 * j, 0);
      r.push_back(0.0005);
    }
  }
  const Neighbourhood h = make_neighbourhood(x.size(), pairs_within(x, r, 1.5));
  for (const GrainStrain& e : grain_strains(x, x, h)) EXPECT_FALSE(e.valid);
}

TEST(DamageStrain, EquivalentStrainOfPureShear) {
  Mat3 E = Mat3::Zero();
  E(0, 1) = E(1, 0) = 0.01;  // sqrt(2/3 * 2 * 0.01^2)
  EXPECT_NEAR(equivalent_strain(E), std::sqrt(4.0 / 3.0) * 0.01, 1e-15);
  EXPECT_NEAR(equivalent_strain(0.02 * Mat3::Identity()), 0.0, 1e-15);  // volumetric only
}

TEST(DamageStrain, PairsWithinFindsExactlyTheCloseOnes) {
  const test::Sample s = test::cylinder_sample(0.003, 0.006, 0.0005, 0.0001, 6);
  const auto pairs = pairs_within(s.position, s.radius, 1.2);
  std::size_t brute = 0;
  for (std::size_t i = 0; i < s.position.size(); ++i) {
    for (std::size_t j = i + 1; j < s.position.size(); ++j) {
      brute += (s.position[i] - s.position[j]).norm() <= 1.2 * (s.radius[i] + s.radius[j]);
    }
  }
  EXPECT_EQ(pairs.size(), brute);
  EXPECT_GT(brute, 0u);
}

}  // namespace
}  // namespace micpdem
