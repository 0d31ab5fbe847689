// The energy health check (sim/health.hpp): the energy balance holds for gravity-driven flow
// onto a moving wall and fails for a time step far above the critical one.
#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <random>

#include "sim/health.hpp"
#include "sim/simulation.hpp"
#include "sim/time_step.hpp"
#include "small_scene.hpp"

namespace micpdem {
namespace {

using test_scenes::make_scene;

TEST(EnergyMonitor, GravityFlowOntoAMovingWallBalances) {
  Simulation sim = make_scene();
  EnergyMonitor monitor;
  for (int check = 0; check < 40; ++check) {
    sim.run_steps(50);
    const std::optional<HealthProblem> problem = monitor.check(sim, 0.5);
    EXPECT_FALSE(problem) << problem->message;
  }
  EXPECT_GT(sim.boundary_work(), 0.0);  // the rising floor pushed the grains
}

TEST(EnergyMonitor, ATimeStepFarAboveTheCriticalFails) {
  Simulation sim = make_scene(3.0);
  EnergyMonitor monitor;
  sim.run_steps(1);
  EXPECT_FALSE(monitor.check(sim, 0.5));  // the baseline
  std::optional<HealthProblem> problem;
  for (int s = 0; s < 20 && !problem; ++s) {
    sim.run_steps(5);
    problem = monitor.check(sim, 0.5);
  }
  ASSERT_TRUE(problem);
  EXPECT_EQ(problem->check, "energy");
  EXPECT_TRUE(std::isfinite(sim.kinetic_energy()));  // caught before anything overflowed
}

}  // namespace
}  // namespace micpdem
