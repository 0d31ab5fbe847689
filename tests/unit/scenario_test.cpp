// Scenario parsing and validation: good files load, bad ones fail with one line naming the file,
// the key, the value and what is valid.
#include "io/scenario.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/error.hpp"
#include "bonds/strength_spread.hpp"
#include "io/build.hpp"

using namespace micpdem;

namespace {

class ScenarioFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    folder_ = std::filesystem::temp_directory_path() /
              ("micpdem_scenario_test_" +
               std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" +
               ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(folder_);
  }
  void TearDown() override { std::filesystem::remove_all(folder_); }

  std::filesystem::path write(const std::string& name, const std::string& text) {
    const auto path = folder_ / name;
    std::ofstream(path) << text;
    return path;
  }
  // Expects load + build to fail with a one-line message containing every fragment.
  void expect_error(const std::string& toml, std::initializer_list<std::string> fragments,
                    bool names_scenario = true) {
    const auto path = write("s.toml", toml);
    try {
      build_simulation(load_scenario(path));
      FAIL() << "expected an InputError for:\n" << toml;
    } catch (const InputError& e) {
      const std::string message = e.what();
      EXPECT_EQ(message.find('\n'), std::string::npos) << message;
      if (names_scenario) EXPECT_NE(message.find(path.string()), std::string::npos) << message;
      for (const std::string& f : fragments)
        EXPECT_NE(message.find(f), std::string::npos) << message;
    }
  }

  std::filesystem::path folder_;
};

const std::string kMaterial = R"(
[[material]]
name = "sand"
density = 2650.0
contact_modulus = 1e7
stiffness_ratio = 0.3
friction_angle_deg = 30
)";

const std::string kValid = R"(
[simulation]
time_step = 1e-6
[stop]
max_steps = 10
)" + kMaterial + R"(
[[particles]]
type = "sphere"
center = [0, 0, 0.002]
radius = 0.001
material = "sand"
[[wall]]
type = "plane"
point = [0, 0, 0]
normal = [0, 0, 2]
material = "sand"
)";

}  // namespace

TEST_F(ScenarioFiles, ValidScenarioLoadsWithDefaultsAndUnits) {
  const Scenario s = load_scenario(write("ok.toml", kValid));
  ASSERT_EQ(s.materials.size(), 1u);
  EXPECT_NEAR(s.materials[0].friction_angle, M_PI / 6, 1e-15);  // degrees in, radians inside
  EXPECT_EQ(s.stop.max_steps, 10u);
  EXPECT_EQ(s.walls[0].wall.normal, Vec3(0, 0, 1));  // normalised
  const BuiltScenario b = build_simulation(s);
  EXPECT_EQ(b.simulation->particles().size(), 1u);
  EXPECT_DOUBLE_EQ(b.simulation->time_step(), 1e-6);
}

TEST_F(ScenarioFiles, UnknownKeyNamesTheKeyAndTheValidOnes) {
  std::string toml = kValid;
  toml.replace(toml.find("density"), 7, "densty");
  expect_error(toml, {"[[material]] #1", "missing key 'density'", "unknown key 'densty'"});
}

TEST_F(ScenarioFiles, UnknownTopLevelTable) {
  expect_error(kValid + "\n[simulaton]\nx = 1\n", {"unknown top-level key 'simulaton'"});
}

TEST_F(ScenarioFiles, TriaxialNeedsAPressureAndExcludesCompression) {
  expect_error(kValid + "\n[triaxial]\nstrain_rate = 1.0\n",
               {"[triaxial]", "'confining_pressure'"});
  expect_error(kValid + "\n[triaxial]\nconfining_pressure = -5\n",
               {"[triaxial]", "'confining_pressure'", "-5", "> 0"});
  expect_error(kValid + "\n[triaxial]\nconfining_pressure = 1e5\nmembrane_sectors = 2\n",
               {"'membrane_sectors'", "2", ">= 3"});
  expect_error(kValid + "\n[compression]\n[triaxial]\nconfining_pressure = 1e5\n",
               {"[triaxial] and [compression]"});
}

TEST_F(ScenarioFiles, SlumpNeedsWallsAndExcludesHeap) {
  expect_error(kValid + "\n[slump]\nwalls = []\n", {"[slump]", "'walls'", "non-empty"});
  expect_error(kValid + "\n[slump]\nlift_speed = 0.1\n", {"[slump]", "lift_speed"});
  expect_error(kValid + "\n[heap]\n[slump]\n", {"[heap] and [slump]"});
}

TEST_F(ScenarioFiles, WrongType) {
  std::string toml = kValid;
  toml.replace(toml.find("density = 2650.0"), 16, "density = \"heavy\"");
  expect_error(toml, {"'density'", "\"heavy\"", "> 0"});
}

TEST_F(ScenarioFiles, NegativeRadius) {
  std::string toml = kValid;
  toml.replace(toml.find("radius = 0.001"), 14, "radius = -0.001");
  expect_error(toml, {"[[particles]] #1", "'radius'", "-0.001", "> 0"});
}

TEST_F(ScenarioFiles, TimeStepAboveCritical) {
  std::string toml = kValid;
  toml.replace(toml.find("time_step = 1e-6"), 16, "time_step = 1e-3");
  expect_error(toml, {"'time_step'", "critical", "allow_time_step_above_critical"});
  // ... and the explicit override lets it through.
  toml.replace(toml.find("time_step = 1e-3"), 16,
               "time_step = 1e-3\nallow_time_step_above_critical = true");
  EXPECT_NO_THROW(build_simulation(load_scenario(write("override.toml", toml))));
}

TEST_F(ScenarioFiles, UnknownMaterialListsTheKnownOnes) {
  std::string toml = kValid;
  toml.replace(toml.find("material = \"sand\"\n[[wall]]"), 17, "material = \"clay\"");
  expect_error(toml, {"'material'", "\"clay\"", "sand"});
}

TEST_F(ScenarioFiles, MissingParticleFile) {
  const std::string toml = R"(
[stop]
max_steps = 1
)" + kMaterial + R"(
[[particles]]
file = "nowhere.txt"
material = "sand"
)";
  expect_error(toml, {"[[particles]] #1", "'file'", "nowhere.txt", "not found"});
}

TEST_F(ScenarioFiles, BadParticleFileLine) {
  write("grains.txt", "# x y z r\n0 0 0 0.001\n0.01 0 0\n");
  const std::string toml = R"(
[stop]
max_steps = 1
)" + kMaterial + R"(
[[particles]]
file = "grains.txt"
material = "sand"
)";
  // The message names the particle file and line, where the fault is.
  expect_error(toml, {"grains.txt:3", "expected 4"}, false);
}

TEST_F(ScenarioFiles, ParticleFileIsReadRelativeToTheScenario) {
  write("grains.txt", "# x y z r\n0 0 0 0.001   # first\n\n0.01 0 0 2e-3\n");
  const std::string toml = R"(
[stop]
max_steps = 1
)" + kMaterial + R"(
[[particles]]
file = "grains.txt"
material = "sand"
)";
  const BuiltScenario b = build_simulation(load_scenario(write("s.toml", toml)));
  ASSERT_EQ(b.simulation->particles().size(), 2u);
  EXPECT_DOUBLE_EQ(b.simulation->particles().radius[1], 2e-3);
  // No time step given: safety x critical.
  EXPECT_NEAR(b.simulation->time_step(), 0.3 * b.critical.value, 1e-18);
}

// A 10 x 10 mm cylinder [sample] of 2 mm grains (container walls mould, bottom, top).
const std::string kCylinderSample = R"(
[stop]
max_steps = 1
)" + kMaterial + R"(
[sample]
material = "sand"
shape = "cylinder"
diameter = 0.01
height = 0.01
porosity = 0.5
[sample.distribution]
type = "mono"
diameter = 2e-3
)";

TEST_F(ScenarioFiles, BondTimeStepAndSampleWallsInBonds) {
  const std::string sample = kCylinderSample + R"(
[bonds]
parameters = "explicit"
normal_cohesion = 1e5
shear_cohesion = 1e5
contact_modulus = 1e8
stiffness_ratio = 0.3
friction_angle_deg = 30
)";
  // A [sample]'s container walls ("bottom" here) may be named by [bonds] walls.
  const Scenario s =
      load_scenario(write("ok.toml", sample + "walls = [\"bottom\"]\ntime_step = 2e-7\n"));
  EXPECT_EQ(s.bonds.walls, std::vector<std::string>{"bottom"});
  EXPECT_DOUBLE_EQ(s.bonds.time_step, 2e-7);
  EXPECT_EQ(load_scenario(write("default.toml", sample)).bonds.time_step, 0.0);
  expect_error(sample + "time_step = -1\n", {"[bonds]", "time_step", "-1", "> 0"});
  expect_error(sample + "time_step = 1.0\n", {"[bonds]", "time_step", "critical time step"});
  expect_error(sample + "walls = [\"lid\"]\n", {"[bonds]", "lid", "mould, bottom, top"});
}

TEST_F(ScenarioFiles, NoStopCondition) {
  std::string toml = kValid;
  toml.replace(toml.find("max_steps = 10"), 14, "check_interval = 10");
  expect_error(toml, {"no stop condition"});
}

TEST_F(ScenarioFiles, InvalidToml) {
  expect_error("[simulation\n", {"not valid TOML"});
}

TEST_F(ScenarioFiles, MissingScenarioFile) {
  EXPECT_THROW(load_scenario(folder_ / "absent.toml"), InputError);
}

TEST_F(ScenarioFiles, LatticeRejectsOverlaps) {
  const std::string toml = R"(
[stop]
max_steps = 1
)" + kMaterial + R"(
[[particles]]
type = "lattice"
lower = [0, 0, 0]
upper = [0.01, 0.01, 0.01]
radius = 0.001
spacing = 0.0015
material = "sand"
)";
  expect_error(toml, {"'spacing'", "overlap"});
}

namespace {
const std::string kExplicitBonds = R"(
[bonds]
parameters = "explicit"
normal_cohesion = 1e5
shear_cohesion = 1e5
contact_modulus = 1e7
stiffness_ratio = 0.3
friction_angle_deg = 30
interaction_distance_factor = 1.05
)";
}  // namespace

TEST_F(ScenarioFiles, WallBondsAreOffByDefaultAndNamedWhenOn) {
  const Scenario off = load_scenario(write("off.toml", kValid + kExplicitBonds));
  EXPECT_TRUE(off.bonds.walls.empty());
  EXPECT_TRUE(build_simulation(off).bond_creation.walls.empty());
  std::string touching = kValid;
  touching.replace(touching.find("0.002]"), 6, "0.00101]");  // 10 um above the floor
  const Scenario on =
      load_scenario(write("on.toml", touching + kExplicitBonds + "walls = [\"wall1\"]\n"));
  const BuiltScenario b = build_simulation(on);
  ASSERT_EQ(b.bond_creation.walls.size(), 1u);
  EXPECT_EQ(b.bond_creation.walls[0], 0u);
  // The gap (10 um) is below (1.05 - 1) R: one grain-wall bond.
  EXPECT_EQ(b.simulation->create_bonds(b.bond_creation, b.bond_factory), 1u);
  EXPECT_EQ(b.simulation->wall_bonds().size(), 1u);
}

TEST_F(ScenarioFiles, WallBondToAnUnknownWallListsTheWalls) {
  expect_error(kValid + kExplicitBonds + "walls = [\"floor\"]\n",
               {"[bonds]", "'walls'", "\"floor\"", "wall1"});
  expect_error(kValid + kExplicitBonds + "walls = \"wall1\"\n", {"'walls'", "array of wall names"});
}

TEST_F(ScenarioFiles, DuplicateWallNamesAreRefused) {
  const std::string floor = R"(
[[wall]]
name = "floor"
type = "plane"
point = [0, 0, -1]
normal = [0, 0, 1]
material = "sand"
)";
  // Two [[wall]]s of one name: the first is named, the second is what collides.
  expect_error(kValid + floor + floor,
               {"[[wall]] #2", "'name'", "\"floor\"", "[[wall]] #3", "must be unique"});
  // A [[wall]] named like one of the [sample]'s container walls.
  const std::string sample = kCylinderSample + R"(
[[wall]]
name = "bottom"
type = "plane"
point = [0, 0, 0]
normal = [0, 0, 1]
material = "sand"
)";
  expect_error(sample, {"[[wall]] #1", "\"bottom\"", "[sample] container wall", "must be unique"});
}

// Prescribed motions and tracked particles: what loads, and one-line errors for what does not.
TEST_F(ScenarioFiles, PrescribedMotionAndTrackedParticles) {
  const std::string driven = R"(
[[particles]]
type = "sphere"
center = [0.01, 0, 0.002]
radius = 0.001
material = "sand"
fixed = true
motion_time = [0, 1e-3]
motion_angular_velocity = [[0, 0, 0], [0, 0, 5]]
)";
  const std::string output = "\n[output]\ntrack_particles = [0]\n";
  const Scenario s = load_scenario(write("ok.toml", kValid + driven + output));
  ASSERT_EQ(s.particles.size(), 2u);
  EXPECT_TRUE(s.particles[1].velocity_path.empty());
  EXPECT_EQ(s.particles[1].angular_velocity_path.at(0.5e-3), Vec3(0, 0, 2.5));
  const BuiltScenario b = build_simulation(s);
  EXPECT_EQ(b.tracked_particles, (std::vector<ParticleId>{0, 1}));  // tracked + the fixed one

  std::string free = driven;
  free.replace(free.find("fixed = true"), 12, "fixed = false");
  expect_error(kValid + free, {"[[particles]] #2", "motion_time", "fixed = true"});
  std::string wrong_count = driven;
  wrong_count.replace(wrong_count.find("[[0, 0, 0], [0, 0, 5]]"), 22, "[[0, 0, 5]]");
  expect_error(kValid + wrong_count,
               {"motion_angular_velocity", "must be an array of 2 vectors", "motion_time"});
  std::string not_increasing = driven;
  not_increasing.replace(not_increasing.find("[0, 1e-3]"), 9, "[1e-3, 0]");
  expect_error(kValid + not_increasing, {"motion_time", "larger than the one before"});
  std::string orphan = driven;
  orphan.replace(orphan.find("motion_time = [0, 1e-3]\n"), 24, "");
  expect_error(kValid + orphan, {"motion_angular_velocity", "needs 'motion_time'"});
  expect_error(kValid + driven + "\n[output]\ntrack_particles = [7]\n",
               {"[output] key 'track_particles' = 7", "0-1"});
  expect_error(kValid + "\n[output]\ntrack_particles = [-1]\n",
               {"track_particles", "integers >= 0"});
  std::string wall = kValid;
  wall.replace(wall.find("normal = [0, 0, 2]"), 18,
               "normal = [0, 0, 2]\nmotion_time = [0, 1]\nmotion_velocity = [[0, 0, 0], [0, 0, 1]]");
  EXPECT_EQ(load_scenario(write("wall.toml", wall)).walls[0].wall.velocity_path.at(0.25),
            Vec3(0, 0, 0.25));
}

TEST_F(ScenarioFiles, StrengthSpreadScalesStrengthsNotStiffnessesPerPair) {
  const std::string pair = kValid + R"(
[[particles]]
type = "sphere"
center = [0, 0, 0.004]
radius = 0.001
material = "sand"
)" + kExplicitBonds;
  const Scenario plain = load_scenario(write("plain.toml", pair));
  const Scenario spread =
      load_scenario(write("spread.toml", pair + "strength_weibull_modulus = 1.5\n"));
  EXPECT_EQ(plain.bonds.strength_weibull_modulus, 0.0);
  EXPECT_EQ(spread.bonds.strength_weibull_modulus, 1.5);
  const BuiltScenario a = build_simulation(plain);
  const BuiltScenario b = build_simulation(spread);
  const BondParameters p = *a.bond_factory(0, 1);
  const BondParameters q = *b.bond_factory(0, 1);
  const double factor = bond_strength_factor(spread.seed, 0, 1, 1.5);
  EXPECT_NE(factor, 1.0);
  EXPECT_DOUBLE_EQ(q.normal_adhesion, factor * p.normal_adhesion);
  EXPECT_DOUBLE_EQ(q.shear_adhesion, factor * p.shear_adhesion);
  EXPECT_DOUBLE_EQ(q.rolling_adhesion, factor * p.rolling_adhesion);
  EXPECT_DOUBLE_EQ(q.twist_adhesion, factor * p.twist_adhesion);
  EXPECT_EQ(q.normal_stiffness, p.normal_stiffness);
  EXPECT_EQ(q.shear_stiffness, p.shear_stiffness);
  EXPECT_EQ(q.rolling_stiffness, p.rolling_stiffness);
  EXPECT_DOUBLE_EQ(b.bond_factory(1, 0)->normal_adhesion, q.normal_adhesion);
}

TEST_F(ScenarioFiles, StrengthSpreadOutsideItsRangeIsRefused) {
  for (const char* value : {"0.2", "0", "-1", "1000", "\"wide\""}) {
    expect_error(kValid + kExplicitBonds + "strength_weibull_modulus = " + value + "\n",
                 {"[bonds]", "'strength_weibull_modulus'", "[0.5, 100]"});
  }
}

TEST_F(ScenarioFiles, DuctileBondsTakeTheirPlasticSeparationPerSmallerRadius) {
  const std::string pair = kValid + R"(
[[particles]]
type = "sphere"
center = [0, 0, 0.004]
radius = 0.0005
material = "sand"
)" + kExplicitBonds;
  const BuiltScenario plain = build_simulation(load_scenario(write("plain.toml", pair)));
  EXPECT_TRUE(plain.bond_factory(0, 1)->fragile);
  EXPECT_FALSE(std::isfinite(plain.bond_factory(0, 1)->max_plastic_separation));
  const BuiltScenario ductile = build_simulation(load_scenario(
      write("ductile.toml", pair + "fragile = false\nmax_plastic_separation_ratio = 0.05\n")));
  const BondParameters p = *ductile.bond_factory(0, 1);
  EXPECT_FALSE(p.fragile);
  EXPECT_DOUBLE_EQ(p.max_plastic_separation, 0.05 * 0.0005);
  const BuiltScenario unlimited =
      build_simulation(load_scenario(write("unlimited.toml", pair + "fragile = false\n")));
  EXPECT_FALSE(std::isfinite(unlimited.bond_factory(0, 1)->max_plastic_separation));
}

TEST_F(ScenarioFiles, PlasticSeparationNeedsDuctileBondsAndARange) {
  expect_error(kValid + kExplicitBonds + "max_plastic_separation_ratio = 0.1\n",
               {"[bonds]", "'max_plastic_separation_ratio'", "fragile = false"});
  expect_error(kValid + kExplicitBonds + "fragile = false\nmax_plastic_separation_ratio = -1\n",
               {"[bonds]", "'max_plastic_separation_ratio'", "[0, 10]"});
  expect_error(kValid + kExplicitBonds + "fragile = \"no\"\n", {"[bonds]", "'fragile'"});
}

namespace {

const std::string kHertzScene = R"(
[stop]
max_steps = 10
[[material]]
name = "glass"
density = 2500.0
contact_modulus = 6e10
contact_model = "hertz_mindlin"
poisson_ratio = 0.25
friction_angle_deg = 20
[[particles]]
type = "sphere"
center = [0, 0, 0.0011]
radius = 0.001
material = "glass"
[[wall]]
type = "plane"
name = "floor"
point = [0, 0, 0]
normal = [0, 0, 1]
material = "glass"
)";

}  // namespace

// contact_model = "hertz_mindlin": built with the model's parameters and the Rayleigh time step.
TEST_F(ScenarioFiles, HertzMindlinSceneBuildsWithTheRayleighTimeStep) {
  const BuiltScenario b = build_simulation(load_scenario(write("h.toml", kHertzScene)));
  EXPECT_TRUE(b.simulation->hertz_mindlin());
  const double g = 6e10 / (2.0 * 1.25), rayleigh = M_PI * 0.001 * std::sqrt(2500.0 / g) /
                                                     (0.1631 * 0.25 + 0.8766);
  EXPECT_NEAR(b.critical.value, rayleigh, 1e-12 * rayleigh);
}

TEST_F(ScenarioFiles, HertzMindlinKeysAreChecked) {
  std::string mixed = kHertzScene + R"(
[[material]]
name = "sand"
density = 2650.0
contact_modulus = 1e7
)";
  expect_error(mixed, {"every material of a scenario takes the same contact model", "'sand'"});
  std::string with_ratio = kHertzScene;
  with_ratio.replace(with_ratio.find("poisson_ratio"), 0, "stiffness_ratio = 0.3\n");
  expect_error(with_ratio, {"stiffness_ratio", "must be absent with contact_model = \"hertz_mindlin\"",
                           "it takes poisson_ratio"});
  std::string linear_poisson = kHertzScene;
  linear_poisson.replace(linear_poisson.find("contact_model = \"hertz_mindlin\"\n"),
                         std::string("contact_model = \"hertz_mindlin\"\n").size(), "");
  expect_error(linear_poisson, {"poisson_ratio", "must be absent with contact_model = \"linear\"",
                               "contact_model = \"hertz_mindlin\" takes poisson_ratio"});
  std::string bad_model = kHertzScene;
  bad_model.replace(bad_model.find("hertz_mindlin"), 13, "hertz");
  expect_error(bad_model, {"contact_model", "\"linear\"", "\"hertz_mindlin\""});
  expect_error(kHertzScene + R"(
[bonds]
parameters = "explicit"
normal_cohesion = 1e5
shear_cohesion = 1e5
contact_modulus = 1e8
stiffness_ratio = 0.3
friction_angle_deg = 30
)",
               {"[bonds] with contact_model = \"hertz_mindlin\""});
}
