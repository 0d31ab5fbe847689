// Sweeps: key paths into a scenario's TOML, the enumeration of cases, value texts, file names
// made absolute, and the up-front checks of load_sweep.
#include "io/sweep.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <stdexcept>

#include "core/error.hpp"

using namespace micpdem;

namespace {

toml::table parse(const std::string& text) {
  return toml::parse(text);
}

const std::string kScenario = R"(
[simulation]
local_damping = 0.2
[stop]
max_steps = 10
[[material]]
name = "sand"
density = 2650.0
contact_modulus = 1e7
[[material]]
name = "glass"
density = 2500.0
contact_modulus = 2e7
[[particles]]
type = "sphere"
material = "sand"
center = [0, 0, 0.01]
radius = 0.001
)";

class SweepFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    folder_ = std::filesystem::temp_directory_path() /
              ("micpdem_sweep_test_" +
               std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    std::filesystem::create_directories(folder_);
  }
  void TearDown() override { std::filesystem::remove_all(folder_); }
  std::filesystem::path write(const std::string& sweep) {
    const auto path = folder_ / "s.toml";
    std::ofstream(path) << kScenario << "[sweep]\n" << sweep;
    return path;
  }
  std::string error_of(const std::string& sweep) {
    const auto path = write(sweep);
    try {
      load_sweep(path);
    } catch (const InputError& e) {
      const std::string m = e.what();
      EXPECT_EQ(m.find('\n'), std::string::npos) << m;
      EXPECT_EQ(m.rfind(path.string() + ": [sweep]", 0), 0u) << m;
      return m;
    }
    ADD_FAILURE() << "no error for " << sweep;
    return "";
  }
  std::filesystem::path folder_;
};

}  // namespace

TEST(KeyPath, SetsExistingAndNewKeysThroughTablesAndArrays) {
  toml::table t = parse(kScenario);
  set_key_path(t, "simulation.local_damping", toml::value<double>(0.7));
  EXPECT_EQ(t["simulation"]["local_damping"].value<double>(), 0.7);
  // Index and name select the same [[material]] table.
  set_key_path(t, "material.1.density", toml::value<double>(2400.0));
  EXPECT_EQ(t["material"][1]["density"].value<double>(), 2400.0);
  set_key_path(t, "material.sand.friction_angle_deg", toml::value<std::int64_t>(25));
  EXPECT_EQ(t["material"][0]["friction_angle_deg"].value<std::int64_t>(), 25);
  EXPECT_FALSE(t["material"][1]["friction_angle_deg"]);
  // A missing table on the way is created; an array element is replaced.
  set_key_path(t, "sample.clumps.fraction", toml::value<double>(0.13));
  EXPECT_EQ(t["sample"]["clumps"]["fraction"].value<double>(), 0.13);
  set_key_path(t, "particles.0.center.2", toml::value<double>(0.02));
  EXPECT_EQ(t["particles"][0]["center"][2].value<double>(), 0.02);
  EXPECT_EQ(t["particles"][0]["center"].as_array()->size(), 3u);
  // Strings and whole arrays are values too.
  set_key_path(t, "particles.0.type", toml::value<std::string>("lattice"));
  EXPECT_EQ(t["particles"][0]["type"].value<std::string>(), "lattice");
  toml::array gravity{0.0, 0.0, -5.0};
  set_key_path(t, "simulation.gravity", gravity);
  EXPECT_EQ(t["simulation"]["gravity"][2].value<double>(), -5.0);
}

TEST(KeyPath, RefusesPathsThatCannotBeFollowed) {
  toml::table t = parse(kScenario);
  const toml::value<double> v(1.0);
  EXPECT_THROW(set_key_path(t, "material.2.density", v), std::invalid_argument);
  EXPECT_THROW(set_key_path(t, "material.clay.density", v), std::invalid_argument);
  EXPECT_THROW(set_key_path(t, "simulation.local_damping.x", v), std::invalid_argument);
  EXPECT_THROW(set_key_path(t, "material", v), std::invalid_argument);    // an array of tables
  EXPECT_THROW(set_key_path(t, "simulation", v), std::invalid_argument);  // a table
  EXPECT_THROW(set_key_path(t, "simulation..x", v), std::invalid_argument);
  EXPECT_THROW(set_key_path(t, "particles.0.center.3", v), std::invalid_argument);
  try {
    set_key_path(t, "material.5.density", v);
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("index 0-1 or a name (sand, glass)"), std::string::npos)
        << e.what();
  }
}

TEST(Combinations, LastIndexVariesFastest) {
  const auto c = sweep_combinations({2, 3});
  const std::vector<std::vector<std::size_t>> expected = {{0, 0}, {0, 1}, {0, 2},
                                                          {1, 0}, {1, 1}, {1, 2}};
  EXPECT_EQ(c, expected);
  EXPECT_EQ(sweep_combinations({3}).size(), 3u);
  EXPECT_EQ(sweep_combinations({2, 1, 4, 3}).size(), 24u);
  const auto four = sweep_combinations({2, 1, 4, 3});
  EXPECT_TRUE(std::is_sorted(four.begin(), four.end()));  // lexicographic
  EXPECT_TRUE(sweep_combinations({}).empty());
  EXPECT_TRUE(sweep_combinations({2, 0}).empty());
}

TEST(ValueText, TomlAndCsvForms) {
  EXPECT_EQ(toml_value_text(toml::value<double>(0.1)), "0.1");
  EXPECT_EQ(toml_value_text(toml::value<std::int64_t>(25)), "25");
  EXPECT_EQ(toml_value_text(toml::value<std::string>("triad")), "\"triad\"");
  EXPECT_EQ(toml_value_text(toml::array{0.0, 0.5, -9.81}), "[0, 0.5, -9.81]");
  EXPECT_EQ(csv_value_text(toml::value<std::string>("a,b")), "a;b");
  EXPECT_EQ(csv_value_text(toml::array{0.0, 0.5, -9.81}), "0 0.5 -9.81");
  EXPECT_EQ(csv_value_text(toml::value<bool>(true)), "true");
}

TEST(ScenarioPaths, RelativeFileNamesBecomeAbsoluteOthersStay) {
  toml::table t = parse(R"(
[[particles]]
type = "file"
file = "data/grains.txt"
[[particles]]
type = "file"
file = "/abs/grains.txt"
[bonds]
table = "../shared/bonds.csv"
[sample.distribution]
file = "sieve.csv"
[simulation]
name = "relative/looking"
)");
  make_scenario_paths_absolute(t, "/srv/study/case");
  EXPECT_EQ(t["particles"][0]["file"].value<std::string>(), "/srv/study/case/data/grains.txt");
  EXPECT_EQ(t["particles"][1]["file"].value<std::string>(), "/abs/grains.txt");
  EXPECT_EQ(t["bonds"]["table"].value<std::string>(), "/srv/study/shared/bonds.csv");
  EXPECT_EQ(t["sample"]["distribution"]["file"].value<std::string>(), "/srv/study/case/sieve.csv");
  EXPECT_EQ(t["simulation"]["name"].value<std::string>(), "relative/looking");
}

TEST_F(SweepFiles, CasesInTheOrderWrittenWithTheValuesSet) {
  // Written z before a: the order of the file counts, not the alphabet.
  const auto path = write(
      "\"simulation.local_damping\" = [0.1, 0.5]\n"
      "material.glass.density = [2400, 2450, 2500]\n");
  const SweepPlan plan = load_sweep(path);
  ASSERT_EQ(plan.parameters.size(), 2u);
  EXPECT_EQ(plan.parameters[0].path, "simulation.local_damping");
  EXPECT_EQ(plan.parameters[1].path, "material.glass.density");
  ASSERT_EQ(plan.cases.size(), 6u);
  EXPECT_FALSE(plan.base.contains("sweep"));
  // Case 4 = (damping index 1, density index 1); its text loads back with those values.
  const toml::table c = toml::parse(case_scenario_text(plan, 4));
  EXPECT_EQ(c["simulation"]["local_damping"].value<double>(), 0.5);
  EXPECT_EQ(c["material"][1]["density"].value<std::int64_t>(), 2450);
  EXPECT_EQ(c["material"][0]["density"].value<double>(), 2650.0);
  EXPECT_FALSE(c.contains("sweep"));
}

TEST_F(SweepFiles, BadSweepsNameTheKeyValueAndWhatIsValid) {
  EXPECT_NE(error_of("\"simulation.dampng\" = [0.1]").find("unknown key 'dampng'"),
            std::string::npos);
  EXPECT_NE(error_of("\"simulation.local_damping\" = []").find("at least one value"),
            std::string::npos);
  EXPECT_NE(error_of("\"simulation.local_damping\" = [0.1, 1.5]").find("= 1.5"), std::string::npos);
  EXPECT_NE(error_of("\"material.0.density\" = [\"heavy\"]").find("must be a number > 0"),
            std::string::npos);
  EXPECT_NE(error_of("\"material.2.density\" = [1]").find("index 0-1"), std::string::npos);
  EXPECT_NE(error_of("\"simulation.local_damping\" = 0.1").find("must be an array"),
            std::string::npos);
  EXPECT_NE(error_of("\"stop.max_steps\" = [{a = 1}]").find("not tables"), std::string::npos);
}
