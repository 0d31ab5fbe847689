// Platen controllers (lab/controllers.hpp) on their own: the stiffness servo against a linear
// spring (closed form) and on a grain between two walls in a Simulation, and the peak stop.
#include <gtest/gtest.h>

#include <cmath>

#include "lab/controllers.hpp"
#include "sim/simulation.hpp"
#include "sim/time_step.hpp"

namespace micpdem {
namespace {

TEST(StiffnessServo, ReachesTheTargetOnASpringAtTheClosedFormRate) {
  // Platen at x above a spring of stiffness k whose force is k (x0 - x) when x < x0. With the
  // exact stiffness the error falls by (1 - gain) per step once the speed limit no longer binds.
  const double k = 2e5, x0 = 0.01, dt = 1e-5, target = 50.0;
  const StiffnessServo servo{0.5, 10.0};
  double x = x0 + 0.001;  // not touching yet: the servo comes down at max_speed
  int steps_without_contact = 0;
  for (int i = 0; i < 400; ++i) {
    const double force = x < x0 ? k * (x0 - x) : 0.0;
    const double stiffness = x < x0 ? k : 0.0;
    const double v = servo.velocity(force, target, stiffness, dt);
    EXPECT_LE(std::abs(v), servo.max_speed * (1 + 1e-12));
    if (stiffness == 0) {
      EXPECT_DOUBLE_EQ(v, -servo.max_speed);
      ++steps_without_contact;
    }
    x += v * dt;
  }
  EXPECT_NEAR(steps_without_contact, 10, 1);  // 1 mm at 10 m/s x 1e-5 s per step
  EXPECT_NEAR(k * (x0 - x), target, 0.01 * target);
  // One step from a 10 % error leaves gain x that error behind: 5 %.
  const double before = 1.1 * target;
  const double v = servo.velocity(before, target, k, dt);
  EXPECT_NEAR(before - k * v * dt, target + 0.5 * (before - target), 1e-9);
}

TEST(StiffnessServo, HoldsAGrainBetweenWallsAtTheTargetForce) {
  Material m;
  m.density = 2650;
  m.contact_modulus = 1e7;
  m.stiffness_ratio = 0.3;
  m.friction_angle = std::atan(0.5);
  MaterialTable materials({m});
  const double r = 0.001;
  ParticleStore p;
  p.add(Vec3(0, 0, r), r, 2650, 0, Vec3::Zero(), Vec3::Zero());
  std::vector<Wall> walls(2);
  walls[0].origin = Vec3::Zero();
  walls[0].normal = Vec3::UnitZ();
  walls[1].origin = Vec3(0, 0, 2.2 * r);
  walls[1].normal = -Vec3::UnitZ();
  SimulationSettings settings;
  settings.time_step = 0.2 * estimate_critical_time_step(p, materials, walls, 0.2).value;
  settings.gravity = Vec3(0, 0, -9.81);
  settings.local_damping = 0.7;
  Simulation sim(materials, std::move(p), walls, settings);
  const double weight = 2650 * 4.0 / 3.0 * M_PI * r * r * r * 9.81;
  const double target = 100 * weight;
  const StiffnessServo servo{0.3, 0.05};
  for (int i = 0; i < 20000; ++i) {
    sim.step();
    Wall& platen = sim.walls()[1];
    platen.velocity = Vec3(0, 0,
                           servo.velocity(platen.force.z(), target, wall_contact_stiffness(sim, 1),
                                          sim.time_step()));
  }
  ASSERT_GT(wall_contact_stiffness(sim, 1), 0.0);
  EXPECT_NEAR(sim.walls()[1].force.z(), target, 0.01 * target);
}

TEST(PeakStop, EndsAtTheDropAfterThePeakOrAtTheMaximumStrain) {
  PeakStop stop(0.15, 0.3, "fell");
  EXPECT_FALSE(stop.observe(100, 0.001));
  EXPECT_FALSE(stop.observe(10, 0.004));  // below 0.5 % strain a drop does not count
  EXPECT_FALSE(stop.observe(200, 0.01));
  EXPECT_FALSE(stop.observe(141, 0.02));  // 29.5 % below the peak
  const std::optional<std::string> end = stop.observe(139, 0.03);
  ASSERT_TRUE(end);
  EXPECT_EQ(*end, "fell");
  EXPECT_DOUBLE_EQ(stop.peak(), 200);

  PeakStop bursts(0.15, 0.3, "fell");  // rows that do not count: no peak, no drop
  EXPECT_FALSE(bursts.observe(500, 0.006, false));
  EXPECT_FALSE(bursts.observe(100, 0.007));
  EXPECT_EQ(bursts.peak(), 100);
  EXPECT_FALSE(bursts.observe(10, 0.008, false));
  EXPECT_EQ(bursts.observe(10, 0.15, false).value_or(""), "max_axial_strain");
  PeakStop to_the_end(0.15, 0.0, "fell");  // no drop rule
  EXPECT_FALSE(to_the_end.observe(200, 0.01));
  EXPECT_FALSE(to_the_end.observe(1, 0.149));
  EXPECT_EQ(to_the_end.observe(1, 0.15).value_or(""), "max_axial_strain");
}

}  // namespace
}  // namespace micpdem
