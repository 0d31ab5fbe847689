// Checks of inputs that are not single keys: overlapping spheres of a particle file, the result
// folder of a run (docs/reliability.md).
#include <gtest/gtest.h>

#include <fstream>
#include <random>

#include "core/error.hpp"
#include "core/temporary_folder.hpp"
#include "io/build.hpp"
#include "io/result_folder.hpp"

namespace micpdem {
namespace {

TEST(WorstOverlap, EqualsTheBruteForcePairSearch) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> position(0.0, 0.02), radius(0.0002, 0.001);
  std::vector<SphereRecord> spheres;
  for (int i = 0; i < 400; ++i) {
    spheres.push_back({Vec3(position(rng), position(rng), position(rng)), radius(rng),
                       static_cast<std::uint64_t>(i % 7 == 0 ? 1 : 0), std::size_t(i + 1)});
  }
  double brute = 0;
  for (std::size_t i = 0; i < spheres.size(); ++i) {
    for (std::size_t j = i + 1; j < spheres.size(); ++j) {
      const SphereRecord& a = spheres[i];
      const SphereRecord& b = spheres[j];
      if (a.clump > 0 && a.clump == b.clump) continue;
      const double d = (a.center - b.center).norm();
      brute = std::max(brute, (a.radius + b.radius - d) / std::min(a.radius, b.radius));
    }
  }
  const SphereOverlap worst = worst_overlap(spheres);
  EXPECT_GT(brute, 0.0);
  EXPECT_DOUBLE_EQ(worst.relative, brute);
  EXPECT_LT(worst.a, worst.b);
  EXPECT_FALSE(worst.duplicate);
}

TEST(WorstOverlap, FindsADuplicateFarFromTheRest) {
  std::vector<SphereRecord> spheres = {{Vec3(0, 0, 0), 0.001},
                                       {Vec3(1e6, 0, 0), 0.001},
                                       {Vec3(0.01, 0, 0), 0.001},
                                       {Vec3(1e6, 0, 0), 0.001}};
  const SphereOverlap worst = worst_overlap(spheres);
  EXPECT_TRUE(worst.duplicate);
  EXPECT_EQ(worst.a, 1u);
  EXPECT_EQ(worst.b, 3u);
  EXPECT_DOUBLE_EQ(worst.relative, 2.0);
}

TEST(ResultFolder, OverwriteDeletesOnlyTheListedAndMicpdemFiles) {
  TemporaryFolder folder("micpdem-result-folder");
  const std::filesystem::path out = folder.path();
  auto touch = [&](const std::string& name) { std::ofstream(out / name) << "x"; };
  touch("notes.txt");
  EXPECT_NO_THROW(check_result_folder(out, false));  // a user's file only
  {
    RunFileList list(out);
    touch("summary.json");
    touch("compression.csv");
    list.write();
  }
  touch("particles_000000100.vtu");  // written after the last list: known by its name
  touch("particles_notes.vtu");      // not a micpdem name
  EXPECT_THROW(check_result_folder(out, false), InputError);
  EXPECT_NO_THROW(check_result_folder(out, true));
  EXPECT_EQ(remove_previous_results(out), 4u);  // summary, compression, snapshot, the list
  EXPECT_TRUE(std::filesystem::exists(out / "notes.txt"));
  EXPECT_TRUE(std::filesystem::exists(out / "particles_notes.vtu"));
  EXPECT_FALSE(std::filesystem::exists(out / "compression.csv"));
  EXPECT_NO_THROW(check_result_folder(out, false));
}

}  // namespace
}  // namespace micpdem
