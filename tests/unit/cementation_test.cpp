// Level tables, graded models and the random assignment of levels to grains.
#include "bonds/cementation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>

#include "core/error.hpp"
#include "io/build.hpp"

using namespace micpdem;

namespace {
const std::filesystem::path kData = std::filesystem::path(MICPDEM_SOURCE_DIR) / "data";

std::filesystem::path write_temp(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / ("micpdem_cementation_" + name);
  std::ofstream(path) << text;
  return path;
}

void expect_table_error(const std::string& text, std::initializer_list<std::string> fragments) {
  const auto path = write_temp("bad.csv", text);
  try {
    BondTable::read_csv(path);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    EXPECT_NE(message.find(path.string()), std::string::npos) << message;
    for (const auto& f : fragments) EXPECT_NE(message.find(f), std::string::npos) << message;
  }
  std::filesystem::remove(path);
}

const std::string kHeader =
    "cementation_percent,treatment_days,normal_cohesion_pa,shear_cohesion_pa,sliding_friction_"
    "coeff,"
    "friction_angle_deg,elastic_modulus_pa,normal_stiffness_n_per_m,shear_stiffness_n_per_m,"
    "rolling_resistance_coeff\n";
}  // namespace

TEST(BondTable, ReadsThePublishedTable) {
  const BondTable t = BondTable::read_csv(kData / "cementation_bond_params.csv");
  ASSERT_EQ(t.rows().size(), 6u);
  EXPECT_EQ(t.min_level(), 0.0);
  EXPECT_EQ(t.max_level(), 88.0);
  const BondTableRow r = t.at(55, LevelInterpolation::kLinear);
  EXPECT_DOUBLE_EQ(r.normal_cohesion, 9e4);
  EXPECT_DOUBLE_EQ(r.elastic_modulus, 3.4e7);
  EXPECT_NEAR(r.stiffness_ratio, 0.4, 1e-12);  // 2.4e5 / 6e5
  EXPECT_DOUBLE_EQ(r.rolling_resistance, 0.018);
}

TEST(BondTable, InterpolatesBetweenLevelsAndClampsOutside) {
  const BondTable t = BondTable::read_csv(kData / "cementation_bond_params.csv");
  const BondTableRow lin = t.at(27.5, LevelInterpolation::kLinear);  // halfway between 20 and 35
  EXPECT_NEAR(lin.normal_cohesion, 0.5 * (1.3e3 + 1.9e3), 1e-9);
  EXPECT_NEAR(lin.sliding_friction_coeff, 0.5 * (0.39 + 0.43), 1e-12);
  const BondTableRow log = t.at(27.5, LevelInterpolation::kLogarithmic);
  EXPECT_NEAR(log.normal_cohesion, std::sqrt(1.3e3 * 1.9e3), 1e-9);
  EXPECT_DOUBLE_EQ(t.at(100, LevelInterpolation::kLinear).normal_cohesion, 3e7);  // last row
}

TEST(BondTable, BadTablesGiveOneLineErrors) {
  expect_table_error(kHeader +
                         "20,12,1.3e3,0.9e2,0.39,36,1.6e7,6e4,2.4e4,0.011\n"
                         "10,21,1.9e3,2.1e2,0.43,38.2,2.5e7,2e5,8e4,0.013\n",
                     {":3", "cementation_percent", "increase"});
  expect_table_error("cementation_percent,normal_cohesion_pa\n20,1.3e3\n",
                     {"missing column", "shear_cohesion_pa"});
  expect_table_error(kHeader + "20,12,-1.3e3,0.9e2,0.39,36,1.6e7,6e4,2.4e4,0.011\n",
                     {"normal_cohesion_pa", "-1300", ">= 0"});
  expect_table_error(kHeader + "20,12,abc,0.9e2,0.39,36,1.6e7,6e4,2.4e4,0.011\n",
                     {"normal_cohesion_pa", "abc"});
}

TEST(GradedModel, ReadsModelSix) {
  const auto groups = read_graded_model(kData / "graded_cementation_models.csv", 6);
  ASSERT_EQ(groups.size(), 5u);
  const double expected[5] = {100, 80, 60, 40, 20};
  for (int g = 0; g < 5; ++g) {
    EXPECT_DOUBLE_EQ(groups[g].fraction, 0.2);
    EXPECT_DOUBLE_EQ(groups[g].level, expected[g]);
  }
  EXPECT_THROW(read_graded_model(kData / "graded_cementation_models.csv", 12), InputError);
}

TEST(GradedModel, AssignmentReproducesGroupFractionsExactly) {
  const auto groups = read_graded_model(kData / "graded_cementation_models.csv", 6);
  for (std::size_t n : {10000u, 10003u, 7u}) {
    const std::vector<double> levels = assign_grain_levels(n, groups, 0.0, 42);
    std::map<double, std::size_t> count;
    for (double l : levels) ++count[l];
    std::size_t total = 0;
    for (const auto& [level, c] : count) {
      // Largest-remainder rounding: each group within one grain of 20 %, all grains assigned.
      EXPECT_LE(std::abs(static_cast<double>(c) - 0.2 * static_cast<double>(n)), 1.0) << level;
      total += c;
    }
    EXPECT_EQ(total, n);
    if (n == 10000) {
      for (const auto& [level, c] : count) EXPECT_EQ(c, 2000u) << level;
    }
  }
  // Same seed, same assignment; another seed, another one.
  EXPECT_EQ(assign_grain_levels(1000, groups, 0, 1), assign_grain_levels(1000, groups, 0, 1));
  EXPECT_NE(assign_grain_levels(1000, groups, 0, 1), assign_grain_levels(1000, groups, 0, 2));
}

TEST(GradedModel, BinaryFractionLeavesTheRestAtTheRestLevel) {
  const std::vector<double> levels = assign_grain_levels(1000, {{0.3, 70.0}}, 0.0, 5);
  std::size_t cemented = 0;
  for (double l : levels) cemented += l == 70.0;
  EXPECT_EQ(cemented, 300u);
}

TEST(LevelRule, MinMeanMax) {
  EXPECT_EQ(bond_level(20, 80, LevelRule::kMin), 20);
  EXPECT_EQ(bond_level(20, 80, LevelRule::kMean), 50);
  EXPECT_EQ(bond_level(20, 80, LevelRule::kMax), 80);
}

// Twisting has its own limit: the optional table column, [bonds] twist_friction_coefficient over
// it, and elastic (+inf) when neither is given; the bending limit is the rolling column alone.
TEST(BondTable, TwistLimitIsSeparateFromTheRollingColumn) {
  const std::string header = kHeader.substr(0, kHeader.size() - 1) + ",twist_resistance_coeff\n";
  const auto path = write_temp("twist.csv", header +
                                                "20,12,1.3e3,0.9e2,0.39,36,1.6e7,6e4,2.4e4,0.011,0.1\n"
                                                "40,21,1.9e3,2.1e2,0.43,38,2.5e7,2e5,8e4,0.013,0.3\n");
  const BondTable t = BondTable::read_csv(path);
  std::filesystem::remove(path);
  EXPECT_NEAR(t.at(30, LevelInterpolation::kLinear).twist_resistance, 0.2, 1e-12);
  const BondTable published = BondTable::read_csv(kData / "cementation_bond_params.csv");
  const BondTableRow row = published.at(55, LevelInterpolation::kLinear);
  EXPECT_TRUE(std::isinf(row.twist_resistance));

  BondConfig config;
  const double r1 = 1e-3, r2 = 2e-3;
  BondParameters p = bond_parameters_from_row(row, r1, r2, config);
  EXPECT_DOUBLE_EQ(p.rolling_limit_length, 0.018 * r1);
  EXPECT_TRUE(std::isinf(p.twist_limit_length));
  config.twist_friction_given = true;
  config.twist_friction_coefficient = 0.05;
  p = bond_parameters_from_row(row, r1, r2, config);
  EXPECT_DOUBLE_EQ(p.twist_limit_length, 0.05 * r1);
  EXPECT_DOUBLE_EQ(p.rolling_limit_length, 0.018 * r1);
  expect_table_error(header + "20,12,1.3e3,0.9e2,0.39,36,1.6e7,6e4,2.4e4,0.011,-1\n",
                     {"twist_resistance_coeff", ">= 0"});
}

// The unit cell's table carries bending/twisting stiffness coefficients and moment strengths per
// r^3: they act in the bond law (k_r = coeff k_s R1 R2, M_p = C_r r^3) unless [bonds] gives the
// stiffness coefficient; the study's table has none and keeps 0.25 C_n r^3, 0.5 C_s r^3.
TEST(BondTable, UnitCellColumnsActInTheBondLaw) {
  const BondTable cell = BondTable::read_csv(kData / "unitcell_bond_params.csv");
  const BondTableRow row = cell.at(20, LevelInterpolation::kLinear);
  EXPECT_DOUBLE_EQ(row.rolling_stiffness_coeff, 0.0836003);
  EXPECT_DOUBLE_EQ(row.twist_cohesion, 63249.6);
  const BondTableRow mid = cell.at(30, LevelInterpolation::kLinear);
  EXPECT_NEAR(mid.rolling_stiffness_coeff, 0.5 * (0.0836003 + 0.401869), 1e-12);
  EXPECT_NEAR(mid.rolling_cohesion, 0.5 * (33043.9 + 255346), 1e-6);

  BondConfig config;
  const double r1 = 1e-3, r2 = 2e-3, r3 = r1 * r1 * r1;
  BondParameters p = bond_parameters_from_row(row, r1, r2, config);
  EXPECT_DOUBLE_EQ(p.rolling_stiffness, 0.0836003 * p.shear_stiffness * r1 * r2);
  EXPECT_DOUBLE_EQ(p.twist_stiffness, 0.0815858 * p.shear_stiffness * r1 * r2);
  EXPECT_DOUBLE_EQ(p.rolling_adhesion, 33043.9 * r3);
  EXPECT_DOUBLE_EQ(p.twist_adhesion, 63249.6 * r3);
  config.rolling_stiffness_given = true;
  config.rolling_stiffness_coefficient = 0.5;
  p = bond_parameters_from_row(row, r1, r2, config);
  EXPECT_DOUBLE_EQ(p.rolling_stiffness, 0.5 * p.shear_stiffness * r1 * r2);
  EXPECT_DOUBLE_EQ(p.twist_stiffness, 0.0815858 * p.shear_stiffness * r1 * r2);

  const BondTable published = BondTable::read_csv(kData / "cementation_bond_params.csv");
  const BondTableRow study = published.at(55, LevelInterpolation::kLinear);
  EXPECT_TRUE(std::isnan(study.rolling_stiffness_coeff));
  p = bond_parameters_from_row(study, r1, r2, BondConfig{});
  EXPECT_EQ(p.rolling_stiffness, 0.0);
  EXPECT_DOUBLE_EQ(p.rolling_adhesion, 0.25 * 9e4 * r3);
  EXPECT_DOUBLE_EQ(p.twist_adhesion, 0.5 * 6.8e3 * r3);
}
