// The pressure membrane of the triaxial test (lab/membrane.hpp): closed-form force and volume of
// a ring of grains, redistribution over empty bins, the load on the outermost grains, and the
// forces as the gradient of pressure x volume (conservative).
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

// One slice, 4 sectors; in the first sector two grains at nearly the same reach, mirrored in the
// third (ids 2, 3) so that the slice's axis is the origin.
Simulation two_grains_per_bin(double y1) {
  const double r = 0.001;
  ParticleStore p;
  p.add(Vec3(0.0100, 0.0010, 0.001), r, 2650, 0);   // id 0
  p.add(Vec3(0.0098, y1, 0.001), r, 2650, 0);       // id 1
  p.add(Vec3(-0.0100, -0.0010, 0.001), r, 2650, 0);  // id 2
  p.add(Vec3(-0.0098, -y1, 0.001), r, 2650, 0);      // id 3
  p.add(Vec3(-0.001, 0.010, 0.001), r, 2650, 0);
  p.add(Vec3(0.001, -0.010, 0.001), r, 2650, 0);
  SimulationSettings settings;
  settings.time_step = 1e-6;
  settings.gravity = Vec3::Zero();
  return Simulation(MaterialTable({grain_material()}), std::move(p), {}, settings);
}

TEST(PressureMembrane, GrainsOfEqualReachShareTheLoadAndDeeperOnesCarryLittle) {
  const double dz = 0.002, pressure = 1e5;
  // y1 chosen so that grain 1 reaches exactly as far as grain 0.
  const double y1 = std::sqrt(0.0100 * 0.0100 + 0.0010 * 0.0010 - 0.0098 * 0.0098);
  Simulation sim = two_grains_per_bin(y1);
  PressureMembrane m(1, 4);
  m.select(sim, 0.0, dz);
  double f0 = 0, f1 = 0;
  for (const auto& f : m.forces(sim, pressure, 0.0, dz)) {
    if (f.id == 0) f0 = f.force.norm();
    if (f.id == 1) f1 = f.force.norm();
  }
  EXPECT_GT(f0, 0.0);
  EXPECT_NEAR(f1, f0, 1e-9 * f0);
  // Grain 1 half a radius deeper: weight exp(-0.5 / 0.1) relative to grain 0.
  Simulation deeper = two_grains_per_bin(0.0008);
  PressureMembrane d(1, 4);
  d.select(deeper, 0.0, dz);
  for (const auto& f : d.forces(deeper, pressure, 0.0, dz)) {
    if (f.id == 0) f0 = f.force.norm();
    if (f.id == 1) f1 = f.force.norm();
  }
  const double gap = (std::hypot(0.0100, 0.0010) - std::hypot(0.0098, 0.0008)) / 0.001;
  ASSERT_GT(gap, 0.1);
  EXPECT_NEAR(f1 / f0, std::exp(-gap / PressureMembrane::kSoftness), 1e-9);
}

TEST(PressureMembrane, ForcesAreMinusThePressureTimesTheGradientOfTheVolume) {
  // Conservative: f_i = -p dV/dx_i, checked by central differences of the volume in x and y for
  // the two competing grains (the slice axis is held by the select() before the moves).
  const double dz = 0.002, pressure = 1e5, h = 1e-9;
  Simulation sim = two_grains_per_bin(0.0021);
  PressureMembrane m(1, 4);
  m.select(sim, 0.0, dz);
  const auto forces = m.forces(sim, pressure, 0.0, dz);
  for (ParticleId id : {ParticleId{0}, ParticleId{1}}) {
    Vec3 f = Vec3::Zero();
    for (const auto& e : forces) {
      if (e.id == id) f = e.force;
    }
    ASSERT_GT(f.norm(), 0.0);
    Vec3& x = sim.particles().position[sim.particles().index_of(id)];
    for (int axis = 0; axis < 2; ++axis) {
      x[axis] += h;
      m.forces(sim, pressure, 0.0, dz);
      const double plus = m.volume();
      x[axis] -= 2 * h;
      m.forces(sim, pressure, 0.0, dz);
      const double minus = m.volume();
      x[axis] += h;
      const double gradient = (plus - minus) / (2 * h);
      EXPECT_NEAR(f[axis], -pressure * gradient, 1e-5 * f.norm()) << "grain " << id << " axis " << axis;
    }
  }
}

}  // namespace
}  // namespace micpdem
