// The heap procedure's options (docs/heap.md): a floor with its own material (floor_material) and
// the profile read at a given time after the mould goes (profile_time_after_removal).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/error.hpp"
#include "io/scenario.hpp"
#include "lab/heap.hpp"
#include "sim/simulation.hpp"

using namespace micpdem;

namespace {

constexpr double kRadius = 1e-3, kDensity = 2500.0, kModulus = 1e6, kGravity = 9.81;

Material named(const std::string& name, double friction_deg, double modulus = kModulus) {
  Material m;
  m.name = name;
  m.density = kDensity;
  m.contact_modulus = modulus;
  m.stiffness_ratio = 0.3;
  m.friction_angle = friction_deg * M_PI / 180.0;
  return m;
}

Wall plane(const std::string& name, const Vec3& origin, const Vec3& normal) {
  Wall w;
  w.name = name;
  w.shape = WallShape::kPlane;
  w.origin = origin;
  w.normal = normal;
  return w;
}

Wall mould(double radius) {
  Wall w;
  w.name = "mould";
  w.shape = WallShape::kCylinder;
  w.radius = radius;
  w.height = 0.02;
  return w;
}

// Spheres resting on the floor z = 0 at their static overlap (E R against a wall), in a mould of
// radius 10 mm; `v` is the initial velocity of each. Time step a tenth of sqrt(m / k).
Simulation resting_spheres(MaterialTable materials, int per_side, const Vec3& v) {
  const double mass = kDensity * 4.0 / 3.0 * M_PI * std::pow(kRadius, 3);
  const double overlap = mass * kGravity / (kModulus * kRadius);
  ParticleStore p;
  for (int i = 0; i < per_side; ++i) {
    for (int j = 0; j < per_side; ++j) {
      p.add(Vec3((i - 0.5 * (per_side - 1)) * 3 * kRadius, (j - 0.5 * (per_side - 1)) * 3 * kRadius,
                 kRadius - overlap),
            kRadius, kDensity, 0, v);
    }
  }
  SimulationSettings s;
  s.time_step = 0.1 * std::sqrt(mass / (kModulus * kRadius));
  s.gravity = Vec3(0, 0, -kGravity);
  return Simulation(std::move(materials), std::move(p),
                    {mould(0.01), plane("bottom", Vec3::Zero(), Vec3::UnitZ())}, s);
}

// A sphere sliding on the floor at 0.1 m/s for 10 ms: the floor's friction decides whether it
// slows down (to 5/7 of the speed, rolling, after 5 ms at 30 deg) or keeps its speed.
double speed_after_slide(const std::string& floor_material) {
  Simulation sim = resting_spheres(MaterialTable({named("sand", 30), named("ice", 0)}), 1,
                                   Vec3(0.1, 0, 0));
  HeapConfig config;
  config.floor_material = floor_material;
  HeapTest heap(config, sim);
  const MaterialIndex expected = floor_material == "ice" ? 1 : 0;
  EXPECT_EQ(sim.walls()[1].material, expected);
  EXPECT_EQ(sim.walls()[0].material, 0);  // the mould keeps its material
  while (sim.time() < 0.01) sim.step();
  return sim.particles().velocity[0].x();
}

}  // namespace

TEST(HeapProcedure, FloorMaterialReplacesTheFloorsFriction) {
  EXPECT_NEAR(speed_after_slide("ice"), 0.1, 1e-9);         // frictionless: no deceleration
  EXPECT_NEAR(speed_after_slide("sand"), 0.1 * 5 / 7, 2e-3);  // slid, then rolls
}

TEST(HeapProcedure, FloorMaterialMustExistAndNotBeStifferThanTheGrains) {
  Simulation sim = resting_spheres(
      MaterialTable({named("sand", 30), named("steel", 30, 100 * kModulus)}), 1, Vec3::Zero());
  HeapConfig config;
  config.floor_material = "glass";
  try {
    HeapTest heap(config, sim);
    FAIL() << "an unknown floor material was accepted";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("floor_material"), std::string::npos) << m;
    EXPECT_NE(m.find("\"glass\""), std::string::npos) << m;
    EXPECT_NE(m.find("sand, steel"), std::string::npos) << m;
  }
  config.floor_material = "steel";
  try {
    HeapTest heap(config, sim);
    FAIL() << "a floor stiffer than the grains was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("contact_modulus"), std::string::npos) << e.what();
  }
}

// Nine spheres at rest on the floor: the profile converges at the second fit (0.04 s after the
// mould goes); with profile_time_after_removal = 0.07 s the test runs on and reads it then.
TEST(HeapProcedure, ProfileIsReadAtTheGivenTimeAfterRemoval) {
  auto run = [](double profile_time) {
    Simulation sim = resting_spheres(MaterialTable({named("sand", 30)}), 3, Vec3::Zero());
    HeapConfig config;
    config.settle_min_time = 0.01;
    config.settle_max_time = 0.02;
    config.check_interval = 10;
    config.measure_interval = 0.02;
    config.bin_width = kRadius;
    config.profile_time_after_removal = profile_time;
    HeapTest heap(config, sim);
    while (!heap.update(sim)) sim.step();
    EXPECT_GT(heap.lift_time(), 0.0);
    return std::make_pair(heap.end_reason(),
                          heap.measurements().back().time - heap.lift_time());
  };
  const auto [at_rest_reason, at_rest_time] = run(0);
  EXPECT_EQ(at_rest_reason, "profile converged");
  EXPECT_NEAR(at_rest_time, 0.04, 1e-3);
  const auto [fixed_reason, fixed_time] = run(0.07);
  EXPECT_EQ(fixed_reason, "profile_time_after_removal reached");
  EXPECT_GE(fixed_time, 0.07);
  EXPECT_LT(fixed_time, 0.07 + 1e-4);  // within a step (dt ~ 1e-5 s)
}

// A mould lifted slowly (0.1 s to clear the spheres, five measure intervals): the fits then come
// one interval apart, not one per step until they have caught up with the start of the lift
// (two fits a step apart always agree, so a resting heap "converged" the step after it was clear).
TEST(HeapProcedure, LiftedMouldFitsComeOneIntervalApart) {
  Simulation sim = resting_spheres(MaterialTable({named("sand", 30)}), 3, Vec3::Zero());
  HeapConfig config;
  config.settle_min_time = 0.01;
  config.settle_max_time = 0.02;
  config.check_interval = 10;
  config.measure_interval = 0.02;
  config.bin_width = kRadius;
  config.lift_speed = 0.02;  // m/s: the lower end passes the 2 mm spheres after 0.1 s
  HeapTest heap(config, sim);
  while (!heap.update(sim)) sim.step();
  EXPECT_EQ(heap.end_reason(), "profile converged");
  const auto& m = heap.measurements();
  ASSERT_GE(m.size(), 2u);
  EXPECT_GT(m.front().time - heap.lift_time(), 0.1);
  for (std::size_t i = 1; i < m.size(); ++i) {
    EXPECT_GT(m[i].time - m[i - 1].time, 0.019) << "fit " << i;
  }
}

TEST(HeapProcedure, ScenarioKeysAreReadAndChecked) {
  const auto folder = std::filesystem::temp_directory_path() /
                      ("micpdem_heap_procedure_" +
                       std::to_string(::testing::UnitTest::GetInstance()->random_seed()));
  std::filesystem::create_directories(folder);
  const std::string base = R"(
[[material]]
name = "sand"
density = 2650.0
contact_modulus = 1e7
[[material]]
name = "board"
density = 2650.0
contact_modulus = 1e7
friction_angle_deg = 20
[[particles]]
type = "sphere"
center = [0, 0, 0.002]
radius = 0.001
material = "sand"
[[wall]]
name = "bottom"
type = "plane"
point = [0, 0, 0]
material = "sand"
[[wall]]
name = "mould"
type = "cylinder"
base_center = [0, 0, 0]
radius = 0.01
height = 0.02
material = "sand"
[heap]
)";
  auto load = [&](const std::string& heap_keys) {
    const auto path = folder / "s.toml";
    std::ofstream(path) << base << heap_keys;
    return load_scenario(path);
  };
  const Scenario s = load("floor_material = \"board\"\nprofile_time_after_removal = 2.5\n");
  EXPECT_EQ(s.heap.floor_material, "board");
  EXPECT_DOUBLE_EQ(s.heap.profile_time_after_removal, 2.5);
  EXPECT_EQ(load("").heap.floor_material, "");
  EXPECT_EQ(load("").heap.profile_time_after_removal, 0.0);
  for (const auto& [keys, fragment] :
       {std::pair<std::string, std::string>{"floor_material = \"felt\"\n", "one of board, sand"},
        {"profile_time_after_removal = -1\n", ">= 0"}}) {
    try {
      load(keys);
      ADD_FAILURE() << "accepted " << keys;
    } catch (const InputError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find("[heap]"), std::string::npos) << m;
      EXPECT_NE(m.find(fragment), std::string::npos) << m;
    }
  }
  std::filesystem::remove_all(folder);
}
