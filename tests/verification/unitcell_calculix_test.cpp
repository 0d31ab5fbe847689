// An independent reference: the same unit-cell mesh and boundary conditions solved by CalculiX
// (Debian calculix-ccx, installed by scripts/install-deps.sh; the test fails if it is missing).
// Grain 1's cap is fixed and grain 2's cap translated along the axis (nodal displacement control,
// which CalculiX takes as plain *BOUNDARY lines).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>

#include "unitcell/calculix.hpp"
#include "unitcell/fe_model.hpp"
#include "unitcell/load_cases.hpp"

using namespace micpdem::unitcell;

namespace {

struct Comparison {
  std::vector<double> ours, reference;
};

Comparison axial_pull(const UnitCell& cell, const std::vector<MaterialParameters>& materials,
                      double final_displacement, int increments, const std::string& name) {
  Comparison out;
  FeModel model(cell.mesh, materials);
  model.set_tolerance(1e-11);
  CalculixProblem ccx;
  ccx.mesh = &cell.mesh;
  ccx.region_materials = materials;
  ccx.increments = increments;
  ccx.output_nodes = cell.coupled_nodes[1];
  for (int g = 0; g < 2; ++g) {
    for (int n : cell.coupled_nodes[g]) {
      for (int c = 0; c < 3; ++c) {
        ccx.constraints.push_back({n, c, (g == 1 && c == 2) ? final_displacement : 0.0});
      }
    }
  }
  for (int i = 1; i <= increments; ++i) {
    const double u = final_displacement * i / increments;
    for (int g = 0; g < 2; ++g) {
      for (int n : cell.coupled_nodes[g]) {
        for (int c = 0; c < 3; ++c) model.set_node_target(n, c, (g == 1 && c == 2) ? u : 0.0);
      }
    }
    EXPECT_TRUE(model.solve());
    out.ours.push_back(model.nodal_reaction_sum(cell.coupled_nodes[1], 2));
  }
  const auto folder = std::filesystem::temp_directory_path() /
                      ("micpdem_unitcell_ccx_" + name + "_" + std::to_string(::getpid()));
  write_calculix_deck(ccx, folder);
  const auto totals = run_calculix(folder);
  EXPECT_TRUE(totals.has_value()) << "ccx (calculix-ccx) missing or failed in " << folder;
  if (totals) {
    for (const auto& f : *totals) out.reference.push_back(f.z());
  }
  if (totals) std::filesystem::remove_all(folder);  // kept for inspection on failure
  return out;
}

const MeshSizes kCoarse{0.5, 0.004, 2.0, 0.15, 1.0};

}  // namespace

TEST(UnitCellCalculix, ElasticReactionAgrees) {
  const UnitCell cell = make_unit_cell({1e-3, 0.02, 0.6}, kCoarse, 0.3);
  const MaterialParameters grain{MaterialModel::kElastic, 70e9, 0.3};
  const MaterialParameters cement{MaterialModel::kElastic, 60e9, 0.3};
  const Comparison c = axial_pull(cell, {grain, grain, cement}, 1e-7, 1, "elastic");
  ASSERT_EQ(c.reference.size(), 1u);
  EXPECT_NEAR(c.ours[0], c.reference[0], 1e-4 * std::abs(c.reference[0]));
  std::printf("micpdem %.9g N, CalculiX %.9g N, relative difference %.2g\n", c.ours[0],
              c.reference[0], c.ours[0] / c.reference[0] - 1);
}

TEST(UnitCellCalculix, VonMisesCompressionCurveAgrees) {
  const UnitCell cell = make_unit_cell({1e-3, 0.02, 0.6}, kCoarse, 0.3);
  const MaterialParameters grain{MaterialModel::kElastic, 70e9, 0.3};
  const MaterialParameters cement{MaterialModel::kJ2, 60e9, 0.3, 40e6, 4e6, 0, false};
  // To 2 um: well past the first yield (about 0.6 um at a = 0.6 R).
  const Comparison c = axial_pull(cell, {grain, grain, cement}, -2e-6, 5, "j2");
  ASSERT_EQ(c.reference.size(), 5u);
  for (std::size_t i = 0; i < 5; ++i) {
    EXPECT_NEAR(c.ours[i], c.reference[i], 1e-4 * std::abs(c.reference[i])) << "increment " << i;
  }
  // Plasticity did act: the last secant is clearly below the first.
  EXPECT_LT(std::abs(c.reference[4]) / 5.0, 0.98 * std::abs(c.reference[0]));
  for (std::size_t i = 0; i < 5; ++i) {
    std::printf("increment %zu: micpdem %.9g N, CalculiX %.9g N, relative difference %.2g\n", i,
                c.ours[i], c.reference[i], c.ours[i] / c.reference[i] - 1);
  }
}

TEST(UnitCellCalculix, FullWidthBridgeOfGrainMaterialAgrees) {
  // The widest bridge (a = 0.97 R, the 100 % level) with the cement given the grains' properties:
  // a homogeneous dumbbell, the most curved and cusped mesh of the cell.
  const UnitCell cell = make_unit_cell({1e-3, 0.02, 0.97}, kCoarse, 0.3);
  ASSERT_GT(cell.mesh.min_jacobian_ratio, 0.0);
  const MaterialParameters grain{MaterialModel::kElastic, 70e9, 0.3};
  const Comparison c = axial_pull(cell, {grain, grain, grain}, 1e-7, 1, "full");
  ASSERT_EQ(c.reference.size(), 1u);
  EXPECT_NEAR(c.ours[0], c.reference[0], 1e-4 * std::abs(c.reference[0]));
  std::printf("micpdem %.9g N, CalculiX %.9g N, relative difference %.2g\n", c.ours[0],
              c.reference[0], c.ours[0] / c.reference[0] - 1);
}
