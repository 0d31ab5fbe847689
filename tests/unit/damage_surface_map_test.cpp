// Surface maps: a uniformly stretched cylinder gives uniform maps (horizontal strain and
// inter-grain distance), and the PNG written through gnuplot is a valid PNG of the stated size.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "core/atomic_file.hpp"
#include "damage/gnuplot.hpp"
#include "damage/pair_distance.hpp"
#include "damage/surface_map.hpp"
#include "damage_test_samples.hpp"

namespace micpdem {
namespace {

struct Stretched {
  test::Sample sample;
  ColumnGeometry column;
  std::vector<GrainStrain> strains;
  std::vector<double> distance_change;
};

Stretched stretched_cylinder(const Mat3& F) {
  Stretched s;
  s.sample = test::cylinder_sample(0.010, 0.030, 0.0005, 0.00005, 21);
  s.column = column_geometry(s.sample.position, s.sample.radius);
  std::vector<Vec3> x;
  for (const Vec3& p : s.sample.position) x.push_back(F * p);
  const Neighbourhood h =
      make_neighbourhood(x.size(), pairs_within(s.sample.position, s.sample.radius, 1.5));
  s.strains = grain_strains(s.sample.position, x, h);
  const std::vector<ReferencePair> pairs = reference_pairs(s.sample.position, s.sample.radius, {});
  s.distance_change =
      grain_max_distance_change(x.size(), pairs, relative_distance_change(pairs, x));
  return s;
}

void expect_uniform(const SurfaceLayout& layout, const SurfaceGrid& grid, double expected,
                    double min_filled) {
  std::size_t filled = 0;
  for (std::size_t c = 0; c < grid.value.size(); ++c) {
    if (std::isnan(grid.value[c])) continue;
    ++filled;
    EXPECT_NEAR(grid.value[c], expected, 1e-12) << "cell " << c;
  }
  EXPECT_GE(static_cast<double>(filled), min_filled * layout.columns * layout.rows);
}

TEST(DamageSurfaceMap, UniformlyStretchedCylinderGivesUniformMaps) {
  const double a = 0.02, b = -0.03;  // lateral stretch, axial shortening
  const Stretched s = stretched_cylinder(Mat3(Eigen::Vector3d(1 + a, 1 + a, 1 + b).asDiagonal()));
  for (SurfaceView view : {SurfaceView::kUnrolled, SurfaceView::kFace}) {
    const SurfaceLayout layout =
        surface_layout(s.sample.position, s.column, view, 1.5 * s.column.mean_grain_diameter);
    ASSERT_GT(layout.columns, 3u);
    ASSERT_GT(layout.rows, 10u);
    // E_tt (unrolled) and E_xx (face) of a lateral stretch 1 + a: a + a^2 / 2 everywhere.
    expect_uniform(layout, map_values(layout, horizontal_strain(layout, s.strains)),
                   a + 0.5 * a * a, view == SurfaceView::kUnrolled ? 0.9 : 0.6);
  }
}

TEST(DamageSurfaceMap, IsotropicStretchGivesAUniformDistanceMap) {
  const double a = 0.015;  // every distance grows by 1.5 %
  const Stretched s = stretched_cylinder((1 + a) * Mat3::Identity());
  for (SurfaceView view : {SurfaceView::kUnrolled, SurfaceView::kFace}) {
    const SurfaceLayout layout =
        surface_layout(s.sample.position, s.column, view, 1.5 * s.column.mean_grain_diameter);
    expect_uniform(layout, map_values(layout, s.distance_change), a,
                   view == SurfaceView::kUnrolled ? 0.9 : 0.6);
  }
}

TEST(DamageSurfaceMap, OnlyOuterGrainsAreSeen) {
  const Stretched s = stretched_cylinder(Mat3::Identity());
  const SurfaceLayout l = surface_layout(s.sample.position, s.column, SurfaceView::kUnrolled,
                                         1.5 * s.column.mean_grain_diameter);
  for (std::size_t i = 0; i < l.cell_of_grain.size(); ++i) {
    if (l.cell_of_grain[i] < 0) continue;
    const double r = std::hypot(s.sample.position[i].x(), s.sample.position[i].y());
    // No interior grain: the lattice's jagged edge is within 1.5 diameters of the column radius
    // and a seen grain within one more of its cell's outermost grain.
    EXPECT_GT(r, s.column.radius - 3 * s.column.mean_grain_diameter);
  }
}

std::uint32_t big_endian(const unsigned char* p) {
  return (std::uint32_t(p[0]) << 24) | (std::uint32_t(p[1]) << 16) | (std::uint32_t(p[2]) << 8) |
         std::uint32_t(p[3]);
}

TEST(DamageSurfaceMap, PngImagesAreValidWithTheExpectedSize) {
  const Stretched s = stretched_cylinder(Mat3(Eigen::Vector3d(1.01, 1.01, 0.98).asDiagonal()));
  const std::filesystem::path folder =
      std::filesystem::temp_directory_path() / ("micpdem_damage_png_" + std::to_string(getpid()));
  std::filesystem::create_directories(folder);
  for (SurfaceView view : {SurfaceView::kUnrolled, SurfaceView::kFace}) {
    const SurfaceLayout layout =
        surface_layout(s.sample.position, s.column, view, 1.5 * s.column.mean_grain_diameter);
    const SurfaceGrid grid = map_values(layout, horizontal_strain(layout, s.strains));
    const std::string name = view_name(view);
    write_file_atomically(folder / (name + ".csv"), surface_grid_csv(layout, grid, "strain [-]"));
    MapPlot plot;
    plot.csv = name + ".csv";
    plot.png = name + ".png";
    plot.title = "test " + name;
    plot.colour_label = "strain [-]";
    plot.low = 0;
    plot.high = 0.02;
    write_file_atomically(folder / (name + ".gp"), map_gnuplot_script(layout, {plot}));
    const std::string problem = run_gnuplot(folder, name + ".gp");
    if (problem.rfind("cannot start", 0) == 0 || problem == "gnuplot is not installed") {
      std::filesystem::remove_all(folder);
      GTEST_SKIP() << problem;
    }
    ASSERT_EQ(problem, "");
    std::ifstream in(folder / (name + ".png"), std::ios::binary);
    unsigned char head[24] = {};
    in.read(reinterpret_cast<char*>(head), sizeof head);
    ASSERT_EQ(in.gcount(), 24);
    const unsigned char signature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    EXPECT_TRUE(std::equal(signature, signature + 8, head));
    EXPECT_EQ(std::string(reinterpret_cast<char*>(head + 12), 4), "IHDR");
    const ImageSize size = map_image_size(layout);
    EXPECT_EQ(big_endian(head + 16), static_cast<std::uint32_t>(size.width));
    EXPECT_EQ(big_endian(head + 20), static_cast<std::uint32_t>(size.height));
  }
  std::filesystem::remove_all(folder);
}

// The surface network holds exactly the reference pairs whose two grains are surface grains,
// each drawn between the grains' view coordinates, and no pair across the unrolled seam.
TEST(DamageSurfaceMap, SurfaceNetworkHoldsThePairsOfSurfaceGrains) {
  const test::Sample sample = test::cylinder_sample(0.010, 0.030, 0.0005, 0.00005, 21);
  const ColumnGeometry column = column_geometry(sample.position, sample.radius);
  const std::vector<ReferencePair> pairs = reference_pairs(sample.position, sample.radius, {});
  for (const SurfaceView view : {SurfaceView::kUnrolled, SurfaceView::kFace}) {
    const SurfaceLayout layout = surface_layout(sample.position, column, view, 0.0015);
    const std::vector<SurfaceSegment> segments =
        surface_pair_segments(layout, column, sample.position, pairs);
    ASSERT_GT(segments.size(), 50u);
    std::size_t surface_pairs = 0, across_seam = 0;
    for (const ReferencePair& p : pairs) {
      if (layout.cell_of_grain[p.grain_1] < 0 || layout.cell_of_grain[p.grain_2] < 0) continue;
      ++surface_pairs;
      const double u1 = std::atan2(sample.position[p.grain_1].y() - column.axis_y,
                                   sample.position[p.grain_1].x() - column.axis_x);
      const double u2 = std::atan2(sample.position[p.grain_2].y() - column.axis_y,
                                   sample.position[p.grain_2].x() - column.axis_x);
      // Across the seam at theta = 0: one just above 0, the other just below 2 pi.
      if (view == SurfaceView::kUnrolled && ((u1 >= 0) != (u2 >= 0)) && std::abs(u1) < 0.5 &&
          std::abs(u2) < 0.5) {
        ++across_seam;
      }
    }
    EXPECT_EQ(segments.size() + across_seam, surface_pairs) << view_name(view);
    const double length_limit = 2.2 * 0.0005 + 4 * 0.00005;  // touching grains' centres
    for (const SurfaceSegment& s : segments) {
      const ReferencePair& p = pairs[s.pair];
      EXPECT_GE(layout.cell_of_grain[p.grain_1], 0);
      EXPECT_GE(layout.cell_of_grain[p.grain_2], 0);
      EXPECT_DOUBLE_EQ(s.z_1, sample.position[p.grain_1].z());
      EXPECT_DOUBLE_EQ(s.z_2, sample.position[p.grain_2].z());
      // On the surface the unrolled arc between touching grains is about their distance.
      EXPECT_LT(std::hypot(s.u_2 - s.u_1, s.z_2 - s.z_1), 1.5 * length_limit) << view_name(view);
    }
    const std::vector<double> change(pairs.size(), 0.25);
    std::vector<std::uint8_t> separated(pairs.size(), 0);
    separated[segments.front().pair] = 1;
    const std::string csv = surface_network_csv(layout, segments, change, separated);
    EXPECT_EQ(static_cast<std::size_t>(std::count(csv.begin(), csv.end(), '\n')),
              segments.size() + 1);
    EXPECT_NE(csv.find(",0.25,1\n"), std::string::npos);
  }
}

}  // namespace
}  // namespace micpdem
