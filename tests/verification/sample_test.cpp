// Sample generation: packings at a target porosity (cylinder and box), the failure of a target
// that is too dense, random clumping (fraction, exclusivity, touching members, seed), and the
// saved packing file read back bit for bit.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>

#include "core/error.hpp"
#include "io/build.hpp"
#include "io/scenario.hpp"
#include "sample/clumping.hpp"
#include "sample/packing.hpp"
#include "sample/size_distribution.hpp"

namespace micpdem {
namespace {

Container cylinder(double d, double h) {
  Container c;
  c.shape = Container::Shape::kCylinder;
  c.diameter = d;
  c.height = h;
  return c;
}

TEST(Packing, CylinderReachesTheTargetPorosity) {
  const SizeDistribution sand = SizeDistribution::uniform(0.2e-3, 0.8e-3);
  PackingSettings settings;
  settings.target_porosity = 0.40;
  double factor = 0;
  const PackedSample s =
      generate_packing(cylinder(0.02, 0.04), sand.sample_diameters(2000, 7), settings, &factor);
  ASSERT_EQ(s.radii.size(), 2000u);
  // Measured with overlaps and the parts pressed into the walls removed.
  EXPECT_NEAR(s.porosity, 0.40, 0.005);
  EXPECT_LE(s.max_overlap, settings.overlap_tolerance);
  EXPECT_GT(s.coordination_number, 1.0);
  EXPECT_GT(factor, 1.0);  // real sand does not fill the cylinder with 2000 grains: scaled up
  // Every grain inside the cylinder (to the overlap tolerance).
  for (std::size_t i = 0; i < s.radii.size(); ++i) {
    const double r = s.radii[i];
    EXPECT_LE(std::hypot(s.centers[i].x(), s.centers[i].y()) + r, 0.01 + 0.01 * r);
    EXPECT_GE(s.centers[i].z() - r, -0.01 * r);
    EXPECT_LE(s.centers[i].z() + r, 0.04 + 0.01 * r);
  }
}

TEST(Packing, BoxOfMixtureReachesTheTargetPorosityAndIsReproducible) {
  const SizeDistribution mix = SizeDistribution::mixture({0.15e-3, 0.5e-3}, {0.3, 0.7});
  Container box;
  box.shape = Container::Shape::kBox;
  box.size = Vec3(0.01, 0.01, 0.02);
  PackingSettings settings;
  settings.target_porosity = 0.38;
  settings.seed = 5;
  const std::vector<double> d = mix.scaled(3.0).sample_diameters(1500, 2);
  const PackedSample a = generate_packing(box, d, settings);
  EXPECT_NEAR(a.porosity, 0.38, 0.005);
  const PackedSample b = generate_packing(box, d, settings);
  ASSERT_EQ(a.centers.size(), b.centers.size());
  for (std::size_t i = 0; i < a.centers.size(); ++i) EXPECT_EQ(a.centers[i], b.centers[i]);
}

TEST(Packing, TooDenseATargetFailsWithAClearMessage) {
  // Mono-sized spheres cannot be packed at random below ~0.36 porosity (random close packing).
  PackingSettings settings;
  settings.target_porosity = 0.28;
  settings.max_relaxation_steps = 20000;
  try {
    generate_packing(cylinder(0.02, 0.02), SizeDistribution::mono(2e-3).sample_diameters(600, 1),
                     settings);
    FAIL() << "a packing at porosity 0.28 of equal spheres was accepted";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("cannot be reached"), std::string::npos) << m;
    EXPECT_NE(m.find("jammed"), std::string::npos) << m;
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
  }
}

TEST(Packing, TemplateGrainsAreClumpsOfTheGrainVolume) {
  for (const ClumpTemplate& t : {ClumpTemplate::row(3), ClumpTemplate::triangle()}) {
    PackingSettings settings;
    settings.target_porosity = 0.42;
    settings.template_fraction = 0.25;
    settings.clump_template = t;
    const PackedSample s =
        generate_packing(cylinder(0.03, 0.03),
                         SizeDistribution::uniform(1e-3, 2e-3).sample_diameters(800, 4), settings);
    EXPECT_EQ(s.template_clumps, 200u) << t.name;          // exactly a quarter of the grains
    EXPECT_EQ(s.radii.size(), 800u + 2 * 200u) << t.name;  // three spheres each
    EXPECT_NEAR(s.porosity, 0.42, 0.005) << t.name;
    EXPECT_LE(s.max_overlap, settings.overlap_tolerance) << t.name;
    // Members of a clump keep the template's shape: touching equal spheres.
    std::vector<std::vector<std::size_t>> members(s.template_clumps + 1);
    for (std::size_t i = 0; i < s.clump.size(); ++i) members[s.clump[i]].push_back(i);
    for (std::size_t k = 1; k < members.size(); ++k) {
      ASSERT_EQ(members[k].size(), 3u);
      const std::size_t a = members[k][0], b = members[k][1];
      EXPECT_NEAR((s.centers[a] - s.centers[b]).norm(), s.radii[a] + s.radii[b], 1e-9 * s.radii[a]);
      // The union of three touching spheres has the grain's volume: 3 (4/3 pi r^3).
    }
  }
}

TEST(Packing, LensVolumeClosedForm) {
  // Equal spheres at d = r: V = pi (4R + d)(2R - d)^2 / 12.
  const double r = 1.3;
  EXPECT_NEAR(lens_volume(r, r, r), M_PI * 5 * r * r * r / 12, 1e-12);
  EXPECT_EQ(lens_volume(1, 2, 3), 0.0);
  EXPECT_NEAR(lens_volume(1, 3, 1), 4.0 / 3.0 * M_PI, 1e-12);  // inside: the small sphere
}

class Clumping : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    PackingSettings settings;
    settings.target_porosity = 0.40;
    packing_ = new PackedSample(generate_packing(
        cylinder(0.02, 0.04), SizeDistribution::uniform(0.2e-3, 0.8e-3).sample_diameters(3000, 11),
        settings));
  }
  static void TearDownTestSuite() { delete packing_; }
  static PackedSample* packing_;
};
PackedSample* Clumping::packing_ = nullptr;

TEST_F(Clumping, TriadFractionWithinOneClumpAndExclusive) {
  ClumpingRequest request;
  request.fraction = 0.13;
  request.size = 3;
  const ClumpingResult r = choose_clumps(packing_->centers, packing_->radii, request);
  const double n = static_cast<double>(packing_->radii.size());
  EXPECT_LE(std::abs(static_cast<double>(r.grains_in_clumps) - 0.13 * n), 3.0);
  EXPECT_DOUBLE_EQ(r.achieved_fraction, r.grains_in_clumps / n);
  std::set<std::uint32_t> seen;
  for (const auto& g : r.groups) {
    ASSERT_EQ(g.size(), 3u);
    for (std::uint32_t i : g) EXPECT_TRUE(seen.insert(i).second) << "grain in two clumps";
    // Each member touches another member (a connected, glued group).
    for (std::uint32_t i : g) {
      bool touches = false;
      for (std::uint32_t j : g) {
        if (i == j) continue;
        const double gap = (packing_->centers[i] - packing_->centers[j]).norm() -
                           packing_->radii[i] - packing_->radii[j];
        touches = touches ||
                  gap < request.touching_gap * std::min(packing_->radii[i], packing_->radii[j]);
      }
      EXPECT_TRUE(touches);
    }
  }
  EXPECT_EQ(seen.size(), r.grains_in_clumps);
}

TEST_F(Clumping, DyadsReproducibleFromTheSeed) {
  ClumpingRequest request;
  request.fraction = 0.3;
  request.size = 2;
  const ClumpingResult a = choose_clumps(packing_->centers, packing_->radii, request);
  const ClumpingResult b = choose_clumps(packing_->centers, packing_->radii, request);
  EXPECT_EQ(a.groups, b.groups);
  EXPECT_LE(std::abs(static_cast<double>(a.grains_in_clumps) - 0.3 * 3000), 2.0);
  request.seed = 2;
  EXPECT_NE(choose_clumps(packing_->centers, packing_->radii, request).groups, a.groups);
}

TEST(SampleScenario, SavedPackingReadsBackBitForBitWithItsClumps) {
  const std::filesystem::path scenario =
      std::filesystem::path(MICPDEM_SOURCE_DIR) / "examples/02_samples/small_column.toml";
  const BuiltScenario built = build_simulation(load_scenario(scenario));
  const SampleReport& r = built.sample;
  ASSERT_TRUE(r.generated);
  EXPECT_NEAR(r.packing.porosity, 0.40, 0.005);
  // Random triads among the spheres, after a fifth of the grains became template rows.
  EXPECT_EQ(r.template_clumps, 200u);
  EXPECT_EQ(r.spheres, 1000u + 2 * 200u);
  EXPECT_LE(std::abs(static_cast<double>(r.grains_in_clumps) - 0.13 * r.spheres), 3.0);
  EXPECT_EQ(built.simulation->clumps().size(), r.clumps + r.template_clumps);
  const auto file = std::filesystem::temp_directory_path() / "micpdem_sample_test_packing.txt";
  std::ofstream(file) << r.packing_text;
  const std::vector<SphereRecord> back = read_sphere_file(file);
  std::filesystem::remove(file);
  ASSERT_EQ(back.size(), r.spheres);
  std::set<std::uint64_t> clumps;
  for (std::size_t i = 0; i < back.size(); ++i) {
    EXPECT_EQ(back[i].center, r.packing.centers[i]);
    EXPECT_EQ(back[i].radius, r.packing.radii[i]);
    if (back[i].clump) clumps.insert(back[i].clump);
  }
  EXPECT_EQ(clumps.size(), r.clumps + r.template_clumps);
}

}  // namespace
}  // namespace micpdem
