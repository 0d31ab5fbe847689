// Calibration pieces: parameter scales, the Latin hypercube, scaled level tables, the evaluation
// log (exact round trip of parameter values, cut-short rows), features and the objective.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>

#include "calibration/calibration_config.hpp"
#include "calibration/evaluation_scenario.hpp"
#include "calibration/features.hpp"
#include "calibration/optimiser.hpp"
#include "core/error.hpp"
#include "report/svg_plot.hpp"

using namespace micpdem;

namespace {

CalibrationPlan two_parameter_plan() {
  CalibrationPlan plan;
  FreeParameter a;
  a.name = "cohesion";
  a.keys = {"bonds.normal_cohesion"};
  a.lower = 1e4;
  a.upper = 1e6;
  a.scale = ParameterScale::kLog;
  FreeParameter b;
  b.name = "friction";
  b.keys = {"material.0.friction_angle_deg"};
  b.lower = 20;
  b.upper = 40;
  plan.parameters = {a, b};
  Target t;
  t.name = "peak";
  t.feature = "compression.peak_stress";
  t.value = 2e5;
  t.tolerance = 1e4;
  Target c;
  c.name = "curve";
  c.kind = TargetKind::kCurve;
  c.tolerance = 1;
  plan.targets = {t, c};
  return plan;
}

}  // namespace

TEST(Calibration, ParameterScalesRoundTrip) {
  const CalibrationPlan plan = two_parameter_plan();
  EXPECT_DOUBLE_EQ(parameter_value(plan.parameters[0], 0.5), 1e5);  // log: the geometric middle
  EXPECT_DOUBLE_EQ(parameter_value(plan.parameters[1], 0.5), 30.0);
  for (double u : {0.0, 0.13, 0.77, 1.0}) {
    for (const FreeParameter& p : plan.parameters) {
      EXPECT_NEAR(parameter_unit(p, parameter_value(p, u)), u, 1e-12);
    }
  }
}

TEST(Calibration, LatinHypercubeHasOnePointPerStratumAndIsReproducible) {
  const auto points = latin_hypercube(8, 3, 42);
  ASSERT_EQ(points.size(), 8u);
  for (std::size_t k = 0; k < 3; ++k) {
    std::set<int> strata;
    for (const auto& p : points) {
      ASSERT_GE(p[k], 0.0);
      ASSERT_LT(p[k], 1.0);
      strata.insert(static_cast<int>(p[k] * 8));
    }
    EXPECT_EQ(strata.size(), 8u) << "dimension " << k;
  }
  EXPECT_EQ(points, latin_hypercube(8, 3, 42));
  EXPECT_NE(points, latin_hypercube(8, 3, 43));
}

TEST(Calibration, ScaledTableMultipliesOnlyTheNamedColumns) {
  const std::string table =
      "# comment kept\ncementation_percent,normal_cohesion_pa,friction_angle_deg\n"
      "0,0.4e2,35\n100,2e6,44\n";
  const std::string scaled = scaled_table_text(table, {"normal_cohesion_pa"}, 2.5);
  EXPECT_EQ(scaled,
            "# comment kept\ncementation_percent,normal_cohesion_pa,friction_angle_deg\n"
            "0,100,35\n100,5000000,44\n");
  EXPECT_THROW(scaled_table_text(table, {"shear_cohesion_pa"}, 2.0), std::invalid_argument);
}

TEST(Calibration, EvaluationLogRoundTripsParametersExactly) {
  const CalibrationPlan plan = two_parameter_plan();
  PointEvaluation e;
  e.index = 3;
  e.phase = "local";
  e.parameters = {1.0 / 3.0 * 1e5, 29.999999999999996};
  e.ok = true;
  e.targets = {{2.1e5, 1234.5}, {0.75, 0.0}};
  e.objective = 0.1 / 3.0;
  e.seeds = {1, 2};
  e.wall_seconds = 1.25;
  PointEvaluation failed = e;
  failed.index = 4;
  failed.ok = false;
  failed.parameters = {2e4, 21};
  const auto dir = std::filesystem::temp_directory_path() / "micpdem_calibration_log_test";
  std::filesystem::create_directories(dir);
  const auto file = dir / "evaluations.csv";
  {
    std::ofstream out(file);
    out << "# comment\n" << evaluation_log_header(plan) << "\n";
    out << evaluation_log_row(plan, e) << "\n" << evaluation_log_row(plan, failed) << "\n";
    out << "5,local,1e5,3";  // cut short by a killed run: no newline, too few cells
  }
  const std::vector<PointEvaluation> read = read_evaluation_log(plan, file);
  ASSERT_EQ(read.size(), 2u);
  EXPECT_EQ(read[0].parameters, e.parameters);  // bit for bit
  EXPECT_EQ(read[0].objective, e.objective);
  EXPECT_EQ(read[0].targets[0].value, 2.1e5);
  EXPECT_EQ(read[0].targets[0].standard_error, 1234.5);
  EXPECT_EQ(read[0].seeds, (std::vector<std::int64_t>{1, 2}));
  EXPECT_TRUE(read[0].ok);
  EXPECT_FALSE(read[1].ok);
  EXPECT_EQ(read[1].parameters, failed.parameters);
  CalibrationPlan other = plan;
  other.parameters[1].name = "rolling";
  EXPECT_THROW(read_evaluation_log(other, file), InputError);
  std::filesystem::remove_all(dir);
}

TEST(Calibration, FeaturesInterpolateAndCombineSeeds) {
  std::vector<double> x = {0, 1, 2, 1.5, 3}, y = {0, 10, 20, 15, 30};
  rising_part(x, y);
  EXPECT_EQ(x, (std::vector<double>{0, 1, 2, 3}));
  EXPECT_DOUBLE_EQ(interpolate(x, y, 2.5), 25.0);
  EXPECT_DOUBLE_EQ(interpolate(x, y, 9.0), 30.0);  // past the end: the last value
  Target t;
  t.value = 10;
  t.tolerance = 2;
  const TargetResult r = combine_seeds(t, {{9.0}, {11.0}, {13.0}});
  EXPECT_DOUBLE_EQ(r.value, 11.0);
  EXPECT_NEAR(r.standard_error, 2.0 / std::sqrt(3.0), 1e-12);
  EXPECT_DOUBLE_EQ(target_misfit(t, r.value), 0.5);
  Target curve;
  curve.kind = TargetKind::kCurve;
  curve.tolerance = 0.5;
  curve.range_lower = 0;
  curve.range_upper = 1;
  curve.points = 3;
  curve.data_x = {0, 1};
  curve.data_y = {0, 2};
  // Model 1 above the line everywhere: RMS misfit 1 / 0.5 = 2 tolerances.
  EXPECT_DOUBLE_EQ(combine_seeds(curve, {{1, 2, 3}}).value, 2.0);
  CalibrationPlan plan;
  plan.targets = {t, curve};
  plan.targets[1].weight = 3;
  EXPECT_DOUBLE_EQ(objective(plan, {{11.0, 0}, {2.0, 0}}), (0.25 + 3 * 4.0) / 4.0);
}

TEST(Report, SvgPlotEscapesTextAndSkipsNonFinitePoints) {
  SvgPlot p;
  p.title = "a < b & c";
  p.series.push_back({"model", {0, 1, NAN, 2}, {0, 1, 5, 4}});
  const std::string svg = svg_plot(p);
  EXPECT_NE(svg.find("a &lt; b &amp; c"), std::string::npos);
  EXPECT_EQ(svg.find("nan"), std::string::npos);
  EXPECT_EQ(svg_plot(SvgPlot{}), "");
  EXPECT_EQ(nice_ticks(0, 1, 5), (std::vector<double>{0, 0.2, 0.4, 0.6000000000000001, 0.8, 1.0}));
}

TEST(Calibration, EvaluationScenarioSetsTiesScalesTablesAndSeeds) {
  CalibrationPlan plan;
  Experiment e;
  e.name = "ucs";
  e.base = toml::parse(R"(
[simulation]
seed = 3
[[material]]
name = "sand"
friction_angle_deg = 30.0
[bonds]
parameters = "table"
table = "TABLE"
)");
  const std::string table = std::string(MICPDEM_SOURCE_DIR) + "/data/cementation_bond_params.csv";
  e.base["bonds"].as_table()->insert_or_assign("table", table);
  plan.experiments = {e};
  FreeParameter friction;
  friction.name = "friction";
  friction.keys = {"material.sand.friction_angle_deg", "bonds.friction_angle_deg"};
  FreeParameter cohesion;
  cohesion.name = "cohesion";
  cohesion.table = TableMultiplier{"bonds.table", {"normal_cohesion_pa", "shear_cohesion_pa"}};
  plan.parameters = {friction, cohesion};
  const auto folder = std::filesystem::temp_directory_path() / "micpdem_calibration_scenario_test";
  std::filesystem::remove_all(folder);
  const toml::table t =
      evaluation_scenario(plan, 0, {25.0, 2.0}, std::int64_t{7}, folder, RunOutputs::kLean);
  EXPECT_EQ(t.at_path("material[0].friction_angle_deg").value<double>(), 25.0);
  EXPECT_EQ(t.at_path("bonds.friction_angle_deg").value<double>(), 25.0);  // the tie
  EXPECT_EQ(t.at_path("simulation.seed").value<std::int64_t>(), 7);
  EXPECT_EQ(t.at_path("output.particles_vtk").value<bool>(), false);
  const std::string scaled = *t.at_path("bonds.table").value<std::string>();
  EXPECT_EQ(std::filesystem::path(scaled).parent_path(), std::filesystem::absolute(folder));
  // Row 0 of the table: normal cohesion 0.4e2 Pa, shear 0.2e1 Pa, friction angle 35 deg.
  std::ifstream in(scaled);
  std::string line, first_row;
  while (std::getline(in, line)) {
    if (!line.empty() && line[0] != '#' && line.rfind("cementation_percent", 0) != 0) {
      first_row = line;
      break;
    }
  }
  EXPECT_EQ(first_row.substr(0, 14), "0,0,80,4,0.32,");
  std::filesystem::remove_all(folder);
}
