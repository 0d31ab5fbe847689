// Seed ensembles: curves resampled on the common range give the pointwise mean and envelope,
// statistics are the sample ones, experiment rows match by level and pressure, and the ensembles
// of a sweep, a calibration and loose result folders are found; the seed band plot writes the
// band's numbers.
#include "lab/ensemble.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "lab/plots.hpp"

using namespace micpdem;

namespace {

class EnsembleFolder : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = std::filesystem::temp_directory_path() /
            ("micpdem_ensemble_test_" +
             std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    std::filesystem::remove_all(root_);
    std::filesystem::create_directories(root_);
  }
  void TearDown() override { std::filesystem::remove_all(root_); }
  void write(const std::filesystem::path& file, const std::string& text) {
    std::filesystem::create_directories((root_ / file).parent_path());
    std::ofstream(root_ / file) << text;
  }
  // A result folder whose compression curve is stress = slope x strain up to `max_strain`.
  void run(const std::string& folder, int seed, double slope, double max_strain,
           const std::string& hash = "abc") {
    write(folder + "/summary.json",
          fmt::format(R"({{"name": "ucs", "status": "completed", "seed": {},
                         "scenario_without_seed_hash": "{}",
                         "cementation": {{"level": 35}},
                         "compression": {{"peak_stress": {}}}}})",
                      seed, hash, slope * max_strain));
    std::string csv = "time [s],axial_strain [-],axial_stress [Pa]\n";
    for (int i = 0; i <= 10; ++i) {
      const double e = max_strain * i / 10.0;
      csv += fmt::format("{},{},{}\n", i, e, slope * e);
    }
    write(folder + "/compression.csv", csv);
  }
  std::filesystem::path root_;
};

}  // namespace

TEST(Ensemble, StatisticsAreTheSampleOnes) {
  const Statistics s = statistics_of({1.0, 2.0, 6.0, NAN});
  EXPECT_EQ(s.n, 3u);
  EXPECT_DOUBLE_EQ(s.mean, 3.0);
  EXPECT_DOUBLE_EQ(s.sd, std::sqrt(7.0));  // ((4 + 1 + 9) / 2)^0.5
  EXPECT_EQ(s.min, 1.0);
  EXPECT_EQ(s.max, 6.0);
  EXPECT_TRUE(std::isnan(statistics_of({5.0}).sd));
}

TEST(Ensemble, BandCoversTheCommonRangeWithPointwiseMeanAndEnvelope) {
  // y = x and y = 3 x on different, unsorted grids; the second stops at 0.8.
  const XYCurve a{{0.0, 0.5, 0.25, 1.0}, {0.0, 0.5, 0.25, 1.0}};
  const XYCurve b{{0.1, 0.8, 0.4}, {0.3, 2.4, 1.2}};
  const CurveBand band = curve_band({a, b}, 8);
  ASSERT_EQ(band.x.size(), 8u);
  EXPECT_EQ(band.members, 2u);
  EXPECT_DOUBLE_EQ(band.x.front(), 0.1);
  EXPECT_DOUBLE_EQ(band.x.back(), 0.8);
  for (std::size_t i = 0; i < band.x.size(); ++i) {
    const double x = band.x[i];
    EXPECT_NEAR(band.min[i], x, 1e-12);
    EXPECT_NEAR(band.max[i], 3 * x, 1e-12);
    EXPECT_NEAR(band.mean[i], 2 * x, 1e-12);
    EXPECT_NEAR(band.sd[i], std::sqrt(2.0) * x, 1e-12);
  }
  // No common range, or a curve of one point: no band.
  EXPECT_TRUE(curve_band({a, XYCurve{{2, 3}, {0, 1}}}).x.empty());
  EXPECT_TRUE(curve_band({a, XYCurve{{0.5}, {1}}}).x.empty());
}

TEST(Ensemble, ExperimentRowsMatchTheLevelAndThePressure) {
  EXPECT_TRUE(experiment_row_matches(35, NAN, 35.0, std::nullopt));
  EXPECT_FALSE(experiment_row_matches(20, NAN, 35.0, std::nullopt));
  EXPECT_TRUE(experiment_row_matches(20, NAN, std::nullopt, std::nullopt));  // level unknown
  EXPECT_TRUE(experiment_row_matches(NAN, 1e5, 35.0, 1e5));                  // no level column
  EXPECT_FALSE(experiment_row_matches(35, 2e5, 35.0, 1e5));
}

TEST_F(EnsembleFolder, CurveFileLevelIsReadFromItsComment) {
  write("c.csv", "# triaxial at 100 kPa\n# cementation_percent = 35\n0,0\n0.01,1e5\n");
  write("d.csv", "0,0\n# cementation_percent = 35\n");
  ASSERT_TRUE(curve_file_level(root_ / "c.csv").has_value());
  EXPECT_EQ(*curve_file_level(root_ / "c.csv"), 35.0);
  EXPECT_FALSE(curve_file_level(root_ / "d.csv").has_value());  // only the comments before data
}

TEST_F(EnsembleFolder, SweepCasesThatDifferOnlyBySeedAreOneEnsemble) {
  write("sweep/sweep.json", R"({"parameters": [{"key": "bonds.normal_cohesion"},
                                                {"key": "simulation.seed"}],
    "cases": [
      {"case": "case_000", "folder": "case_000", "status": "completed",
       "values": {"bonds.normal_cohesion": 1e5, "simulation.seed": 1}},
      {"case": "case_001", "folder": "case_001", "status": "completed",
       "values": {"bonds.normal_cohesion": 1e5, "simulation.seed": 2}},
      {"case": "case_002", "folder": "case_002", "status": "completed",
       "values": {"bonds.normal_cohesion": 2e5, "simulation.seed": 1}},
      {"case": "case_003", "folder": "case_003", "status": "failed",
       "values": {"bonds.normal_cohesion": 2e5, "simulation.seed": 2}}]})");
  const std::vector<Ensemble> e = sweep_seed_ensembles(root_ / "sweep");
  ASSERT_EQ(e.size(), 1u);  // the second has one completed case only
  EXPECT_EQ(e[0].label, "bonds.normal_cohesion = 100000.0");
  ASSERT_EQ(e[0].runs.size(), 2u);
  EXPECT_EQ(e[0].runs[1], root_ / "sweep" / "case_001");
  EXPECT_EQ(e[0].seeds, (std::vector<std::int64_t>{1, 2}));
}

TEST_F(EnsembleFolder, CalibrationBestSeedRunsAndLooseFoldersAreEnsembles) {
  write("cal/calibration.json", "{}");
  run("cal/best/ucs/seed_1", 1, 1e6, 0.01);
  run("cal/best/ucs/seed_2", 2, 2e6, 0.01);
  const std::vector<Ensemble> c = calibration_seed_ensembles(root_ / "cal");
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].label, "ucs");
  EXPECT_EQ(c[0].seeds, (std::vector<std::int64_t>{1, 2}));
  // Loose folders: grouped by the scenario fingerprint; a repeated seed is not a new sample.
  run("a", 1, 1e6, 0.01);
  run("b", 2, 2e6, 0.01);
  run("c", 2, 2e6, 0.01);
  run("d", 3, 2e6, 0.01, "other");
  const std::vector<Ensemble> r =
      result_seed_ensembles({root_ / "a", root_ / "b", root_ / "c", root_ / "d"});
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0].runs, (std::vector<std::filesystem::path>{root_ / "a", root_ / "b"}));
  EXPECT_EQ(result_cementation_level(root_ / "a"), std::optional<double>(35.0));
}

TEST_F(EnsembleFolder, SeedBandPlotWritesTheBandOfTheBestPointsSeeds) {
  write("cal/calibration.json", "{}");
  run("cal/best/ucs/seed_1", 1, 1e6, 0.01);
  run("cal/best/ucs/seed_2", 2, 3e6, 0.02);
  PlotOptions options;
  options.gnuplot = "micpdem-test-no-such-gnuplot";
  const PlotReport report = write_seed_band_plots(root_ / "cal", options);
  EXPECT_TRUE(report.gnuplot_missing);
  ASSERT_EQ(report.scripts.size(), 1u);
  EXPECT_EQ(report.scripts[0], root_ / "cal/best/ucs/seed_band_compression.gp");
  std::ifstream in(root_ / "cal/best/ucs/seed_band_compression.csv");
  std::string line;
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<double> r;
    std::size_t at = 0;
    while (at != std::string::npos) {
      r.push_back(std::stod(line.substr(at)));
      at = line.find(',', at);
      if (at != std::string::npos) ++at;
    }
    rows.push_back(r);
  }
  ASSERT_EQ(rows.size(), 200u);
  // The common range ends at the shorter run's 1 %; at the end: 1e4 and 3e4 Pa.
  EXPECT_DOUBLE_EQ(rows.back()[0], 0.01);
  EXPECT_NEAR(rows.back()[1], 2e4, 1e-6);
  EXPECT_NEAR(rows.back()[3], 1e4, 1e-6);
  EXPECT_NEAR(rows.back()[4], 3e4, 1e-6);
  EXPECT_NEAR(rows.back()[2], std::sqrt(2.0) * 1e4, 1e-3);  // 9 digits in the CSV
}
