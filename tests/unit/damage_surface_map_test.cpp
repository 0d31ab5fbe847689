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

}  // namespace
}  // namespace micpdem
