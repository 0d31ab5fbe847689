// The pressure membrane of the triaxial test (lab/membrane.hpp): closed-form force and volume of
// a ring of grains, redistribution over empty bins, the choice of the outermost grain, and the
// hysteresis that keeps a bin's grain.
#include "lab/membrane.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "materials/material.hpp"

namespace micpdem {
namespace {

constexpr double kPi = std::numbers::pi;

Material grain_material() {
  Material m;
  m.density = 2650;
  m.contact_modulus = 1e7;
  m.stiffness_ratio = 0.3;
  return m;
}

// `slices` rings of `per_ring` grains of radius r, centres at radius `ring` about (cx, cy), ring k
// at height (k + 0.5) dz; plus the grains in `extra`.
Simulation rings(int slices, int per_ring, double ring, double r, double dz, double cx = 0,
                 double cy = 0, const std::vector<Vec3>& extra = {}) {
  ParticleStore p;
  for (int k = 0; k < slices; ++k) {
    for (int s = 0; s < per_ring; ++s) {
      const double a = 2.0 * kPi * (s + 0.5) / per_ring;
      p.add(Vec3(cx + ring * std::cos(a), cy + ring * std::sin(a), (k + 0.5) * dz), r, 2650, 0);
    }
  }
  for (const Vec3& x : extra) p.add(x, r, 2650, 0);
  SimulationSettings settings;
  settings.time_step = 1e-6;
  settings.gravity = Vec3::Zero();
  return Simulation(MaterialTable({grain_material()}), std::move(p), {}, settings);
}

TEST(PressureMembrane, RingOfGrainsCarriesThePressureOverItsWholeSurface) {
  const int slices = 4, sectors = 12;
  const double ring = 0.01, r = 0.001, dz = 0.002, pressure = 1e5;
  Simulation sim = rings(slices, sectors, ring, r, dz, 0.003, -0.002);
  PressureMembrane m(slices, sectors);
  m.select(sim, 0.0, slices * dz);
  const auto forces = m.forces(sim, pressure, 0.0, slices * dz);
  ASSERT_EQ(forces.size(), static_cast<std::size_t>(slices * sectors));
  const double rho = ring + r;  // outer reach
  const double height = slices * dz;
  EXPECT_NEAR(m.total_radial_force(), pressure * 2 * kPi * rho * height,
              1e-12 * pressure * rho * height);
  EXPECT_NEAR(m.volume(), kPi * rho * rho * height, 1e-12 * rho * rho * height);
  for (double radius : m.slice_radius()) EXPECT_NEAR(radius, rho, 1e-12);
  EXPECT_DOUBLE_EQ(m.coverage(), 1.0);
  // Every force points inwards, towards the ring's own axis (not the origin), in the plane.
  Vec3 sum = Vec3::Zero();
  for (const auto& f : forces) {
    const Vec3 x = sim.particles().position[sim.particles().index_of(f.id)];
    const Vec3 inward = Vec3(0.003 - x.x(), -0.002 - x.y(), 0).normalized();
    EXPECT_NEAR(f.force.normalized().dot(inward), 1.0, 1e-12);
    EXPECT_EQ(f.force.z(), 0.0);
    sum += f.force;
  }
  EXPECT_LT(sum.norm(), 1e-9 * m.total_radial_force());
  // The Love-Weber term of a ring: each grain's force p A acts R from its centre, radially.
  const Eigen::Matrix3d lw = m.love_weber_term();
  const double expected_trace = pressure * 2 * kPi * rho * height * r;
  EXPECT_NEAR(lw(0, 0) + lw(1, 1), expected_trace, 1e-9 * expected_trace);
  EXPECT_NEAR(lw(0, 0), lw(1, 1), 1e-9 * expected_trace);
  EXPECT_EQ(lw(2, 2), 0.0);
}

TEST(PressureMembrane, EmptyBinsPassTheirShareToTheLoadedOnes) {
  // 6 grains per ring in 12 sectors: half the bins are empty, the total force is unchanged.
  const int slices = 3, sectors = 12;
  const double ring = 0.01, r = 0.001, dz = 0.002, pressure = 5e4;
  Simulation sim = rings(slices, 6, ring, r, dz);
  PressureMembrane m(slices, sectors);
  m.select(sim, 0.0, slices * dz);
  const auto forces = m.forces(sim, pressure, 0.0, slices * dz);
  EXPECT_EQ(forces.size(), 18u);
  EXPECT_DOUBLE_EQ(m.coverage(), 0.5);
  EXPECT_NEAR(m.total_radial_force(), pressure * 2 * kPi * (ring + r) * slices * dz,
              1e-12 * pressure * ring * dz);
}

TEST(PressureMembrane, LoadsTheOutermostGrainOfABin) {
  // An inner grain behind each of a ring's grains (same angle, smaller radius) is not loaded.
  const int sectors = 8;
  const double ring = 0.01, r = 0.001, dz = 0.002;
  std::vector<Vec3> inner;
  for (int s = 0; s < sectors; ++s) {
    const double a = 2.0 * kPi * (s + 0.5) / sectors;
    inner.emplace_back(0.6 * ring * std::cos(a), 0.6 * ring * std::sin(a), 0.5 * dz);
  }
  Simulation sim = rings(1, sectors, ring, r, dz, 0, 0, inner);
  PressureMembrane m(1, sectors);
  m.select(sim, 0.0, dz);
  for (const auto& f : m.forces(sim, 1e5, 0.0, dz)) EXPECT_LT(f.id, static_cast<ParticleId>(sectors));
}

TEST(PressureMembrane, ABinKeepsItsGrainUnlessAnotherReachesClearlyFurther) {
  const double r = 0.001, dz = 0.002;
  // One slice, 4 sectors; in the first sector two grains at nearly the same reach, mirrored in
  // the third (ids 2, 3) so that the slice's axis stays on the origin when they move.
  ParticleStore p;
  p.add(Vec3(0.0100, 0.0010, 0.001), r, 2650, 0);    // id 0
  p.add(Vec3(0.0095, 0.0030, 0.001), r, 2650, 0);    // id 1: reaches a little less far
  p.add(Vec3(-0.0100, -0.0010, 0.001), r, 2650, 0);  // id 2
  p.add(Vec3(-0.0095, -0.0030, 0.001), r, 2650, 0);  // id 3
  p.add(Vec3(-0.001, 0.010, 0.001), r, 2650, 0);
  p.add(Vec3(0.001, -0.010, 0.001), r, 2650, 0);
  SimulationSettings settings;
  settings.time_step = 1e-6;
  settings.gravity = Vec3::Zero();
  Simulation sim(MaterialTable({grain_material()}), std::move(p), {}, settings);
  PressureMembrane m(1, 4);
  const auto loaded = [&](ParticleId id) {
    for (const auto& f : m.forces(sim, 1e5, 0.0, dz)) {
      if (f.id == id) return true;
    }
    return false;
  };
  m.select(sim, 0.0, dz);
  const double reach0 = std::hypot(0.0100, 0.0010), reach1 = std::hypot(0.0095, 0.0030);
  ASSERT_GT(reach0, reach1);
  EXPECT_TRUE(loaded(0));
  EXPECT_FALSE(loaded(1));
  // Grain 1 moves out to just beyond grain 0 (by less than 0.1 R): grain 0 keeps the bin.
  ParticleStore& q = sim.particles();
  Vec3& x1 = q.position[q.index_of(1)];
  Vec3& x3 = q.position[q.index_of(3)];
  const auto move_out = [&](double factor) {
    x1.head<2>() *= factor;
    x3.head<2>() *= factor;
  };
  move_out((reach0 + 0.05 * r) / reach1);
  m.select(sim, 0.0, dz);
  EXPECT_TRUE(loaded(0));
  EXPECT_FALSE(loaded(1));
  // ... and beyond it by more than 0.1 R: grain 1 takes over.
  move_out((reach0 + 0.2 * r) / std::hypot(x1.x(), x1.y()));
  m.select(sim, 0.0, dz);
  EXPECT_TRUE(loaded(1));
  EXPECT_FALSE(loaded(0));
}

}  // namespace
}  // namespace micpdem
