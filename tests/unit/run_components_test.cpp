// Run components (run/components.hpp) in-process: the registry makes the enabled ones in order,
// refuses tables that exclude each other, and a bonded UCS driven through the interface alone
// creates its bonds, reports its phase and fraction, and writes its results and summary block.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/error.hpp"
#include "io/build.hpp"
#include "io/scenario.hpp"
#include "run/components.hpp"
#include "sim/simulation.hpp"

namespace micpdem {
namespace {

const char* const kBondedColumn = R"(
[simulation]
seed = 3
gravity = [0, 0, -9.81]
local_damping = 0.4
[[material]]
name = "grain"
density = 2650.0
contact_modulus = 5e7
stiffness_ratio = 0.3
friction_angle_deg = 30
[[particles]]
type = "lattice"
material = "grain"
lower = [-0.003, -0.003, 0.001]
upper = [0.003, 0.003, 0.011]
spacing = 0.0021
jitter = 0.00005
radius = 0.001
[bonds]
parameters = "explicit"
normal_cohesion = 1e5
shear_cohesion = 1e5
contact_modulus = 5e7
stiffness_ratio = 0.3
friction_angle_deg = 30
interaction_distance_factor = 1.1
[[wall]]
name = "floor"
type = "plane"
point = [0, 0, 0]
normal = [0, 0, 1]
material = "grain"
[[wall]]
name = "platen"
type = "plane"
point = [0, 0, 0.015]
normal = [0, 0, -1]
material = "grain"
[compression]
top = "platen"
bottom = "floor"
remove_at_start = []
start_time = 0.0
strain_rate = 5.0
max_axial_strain = 0.05
record_interval = 50
)";

std::vector<std::string> names_of(const std::vector<std::unique_ptr<RunComponent>>& components) {
  std::vector<std::string> names;
  for (const auto& c : components) names.push_back(c->name());
  return names;
}

TEST(RunComponents, RegistryOrderAndExclusions) {
  const Scenario scenario = load_scenario_text(kBondedColumn, "column.toml");
  BuiltScenario built = build_simulation(scenario);
  RunLogLines log;
  RunContext context{scenario, built, *built.simulation, "column.toml", log};
  EXPECT_EQ(names_of(make_run_components(context)),
            (std::vector<std::string>{"bonds", "compression"}));

  Scenario both = scenario;
  both.heap.enabled = both.slump.enabled = true;
  RunContext both_context{both, built, *built.simulation, "column.toml", log};
  try {
    make_run_components(both_context);
    FAIL() << "heap and slump together were accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("[heap] and [slump] cannot both run"), std::string::npos)
        << e.what();
  }
}

TEST(RunComponents, BondedCompressionThroughTheInterface) {
  const Scenario scenario = load_scenario_text(kBondedColumn, "column.toml");
  BuiltScenario built = build_simulation(scenario);
  Simulation& sim = *built.simulation;
  RunLogLines log;
  RunContext context{scenario, built, sim, "column.toml", log};
  auto components = make_run_components(context);
  ASSERT_EQ(components.size(), 2u);
  auto* loading = dynamic_cast<LoadingTest*>(components[1].get());
  ASSERT_NE(loading, nullptr);
  EXPECT_FALSE(loading->latest_load().has_value());

  std::optional<std::string> stop;
  for (int i = 0; i < 600 && !stop; ++i) {
    for (const auto& c : components) c->before_step(sim);
    if (i == 0) EXPECT_GT(sim.bonds().size(), 0u) << "bonds not created before the first step";
    sim.step();
    for (const auto& c : components) {
      if (auto done = c->after_step(sim)) stop = done;
    }
  }
  // The components print nothing themselves: their lines are in the run log.
  ASSERT_FALSE(log.info_lines.empty());
  EXPECT_NE(log.info_lines[0].find("bonds created"), std::string::npos) << log.info_lines[0];
  // strain_rate 5 /s is far from quasi-static: the test's one warning comes through the log.
  ASSERT_EQ(log.warnings.size(), 1u);
  EXPECT_EQ(log.warnings[0].rfind("inertial number ", 0), 0u) << log.warnings[0];
  const std::optional<LoadPoint> load = loading->latest_load();
  ASSERT_TRUE(load.has_value());
  EXPECT_GT(load->rows, 1u);
  EXPECT_GT(load->strain, 0.0);
  const std::optional<ComponentProgress> progress = components[1]->progress();
  ASSERT_TRUE(progress.has_value());
  if (stop) {
    EXPECT_EQ(stop->rfind("compression test: ", 0), 0u) << *stop;
  } else {
    EXPECT_EQ(progress->phase, "compressing");
    EXPECT_NEAR(progress->fraction, load->strain / 0.05, 1e-12);
  }

  const std::filesystem::path folder =
      std::filesystem::temp_directory_path() / "micpdem_run_components_test";
  std::filesystem::remove_all(folder);
  std::filesystem::create_directories(folder);
  nlohmann::json summary;
  std::vector<std::string> warnings;
  for (const auto& c : components) c->finish(sim, folder, summary, warnings);
  EXPECT_TRUE(std::filesystem::exists(folder / "compression.csv"));
  EXPECT_TRUE(std::filesystem::exists(folder / "cracks.csv"));
  EXPECT_GT(summary["compression"]["peak_stress"].get<double>(), 0.0);
  EXPECT_EQ(summary["bonds"]["created"].get<std::size_t>(), sim.bonds().size());
  std::filesystem::remove_all(folder);
}

}  // namespace
}  // namespace micpdem
