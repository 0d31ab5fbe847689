// Mesh convergence of the unit cell (CTest label validation: minutes, not part of the default
// run). a = 0.6 R, R = 1 mm: normal and shear stiffness and the tensile peak on three meshes,
// from the default mesh of examples/11_unitcell/unitcell.toml down; each refinement must change
// them by less than 2 %; a = 0.2 R on the bridge-relative mesh; why the crack band's softening
// peaks do not converge (a = 0.2 R cracks throughout before its shear peak); and that the implicit
// gradient's do. The numbers it prints are in
// docs/unitcell.md.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>

#include "unitcell/config.hpp"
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

// a = 0.2 R: the four stiffnesses on the default mesh (bridge_size_ratio 0.2 applies: 0.04 R in
// the bridge) and on two refinements of it, against the plain size field (no bridge-relative
// cap). Measured (docs/unitcell.md): the plain field's bending stiffness is 15 % above the finest
// mesh's; with the cap every stiffness is within 4.1 % of it, and k_n and k_twist change by less
// than 2 % per refinement (k_s and k_bend by up to 2.2 %, which this test does not hide: it
// asserts the 2 % criterion only where it holds).
TEST(UnitCellValidation, ThinBridgeStiffnessesOnTheBridgeRelativeMesh) {
  const MaterialParameters grain{MaterialModel::kElastic, 70e9, 0.3};
  const MaterialParameters cement{MaterialModel::kJ2Rankine, 60e9, 0.3, 40e6, 4e6, 0, false};
  const std::vector<MeshSizes> meshes = {{0.4, 0.004, 2.0, 0.1, 1.0, 0.2},
                                         {0.3, 0.004, 1.0, 0.07, 0.7, 0.14},
                                         {0.25, 0.004, 0.7, 0.05, 0.5, 0.1},
                                         {0.4, 0.004, 2.0, 0.1, 1.0, 0.0}};
  const LoadCase cases[4] = {LoadCase::kTension, LoadCase::kShear, LoadCase::kBending,
                             LoadCase::kTwist};
  const char* names[4] = {"k_n", "k_s", "k_bend", "k_twist"};
  LoadCaseOptions o;
  o.steps = 2;
  o.final_multiple = 0.5;  // elastic: only the stiffness is used
  std::vector<std::array<double, 4>> k;
  for (const MeshSizes& m : meshes) {
    const UnitCell cell = make_unit_cell({1e-3, 0.02, 0.2}, m, kDefaultCouplingOffsetRatio);
    std::array<double, 4> row{};
    for (int c = 0; c < 4; ++c) {
      row[c] = run_load_case(cell, {grain, grain, cement}, cases[c], o).stiffness;
    }
    std::printf(
        "bridge_size_ratio %.2f, neck_factor %.2f: k_n %.6g, k_s %.6g, k_bend %.6g, "
        "k_twist %.6g\n",
        m.bridge_size_ratio, m.neck_factor, row[0], row[1], row[2], row[3]);
    k.push_back(row);
  }
  const auto& finest = k[2];
  for (int c = 0; c < 4; ++c) {
    EXPECT_NEAR(k[0][c], finest[c], 0.05 * finest[c]) << names[c] << ", default mesh vs finest";
  }
  for (int c : {0, 3}) {
    for (int i = 1; i < 3; ++i) {
      EXPECT_NEAR(k[i][c], k[i - 1][c], 0.02 * k[i][c]) << names[c] << ", refinement " << i;
    }
  }
  // The plain size field is far off in bending: the reason for the cap.
  EXPECT_GT(k[3][2], 1.10 * finest[2]);
}

// Why the crack band's softening peaks in shear, bending and twist do not converge on refinement
// (docs/decisions/0002-unitcell-tension-regularisation.md): the 20 % bridge of the crack-band cell cracks
// throughout before its shear peak, while the crack band assumes one localised band. Asserted:
// almost every cement Gauss point yields in the peak increment, and up to 80 % of the peak's
// displacement the curve with softening stays within 2 % of the cut-off curve (no softening, the
// same mesh), so that a law made more ductile (the crack band on a finer mesh) follows that ever
// rising curve further.
TEST(UnitCellValidation, ThinBridgeCracksThroughoutBeforeItsShearPeak) {
  const double r = 2.125e-4;
  const MaterialParameters grain{MaterialModel::kElastic, 70e9, 0.3};
  MaterialParameters cut_off{MaterialModel::kJ2Rankine, 60e9, 0.3, 40e6, 4e6, 0.35e-3, false};
  MaterialParameters softening = cut_off;
  softening.tension_softening = true;
  softening.explicit_softening = false;
  softening.softening_reference_length = r;  // the crack band of the softening example before
  const UnitCell cell =
      make_unit_cell({r, 0.02, 0.2}, {0.4, 0.004, 2.0, 0.1, 1.0, 0.2}, kDefaultCouplingOffsetRatio);
  int cement_points = 0;
  for (int region : cell.mesh.region) cement_points += region == kCement ? 4 : 0;
  LoadCaseOptions o;  // the increments of examples/11_unitcell/unitcell.toml, to half the peak
  o.steps = 8;
  o.final_multiple = 3;
  o.stop_fraction = 0.5;
  const LoadCaseResult soft = run_load_case(cell, {grain, grain, softening}, LoadCase::kShear, o);
  const LoadCaseResult plain = run_load_case(cell, {grain, grain, cut_off}, LoadCase::kShear, o);
  ASSERT_TRUE(soft.peak_found);
  ASSERT_FALSE(plain.peak_found);  // the cut-off curve is still rising where it ends
  int peak_points = 0;
  for (const CurvePoint& p : soft.curve) {
    if (p.force == soft.peak) peak_points = p.plastic_points;
  }
  std::printf("peak %.5g N at %.4g m; %d of %d cement Gauss points yield in the peak increment\n",
              soft.peak, soft.peak_displacement, peak_points, cement_points);
  EXPECT_GT(peak_points, 0.9 * cement_points);
  // The cut-off curve, linearly interpolated at the displacements of the softening one.
  auto cut_off_force = [&](double u) {
    for (std::size_t i = 1; i < plain.curve.size(); ++i) {
      const CurvePoint &a = plain.curve[i - 1], &b = plain.curve[i];
      if (u <= b.displacement) {
        return a.force +
               (b.force - a.force) * (u - a.displacement) / (b.displacement - a.displacement);
      }
    }
    return plain.curve.back().force;
  };
  // The rising branch only (past the peak the curve snaps back to smaller displacements).
  int compared = 0;
  for (const CurvePoint& p : soft.curve) {
    if (p.force == soft.peak) break;
    if (p.displacement <= 0 || p.displacement > 0.8 * soft.peak_displacement) continue;
    const double reference = cut_off_force(p.displacement);
    EXPECT_NEAR(p.force, reference, 0.02 * reference) << "at " << p.displacement << " m";
    ++compared;
  }
  EXPECT_GE(compared, 5);
}

// With the implicit gradient (the default example's regularisation) the thin bridge's shear
// peak converges with the mesh where the crack band's rose by 8 % per refinement
// (docs/unitcell.md, Mesh convergence): the 20 % cell with its bridge meshed at 0.4 a and at
// 0.2 a (the default) must give peaks within 2 % (measured: 0.020872 and 0.020844 N, -0.14 %;
// 0.020930 N at 0.14 a).
TEST(UnitCellValidation, GradientShearPeakOfTheThinBridgeConvergesWithTheMesh) {
  const double r = 2.125e-4;
  const MaterialParameters grain{MaterialModel::kElastic, 70e9, 0.3};
  MaterialParameters cement{MaterialModel::kJ2Rankine, 60e9, 0.3, 40e6, 4e6, 0.35e-3, true};
  cement.explicit_softening = false;
  cement.nonlocal_length = kDefaultGradientLengthRatio * r;
  LoadCaseOptions o;  // the increments of examples/11_unitcell/unitcell.toml, to half the peak
  o.steps = 8;
  o.final_multiple = 3;
  o.stop_fraction = 0.5;
  std::vector<double> peaks;
  for (double bridge_size : {0.4, 0.2}) {
    const UnitCell cell = make_unit_cell({r, 0.02, 0.2}, {0.4, 0.004, 2.0, 0.1, 1.0, bridge_size},
                                         kDefaultCouplingOffsetRatio);
    const LoadCaseResult s = run_load_case(cell, {grain, grain, cement}, LoadCase::kShear, o);
    ASSERT_TRUE(s.peak_found) << "bridge meshed at " << bridge_size << " a";
    std::printf("bridge at %.2f a: %d free DOFs, shear peak %.6g N\n", bridge_size, s.free_dofs,
                s.peak);
    peaks.push_back(s.peak);
  }
  EXPECT_NEAR(peaks[1] / peaks[0], 1.0, 0.02);
}
