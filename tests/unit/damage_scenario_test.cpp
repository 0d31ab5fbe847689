// [damage] keys: defaults, values read back, and one-line errors naming the file, key and value.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/error.hpp"
#include "io/scenario.hpp"

namespace micpdem {
namespace {

// The small UCS of the damage CLI test with its [damage] table replaced by `damage`.
std::filesystem::path scenario_with(const std::string& damage, const std::string& name) {
  std::ifstream in(std::string(MICPDEM_SOURCE_DIR) + "/tests/cli/ucs_damage_small.toml");
  std::stringstream text;
  text << in.rdbuf();
  std::string s = text.str();
  s = s.substr(0, s.find("\n[damage]") + 1) + damage;
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() /
      ("micpdem_damage_scenario_" + std::to_string(getpid()) + "_" + name + ".toml");
  std::ofstream(path) << s;
  return path;
}

TEST(DamageScenario, DefaultsAndValues) {
  const auto defaults = scenario_with("[damage]\n", "defaults");
  const DamageConfig d = load_scenario(defaults).damage;
  std::filesystem::remove(defaults);
  EXPECT_TRUE(d.enabled);
  EXPECT_EQ(d.levels, (std::vector<double>{0.1, 0.2, 0.5, 0.75, 1.0}));
  EXPECT_EQ(d.branch, DamageConfig::Branch::kBefore);
  EXPECT_TRUE(d.images);

  const auto set = scenario_with(
      "[damage]\nlevels = [0.3, 1]\nbranch = \"after\"\nseparation_fraction = 1.0\n"
      "strain_neighbour_factor = 2\nmap_cell_size = 0.004\nsnapshot_every_rows = 3\n"
      "images = false\n",
      "values");
  const DamageConfig e = load_scenario(set).damage;
  std::filesystem::remove(set);
  EXPECT_EQ(e.levels, (std::vector<double>{0.3, 1.0}));
  EXPECT_EQ(e.branch, DamageConfig::Branch::kAfter);
  EXPECT_EQ(e.separation_fraction, 1.0);
  EXPECT_EQ(e.strain_neighbour_factor, 2.0);
  EXPECT_EQ(e.map_cell_size, 0.004);
  EXPECT_EQ(e.snapshot_every_rows, 3u);
  EXPECT_FALSE(e.images);

  const auto off = scenario_with("", "off");
  EXPECT_FALSE(load_scenario(off).damage.enabled);
  std::filesystem::remove(off);
}

void expect_error(const std::string& damage, const std::string& fragment, const std::string& name) {
  const auto path = scenario_with(damage, name);
  try {
    load_scenario(path);
    ADD_FAILURE() << "no error for " << damage;
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    EXPECT_NE(message.find(path.string()), std::string::npos) << message;
    EXPECT_NE(message.find(fragment), std::string::npos) << message;
  }
  std::filesystem::remove(path);
}

TEST(DamageScenario, BadValuesFailWithOneLine) {
  expect_error("[damage]\nlevels = [0.5, 1.5]\n", "[damage] key 'levels' = 1.5", "level");
  expect_error("[damage]\nlevels = []\n", "[damage] key 'levels'", "empty");
  expect_error("[damage]\nbranch = \"peak\"\n", "[damage] key 'branch' = \"peak\": must be",
               "branch");
  expect_error("[damage]\nstrain_neighbour_factor = 0.5\n",
               "[damage] key 'strain_neighbour_factor' = 0.5", "factor");
  expect_error("[damage]\nsnapshot_every_rows = 0\n", "[damage] key 'snapshot_every_rows' = 0",
               "rows");
  expect_error("[damage]\ncolour = 1\n", "colour", "unknown");
}

}  // namespace
}  // namespace micpdem
