// Mesh convergence of the unit cell (CTest label validation: minutes, not part of the default
// run). a = 0.6 R, R = 1 mm: normal and shear stiffness and the tensile peak on three meshes,
// from the default mesh of examples/unitcell/unitcell.toml down; each refinement must change
// them by less than 2 %. The numbers it prints are in docs/unitcell.md.
#include <gtest/gtest.h>

#include <cmath>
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
  // The criterion: each refinement changes the stiffnesses and the peak by less than 2 %.
  for (std::size_t i = 1; i < meshes.size(); ++i) {
    EXPECT_NEAR(kn[i], kn[i - 1], 0.02 * kn[i]) << "refinement " << i;
    EXPECT_NEAR(ks[i], ks[i - 1], 0.02 * ks[i]) << "refinement " << i;
    EXPECT_NEAR(peak[i], peak[i - 1], 0.02 * peak[i]) << "refinement " << i;
  }
  // And it converges: the second refinement changes k_s less than the first.
  EXPECT_LT(std::abs(ks[2] - ks[1]), std::abs(ks[1] - ks[0]));
  // The default mesh against the finest: k_n and the peak within 2 % (k_s is 2.5 % low, in
  // docs/unitcell.md).
  EXPECT_NEAR(kn[0], kn[2], 0.02 * kn[2]);
  EXPECT_NEAR(peak[0], peak[2], 0.02 * peak[2]);
}
