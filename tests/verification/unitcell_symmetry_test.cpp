// Symmetries of the elastic unit cell that any correct model must show: tension and compression
// stiffness equal, shear response odd in the displacement and the same along x and y (the cell is
// axisymmetric up to the mesh), rigid-body motion of both grains free of force.
#include <gtest/gtest.h>

#include "unitcell/fe_model.hpp"
#include "unitcell/load_cases.hpp"

using namespace micpdem::unitcell;
using micpdem::Vec3;

namespace {
const MeshSizes kCoarse{0.5, 0.004, 2.0, 0.15, 1.0};
const MaterialParameters kGrainElastic{MaterialModel::kElastic, 70e9, 0.3};
const MaterialParameters kCementElastic{MaterialModel::kElastic, 60e9, 0.3};

// Reaction on grain 2 for one prescribed DOF value (the others held, U_z free unless axial).
Eigen::Matrix<double, 6, 1> respond(const UnitCell& cell, int dof, double value, bool free_z) {
  FeModel model(cell.mesh, {kGrainElastic, kGrainElastic, kCementElastic});
  model.set_tolerance(1e-11);
  model.add_rigid_body(cell.coupled_nodes[0], Vec3::Zero());
  const int b = model.add_rigid_body(cell.coupled_nodes[1], Vec3::Zero());
  if (free_z) model.set_rigid_dof_free(b, 2);
  model.set_rigid_dof_target(b, dof, value);
  EXPECT_TRUE(model.solve());
  return model.rigid_body_reaction(b);
}
}  // namespace

TEST(UnitCellSymmetry, TensionAndCompressionStiffnessEqual) {
  const UnitCell cell = make_unit_cell({1e-3, 0.02, 0.6}, kCoarse, 0.3);
  const double kt = respond(cell, 2, 1e-8, false)[2] / 1e-8;
  const double kc = respond(cell, 2, -1e-8, false)[2] / -1e-8;
  EXPECT_NEAR(kt, kc, 1e-9 * kt);
  EXPECT_GT(kt, 0);
}

TEST(UnitCellSymmetry, ShearIsOddAndTheSameAlongXAndY) {
  const UnitCell cell = make_unit_cell({1e-3, 0.02, 0.6}, kCoarse, 0.3);
  const auto plus = respond(cell, 0, 1e-8, true);
  const auto minus = respond(cell, 0, -1e-8, true);
  const auto along_y = respond(cell, 1, 1e-8, true);
  EXPECT_NEAR(plus[0], -minus[0], 1e-9 * plus[0]);
  // Unstructured coarse mesh: x and y agree to the discretisation (measured 1.3 %).
  EXPECT_NEAR(along_y[1], plus[0], 0.02 * plus[0]);
  // Held at zero normal force, with the rotations held: the moment about the contact point is
  // small against F_s R (it vanishes by antisymmetry in the continuum).
  EXPECT_LT(std::abs(plus[4]), 0.02 * plus[0] * 1e-3);
}

TEST(UnitCellSymmetry, RigidMotionOfBothGrainsIsForceFree) {
  const UnitCell cell = make_unit_cell({1e-3, 0.02, 0.6}, kCoarse, 0.3);
  FeModel model(cell.mesh, {kGrainElastic, kGrainElastic, kCementElastic});
  const int b1 = model.add_rigid_body(cell.coupled_nodes[0], Vec3::Zero());
  const int b2 = model.add_rigid_body(cell.coupled_nodes[1], Vec3::Zero());
  const double motion[6] = {1e-7, -2e-7, 3e-7, 1e-5, 2e-5, -1e-5};
  for (int k = 0; k < 6; ++k) {
    model.set_rigid_dof_target(b1, k, motion[k]);
    model.set_rigid_dof_target(b2, k, motion[k]);
  }
  ASSERT_TRUE(model.solve());
  // Against the force of the same translation applied to one grain only (~1 N).
  for (int k = 0; k < 3; ++k) EXPECT_LT(std::abs(model.rigid_body_reaction(b2)[k]), 1e-6);
}

TEST(UnitCellScaling, ModulusPerRadiusDoesNotDependOnTheGrainRadius) {
  // Geometric similarity: k_n ~ E R, so the table's elastic_modulus_pa = k_n / R is the same for
  // R = 1 mm and R = 0.2125 mm (and the cohesions F / R^2 likewise, F ~ sigma R^2).
  double modulus[2];
  const double radius[2] = {1e-3, 2.125e-4};
  for (int i = 0; i < 2; ++i) {
    const UnitCell cell = make_unit_cell({radius[i], 0.02, 0.4}, kCoarse, 0.3);
    modulus[i] = respond(cell, 2, 1e-5 * radius[i], false)[2] / (1e-5 * radius[i]) / radius[i];
  }
  EXPECT_NEAR(modulus[1], modulus[0], 1e-6 * modulus[0]);
}
