// Mesh convergence of the unit cell (CTest label validation: minutes, not part of the default
// run). a = 0.6 R, R = 1 mm: normal and shear stiffness and the tensile peak on three meshes,
// from the default mesh of examples/unitcell/unitcell.toml down; the two finer ones must agree
// within 2 %. The numbers it prints are in docs/unitcell.md.
#include <gtest/gtest.h>

#include <cstdio>

#include "unitcell/load_cases.hpp"

using namespace micpdem::unitcell;

TEST(UnitCellValidation, MeshConvergenceOfStiffnessAndPeak) {
  const MaterialParameters grain{MaterialModel::kElastic, 70e9, 0.3};
  const MaterialParameters cement{MaterialModel::kJ2Rankine, 60e9, 0.3, 40e6, 4e6, 0, false};
  const std::vector<MeshSizes> meshes = {
      {0.4, 0.004, 2.0, 0.1, 1.0}, {0.3, 0.004, 1.0, 0.07, 0.7}, {0.25, 0.004, 0.7, 0.05, 0.5}};
  LoadCaseOptions o;
  o.steps = 6;
  o.final_multiple = 2.5;
  std::vector<double> kn, ks, peak;
  for (const MeshSizes& m : meshes) {
    const UnitCell cell = make_unit_cell({1e-3, 0.02, 0.6}, m, kDefaultCouplingOffsetRatio);
    const LoadCaseResult t = run_load_case(cell, {grain, grain, cement}, LoadCase::kTension, o);
    LoadCaseOptions elastic = o;
    elastic.steps = 2;
    const LoadCaseResult s = run_load_case(cell, {grain, grain, cement}, LoadCase::kShear, elastic);
    kn.push_back(t.stiffness);
    ks.push_back(s.stiffness);
    peak.push_back(t.peak);
    std::printf("neck_factor %.2f: %d free DOFs, k_n %.6g N/m, k_s %.6g N/m, tension peak %.6g N\n",
                m.neck_factor, t.free_dofs, t.stiffness, s.stiffness, t.peak);
  }
  EXPECT_NEAR(kn[2], kn[1], 0.02 * kn[2]);
  EXPECT_NEAR(ks[2], ks[1], 0.02 * ks[2]);
  EXPECT_NEAR(peak[2], peak[1], 0.02 * peak[2]);
  EXPECT_NEAR(kn[0], kn[2], 0.02 * kn[2]);  // the default mesh is within 2 % too
  EXPECT_NEAR(ks[0], ks[2], 0.02 * ks[2]);
  EXPECT_NEAR(peak[0], peak[2], 0.02 * peak[2]);
}
