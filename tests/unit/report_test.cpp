// The HTML report of a sweep over a key and the seed: the sweep plot has the key, not the seed,
// on its abscissa, with the band from the lowest to the highest seed; one ensemble section per
// value of the key, its band and its numbers as mean +- sd.
#include "report/html_report.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <fstream>

using namespace micpdem;

TEST(Report, SweepOverASeedDrawsTheSeedBandAgainstTheOtherKey) {
  const std::filesystem::path root = std::filesystem::temp_directory_path() / "micpdem_report_test";
  std::filesystem::remove_all(root);
  std::string cases;
  int c = 0;
  for (int cohesion : {1, 2}) {
    for (int seed : {1, 2}) {
      const std::string name = fmt::format("case_{:03}", c++);
      const double peak = 1e5 * cohesion + 1e4 * seed;  // Pa
      std::filesystem::create_directories(root / name);
      std::ofstream(root / name / "summary.json")
          << fmt::format(R"({{"status": "completed", "seed": {}, "compression": {{"peak_stress": {}}}}})",
                         seed, peak);
      std::ofstream(root / name / "compression.csv")
          << fmt::format("time [s],axial_strain [-],axial_stress [Pa]\n0,0,0\n1,0.01,{}\n", peak);
      cases += fmt::format(
          R"({}{{"case": "{}", "folder": "{}", "status": "completed",
               "values": {{"bonds.normal_cohesion": {}, "simulation.seed": {}}},
               "headline": {{"compression.peak_stress": {}}}}})",
          cases.empty() ? "" : ",", name, name, cohesion, seed, peak);
    }
  }
  std::ofstream(root / "sweep.json") << R"({"parameters": [{"key": "bonds.normal_cohesion"},
    {"key": "simulation.seed"}], "cases": [)" << cases << "]}";
  const std::string html = build_report({{root}, {}}).html;
  std::filesystem::remove_all(root);
  const std::size_t plot = html.find("compression.peak_stress</title>");
  ASSERT_NE(plot, std::string::npos);
  const std::string sweep_plot = html.substr(plot, html.find("</svg>", plot) - plot);
  EXPECT_NE(sweep_plot.find("class=\"band\""), std::string::npos);
  EXPECT_NE(sweep_plot.find(">bonds.normal_cohesion</text>"), std::string::npos);  // x label
  EXPECT_NE(html.find("Seed ensemble: bonds.normal_cohesion = 2 (2 seeds)"), std::string::npos);
  // Cohesion 2: peaks 210 and 220 kPa: 215 +- 7.0711 kPa.
  EXPECT_NE(html.find("<td>compression.peak_stress</td><td>2.15e+05</td><td>7071.1</td><td>2.1e+05</td><td>2.2e+05</td><td>2</td>"),
            std::string::npos);
  // The sweep plot's band and one per ensemble's compression curve.
  std::size_t bands = 0;
  for (std::size_t at = html.find("class=\"band\""); at != std::string::npos;
       at = html.find("class=\"band\"", at + 1)) {
    ++bands;
  }
  EXPECT_EQ(bands, 3u);
}
