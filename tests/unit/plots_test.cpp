// Result plots: experiment files are classified, the scripts name the right CSV columns, a PNG made
// by gnuplot is a PNG of the requested size, and without gnuplot the scripts are still written.
#include "lab/plots.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <fstream>

#include "core/error.hpp"
#include "core/process.hpp"

using namespace micpdem;

namespace {

class PlotFolder : public ::testing::Test {
 protected:
  void SetUp() override {
    folder_ = std::filesystem::temp_directory_path() /
              ("micpdem_plots_test_" +
               std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    std::filesystem::remove_all(folder_);
    std::filesystem::create_directories(folder_);
  }
  void TearDown() override { std::filesystem::remove_all(folder_); }
  std::filesystem::path write(const std::string& name, const std::string& text) {
    std::ofstream(folder_ / name) << text;
    return folder_ / name;
  }
  void write_results() {
    write("compression.csv",
          "time [s],axial_strain [-],axial_stress [Pa],area_corrected_stress [Pa],"
          "love_weber_zz [Pa],love_weber_lateral [Pa],inertial_number [-],"
          "broken_bond_fraction [-]\n"
          "0,0,0,0,0,0,0,0\n0.1,0.01,5000,4950,5100,10,1e-4,0.01\n"
          "0.2,0.02,8000,7840,8100,12,1e-4,0.05\n0.3,0.03,6000,5820,6050,9,1e-4,0.2\n");
    write("heap_profile.csv",
          "radius [m],height [m],fitted_height [m]\n0.005,0.030,0.031\n0.015,0.024,0.023\n"
          "0.025,0.012,0.013\n0.035,0.004,0.003\n");
    write("summary.json",
          R"({"name": "synthetic", "heap": {"theta_deg": 28.25, "eta": 0.358,
              "base_half_width": 0.04}})");
  }
  std::filesystem::path folder_;
};

// Width and height from a PNG's IHDR chunk, after checking the signature; {0, 0} if not a PNG.
std::pair<std::uint32_t, std::uint32_t> png_size(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  unsigned char b[24] = {};
  in.read(reinterpret_cast<char*>(b), 24);
  const unsigned char signature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (!in || !std::equal(signature, signature + 8, b)) return {0, 0};
  if (std::string(reinterpret_cast<char*>(b + 12), 4) != "IHDR") return {0, 0};
  const auto be32 = [&](int i) {
    return (std::uint32_t(b[i]) << 24) | (std::uint32_t(b[i + 1]) << 16) |
           (std::uint32_t(b[i + 2]) << 8) | std::uint32_t(b[i + 3]);
  };
  return {be32(16), be32(20)};
}

}  // namespace

TEST_F(PlotFolder, ExperimentFilesAreCurvesOrPeakTables) {
  const auto curve = write("curve.csv", "# strain, stress\naxial_strain,stress\n0,0\n0.01,2e5\n");
  const ExperimentData c = read_experiment(curve);
  EXPECT_EQ(c.kind, ExperimentData::Kind::kCurve);
  EXPECT_EQ(c.rows, 2u);
  EXPECT_TRUE(c.file.is_absolute());
  const auto peaks = write("peaks.csv",
                           "# thesis table\ncementation_percent,confining_kpa,peak_stress_kpa,"
                           "strain_at_peak_percent\n0,100,487.8,6.5\n20,100,775.5,10.6\n");
  const ExperimentData p = read_experiment(peaks);
  EXPECT_EQ(p.kind, ExperimentData::Kind::kPeaks);
  EXPECT_EQ(p.rows, 2u);
  EXPECT_EQ(p.stress_column, 3);
  EXPECT_EQ(p.strain_column, 4);
  EXPECT_EQ(p.label_column, 1);
  EXPECT_THROW(read_experiment(folder_ / "absent.csv"), InputError);
  EXPECT_THROW(read_experiment(write("bad.csv", "0,0\n0.01,high\n")), InputError);
  EXPECT_THROW(read_experiment(write("empty.csv", "# nothing\n")), InputError);
}

TEST_F(PlotFolder, ScriptsReadTheNamedColumnsAndTheSummary) {
  write_results();
  PlotOptions options;
  options.experiments.push_back(read_experiment(write("curve.csv", "0,0\n0.01,2e5\n0.02,3e5\n")));
  PlotReport report;
  const std::vector<PlotScript> plots = result_plot_scripts(folder_, options, report);
  ASSERT_EQ(plots.size(), 2u);
  EXPECT_TRUE(report.warnings.empty());
  EXPECT_EQ(plots[0].stem, "compression");
  const std::string compression = gnuplot_script_text(plots[0], options);
  EXPECT_NE(compression.find("c_strain = 2  # column \"axial_strain [-]\""), std::string::npos);
  EXPECT_NE(compression.find("c_stress = 3"), std::string::npos);
  EXPECT_NE(compression.find("c_love_weber = 5"), std::string::npos);
  EXPECT_NE(compression.find("c_broken = 8"), std::string::npos);
  EXPECT_NE(compression.find("axial strain [%]"), std::string::npos);
  EXPECT_NE(compression.find("[kPa]"), std::string::npos);
  EXPECT_NE(compression.find(gnuplot_string(options.experiments[0].file.string())),
            std::string::npos);
  EXPECT_EQ(plots[1].stem, "heap_profile");
  const std::string heap = gnuplot_script_text(plots[1], options);
  EXPECT_NE(heap.find("theta = 28.2 deg, eta = 0.358"), std::string::npos);
  EXPECT_NE(heap.find("set xrange [0:60]"), std::string::npos);  // 1.5 x 40 mm
  EXPECT_EQ(gnuplot_string("it's"), "'it''s'");
}

TEST_F(PlotFolder, MissingColumnIsAWarningNotAPlot) {
  write("compression.csv", "time [s],axial_strain [-]\n0,0\n1,0.01\n");
  PlotReport report;
  EXPECT_TRUE(result_plot_scripts(folder_, {}, report).empty());
  ASSERT_EQ(report.warnings.size(), 1u);
  EXPECT_NE(report.warnings[0].find("no column 'axial_stress [Pa]'"), std::string::npos);
}

TEST_F(PlotFolder, GnuplotWritesPngOfTheRequestedSizeAndSvg) {
  if (!find_executable("gnuplot")) GTEST_SKIP() << "gnuplot is not installed";
  write_results();
  PlotOptions options;
  options.width = 640;
  options.height = 480;
  const PlotReport report = write_result_plots(folder_, options);
  EXPECT_TRUE(report.warnings.empty()) << report.warnings.front();
  EXPECT_EQ(report.scripts.size(), 2u);
  EXPECT_EQ(report.images.size(), 4u);
  for (const char* stem : {"compression", "heap_profile"}) {
    EXPECT_TRUE(std::filesystem::is_regular_file(folder_ / (std::string(stem) + ".gp")));
    const auto [w, h] = png_size(folder_ / (std::string(stem) + ".png"));
    EXPECT_EQ(w, 640u) << stem;
    EXPECT_EQ(h, 480u) << stem;
    std::ifstream svg(folder_ / (std::string(stem) + ".svg"));
    const std::string text((std::istreambuf_iterator<char>(svg)), std::istreambuf_iterator<char>());
    EXPECT_NE(text.find("<svg"), std::string::npos) << stem;
  }
  // No temporary file is left behind.
  for (const auto& e : std::filesystem::directory_iterator(folder_)) {
    EXPECT_NE(e.path().filename().string().front(), '.') << e.path();
  }
}

TEST_F(PlotFolder, WithoutGnuplotTheScriptsAreWrittenAndOneWarningSaysSo) {
  write_results();
  PlotOptions options;
  options.gnuplot = "micpdem-test-no-such-gnuplot";
  const PlotReport report = write_result_plots(folder_, options);
  EXPECT_TRUE(report.gnuplot_missing);
  EXPECT_EQ(report.scripts.size(), 2u);
  EXPECT_TRUE(report.images.empty());
  ASSERT_EQ(report.warnings.size(), 1u);
  EXPECT_NE(report.warnings[0].find("gnuplot-nox"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(folder_ / "compression.png"));
}

TEST_F(PlotFolder, TriaxialScriptFollowsTheContractHeaderAndDropsAnEmptyBondAxis) {
  write("triaxial.csv",
        "time [s],axial_strain [-],radial_strain [-],volumetric_strain [-],axial_stress [Pa],"
        "lateral_stress [Pa],deviator_stress [Pa],love_weber_zz [Pa],love_weber_lateral [Pa],"
        "inertial_number [-],broken_bond_fraction [-]\n"
        "0,0,0,0,1e5,1e5,0,1e5,1e5,0,0\n0.1,0.01,-0.004,0.002,1.6e5,1e5,6e4,1.6e5,1e5,1e-4,0\n");
  write("summary.json", R"({"triaxial": {"confining_pressure": 100000.0}})");
  PlotReport report;
  const std::vector<PlotScript> plots = result_plot_scripts(folder_, {}, report);
  ASSERT_EQ(plots.size(), 1u);
  const std::string text = gnuplot_script_text(plots[0], {});
  EXPECT_NE(text.find("c_deviator = 7"), std::string::npos);
  EXPECT_NE(text.find("c_volumetric = 4"), std::string::npos);
  EXPECT_NE(text.find("at 100 kPa"), std::string::npos);
  EXPECT_NE(text.find("set multiplot layout 2,1"), std::string::npos);
  // No bond broke (or there are none): no right axis for them.
  EXPECT_EQ(text.find("broken bonds"), std::string::npos);
}

TEST_F(PlotFolder, SlumpTitleGivesTheReposeAngleAndTheHeapKeepsThetaAndEta) {
  const std::string profile =
      "radius [m],height [m],fitted_height [m]\n-0.02,0.001,0.0\n0,0.01,0.01\n0.02,0.002,0.0\n";
  write("slump_profile.csv", profile);
  write("summary.json",
        R"({"slump": {"theta_deg": 40.5, "eta": 0.7, "repose_angle_deg": 23.25}})");
  PlotReport report;
  std::vector<PlotScript> plots = result_plot_scripts(folder_, {}, report);
  ASSERT_EQ(plots.size(), 1u);
  std::string text = gnuplot_script_text(plots[0], {});
  EXPECT_NE(text.find("Slump profile (repose angle = 23.2 deg)"), std::string::npos) << text;
  EXPECT_EQ(text.find("theta"), std::string::npos);
  std::filesystem::remove(folder_ / "slump_profile.csv");
  write("heap_profile.csv", profile);
  write("summary.json", R"({"heap": {"theta_deg": 40.5, "eta": 0.7, "repose_angle_deg": 23.25}})");
  plots = result_plot_scripts(folder_, {}, report);
  ASSERT_EQ(plots.size(), 1u);
  text = gnuplot_script_text(plots[0], {});
  EXPECT_NE(text.find("theta = 40.5 deg, eta = 0.700"), std::string::npos);
  EXPECT_EQ(text.find("repose"), std::string::npos);
}

TEST_F(PlotFolder, PeakTableShowsOnlyTheResultLevelUnderTheModel) {
  write_results();
  std::filesystem::remove(folder_ / "heap_profile.csv");
  const auto table = write("ucs.csv",
                           "cementation_percent,peak_stress_kpa,strain_at_peak_percent\n"
                           "20,1029.66,12\n35,1837.05,10\n70,2590.87,7.5\n");
  PlotOptions options;
  options.experiments.push_back(read_experiment(table));
  write("summary.json", R"({"name": "s", "cementation": {"model": "homogeneous", "level": 35}})");
  PlotReport report;
  std::vector<PlotScript> plots = result_plot_scripts(folder_, options, report);
  ASSERT_EQ(plots.size(), 1u);
  std::string text = gnuplot_script_text(plots[0], options);
  EXPECT_NE(text.find("result_level = 35"), std::string::npos) << text;
  EXPECT_NE(text.find("abs(column(1)-result_level)<=0.5"), std::string::npos) << text;
  // The experiment comes first in the plot command, so the model is drawn over it.
  const std::size_t lab = text.find(gnuplot_string(table.string()));
  const std::size_t model = text.find("'compression.csv' using");
  ASSERT_NE(lab, std::string::npos);
  ASSERT_NE(model, std::string::npos);
  EXPECT_LT(lab, model);
  EXPECT_TRUE(report.warnings.empty());
  // A level the table does not have: nothing drawn, one warning.
  write("summary.json", R"({"name": "s", "cementation": {"model": "homogeneous", "level": 50}})");
  plots = result_plot_scripts(folder_, options, report);
  ASSERT_EQ(plots.size(), 1u);
  text = gnuplot_script_text(plots[0], options);
  EXPECT_EQ(text.find(gnuplot_string(table.string())), std::string::npos);
  ASSERT_EQ(report.warnings.size(), 1u);
  EXPECT_NE(report.warnings[0].find("level 50 %"), std::string::npos) << report.warnings[0];
}

TEST_F(PlotFolder, CurveOfAnotherLevelIsLeftOut) {
  write_results();
  std::filesystem::remove(folder_ / "heap_profile.csv");
  const auto curve = write("c20.csv", "# cementation_percent = 20\n0,0\n0.01,2e5\n");
  PlotOptions options;
  options.experiments.push_back(read_experiment(curve));
  ASSERT_TRUE(options.experiments[0].level.has_value());
  EXPECT_EQ(*options.experiments[0].level, 20.0);
  for (const auto& [level, drawn] : {std::pair{20, true}, std::pair{35, false}}) {
    write("summary.json", fmt::format(R"({{"cementation": {{"level": {}}}}})", level));
    PlotReport report;
    const auto plots = result_plot_scripts(folder_, options, report);
    ASSERT_EQ(plots.size(), 1u);
    const std::string text = gnuplot_script_text(plots[0], options);
    EXPECT_EQ(text.find(gnuplot_string(curve.string())) != std::string::npos, drawn) << level;
  }
}

TEST_F(PlotFolder, BulgingProfileAndGradingGetTheirPlots) {
  write("triaxial_radius_profile.csv",
        "height_fraction [-],radius_at_shear_start [m],radius_at_end [m]\n0.25,0.008,0.0081\n"
        "0.75,0.008,0.0082\n");
  write("grading.csv",
        "diameter [m],target_passing [%],achieved_passing [%]\n0.0002,0,0\n0.0004,50,48\n"
        "0.0008,100,100\n");
  write("summary.json",
        R"({"triaxial": {"mid_height_radius_change": 0.025, "end_radius_change": 0.01},
            "sample": {"d50": 0.0004, "max_grading_deviation_percent_passing": 2.0}})");
  PlotReport report;
  const auto plots = result_plot_scripts(folder_, {}, report);
  ASSERT_EQ(plots.size(), 2u);
  EXPECT_TRUE(report.warnings.empty());
  EXPECT_EQ(plots[0].stem, "triaxial_radius_profile");
  const std::string bulging = gnuplot_script_text(plots[0], {});
  EXPECT_NE(bulging.find("c_end = 3"), std::string::npos);
  EXPECT_NE(bulging.find("Bulging profile (membrane) (radius change: mid-height +2.50 %, ends "
                         "+1.00 %"),
            std::string::npos)
      << bulging;
  EXPECT_EQ(plots[1].stem, "grading");
  const std::string grading = gnuplot_script_text(plots[1], {});
  EXPECT_NE(grading.find("c_achieved = 3"), std::string::npos);
  EXPECT_NE(grading.find("set logscale x"), std::string::npos);
  EXPECT_NE(grading.find("d50 = 0.4 mm"), std::string::npos) << grading;
}
