#include "sample/packing.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <numeric>
#include <random>

#include "clumps/mass_properties.hpp"
#include "core/error.hpp"
#include "core/state_archive.hpp"
#include "core/types.hpp"
#include "sample/sphere_grid.hpp"
#include "sim/simulation.hpp"
#include "sim/time_step.hpp"

namespace micpdem {

namespace {
constexpr double kPi = std::numbers::pi;

double sphere_volume(double r) {
  return 4.0 / 3.0 * kPi * r * r * r;
}

// Volume of the cap of a sphere of radius r beyond a plane at distance h from its centre
// (h < r; h may be negative: more than half is beyond).
double cap_volume(double r, double h) {
  if (h >= r) return 0.0;
  if (h <= -r) return sphere_volume(r);
  const double t = r - h;  // cap height
  return kPi * t * t * (3.0 * r - t) / 3.0;
}
}  // namespace

double lens_volume(double r1, double r2, double d) {
  if (d >= r1 + r2) return 0.0;
  if (d <= std::abs(r1 - r2)) return sphere_volume(std::min(r1, r2));
  const double s = r1 + r2 - d;
  return kPi * s * s * (d * d + 2.0 * d * (r1 + r2) - 3.0 * (r1 - r2) * (r1 - r2)) / (12.0 * d);
}

ClumpTemplate ClumpTemplate::row(int spheres) {
  ClumpTemplate t;
  t.name = fmt::format("row of {}", spheres);
  for (int k = 0; k < spheres; ++k) {
    t.positions.push_back(Vec3(2.0 * k, 0, 0));
    t.radii.push_back(1.0);
  }
  return t;
}

ClumpTemplate ClumpTemplate::triangle() {
  ClumpTemplate t;
  t.name = "triangle";
  t.positions = {Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(1, std::sqrt(3.0), 0)};
  t.radii = {1, 1, 1};
  return t;
}

double Container::volume() const {
  return shape == Shape::kCylinder ? 0.25 * kPi * diameter * diameter * height
                                   : size.x() * size.y() * size.z();
}

double Container::smallest_dimension() const {
  return shape == Shape::kCylinder ? std::min(diameter, height) : size.minCoeff();
}

double Container::volume_outside(const Vec3& x, double r) const {
  double out = cap_volume(r, x.z()) + cap_volume(r, top() - x.z());
  if (shape == Shape::kCylinder) {
    // The part beyond the curved wall, as a cap beyond its tangent plane (the wall curvature
    // radius is many grain radii).
    const double rho = std::hypot(x.x(), x.y());
    out += cap_volume(r, 0.5 * diameter - rho);
  } else {
    out += cap_volume(r, x.x() + 0.5 * size.x()) + cap_volume(r, 0.5 * size.x() - x.x());
    out += cap_volume(r, x.y() + 0.5 * size.y()) + cap_volume(r, 0.5 * size.y() - x.y());
  }
  return out;
}

std::vector<Wall> Container::walls(MaterialIndex material) const {
  std::vector<Wall> out;
  auto plane = [&](const std::string& name, const Vec3& origin, const Vec3& normal) {
    Wall w;
    w.name = name;
    w.shape = WallShape::kPlane;
    w.origin = origin;
    w.normal = normal;
    w.material = material;
    out.push_back(w);
  };
  if (shape == Shape::kCylinder) {
    Wall w;
    w.name = "mould";
    w.shape = WallShape::kCylinder;
    w.origin = Vec3::Zero();
    w.normal = Vec3::UnitZ();
    w.radius = 0.5 * diameter;
    w.height = height;
    w.material = material;
    out.push_back(w);
  } else {
    plane("x_min", Vec3(-0.5 * size.x(), 0, 0), Vec3::UnitX());
    plane("x_max", Vec3(0.5 * size.x(), 0, 0), -Vec3::UnitX());
    plane("y_min", Vec3(0, -0.5 * size.y(), 0), Vec3::UnitY());
    plane("y_max", Vec3(0, 0.5 * size.y(), 0), -Vec3::UnitY());
  }
  plane("bottom", Vec3::Zero(), Vec3::UnitZ());
  plane("top", Vec3(0, 0, top()), -Vec3::UnitZ());
  return out;
}

std::string Container::describe() const {
  if (shape == Shape::kCylinder) {
    return fmt::format("cylinder d = {:g} mm, h = {:g} mm", diameter * 1e3, height * 1e3);
  }
  return fmt::format("box {:g} x {:g} x {:g} mm", size.x() * 1e3, size.y() * 1e3, size.z() * 1e3);
}

namespace {

struct PairStats {
  double overlap_volume = 0;
  double max_overlap = 0;  // overlap / smaller radius
  std::size_t touching = 0;
};

// Members of one clump (same clump number > 0) overlap by design: their lens counts once in the
// volume but they are neither an overlap to relax nor a contact.
PairStats pair_stats(const std::vector<Vec3>& x, const std::vector<double>& r, double touching_gap,
                     const std::vector<std::uint32_t>* clump = nullptr) {
  PairStats s;
  if (x.empty()) return s;
  Vec3 lo = x[0], hi = x[0];
  double r_max = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    lo = lo.cwiseMin(x[i]);
    hi = hi.cwiseMax(x[i]);
    r_max = std::max(r_max, r[i]);
  }
  SphereGrid grid(lo, hi, 2.0 * r_max * (1.0 + touching_gap));
  for (std::uint32_t i = 0; i < x.size(); ++i) grid.insert(i, x[i]);
  for (std::uint32_t i = 0; i < x.size(); ++i) {
    grid.for_each_near(x[i], [&](std::uint32_t j) {
      if (j <= i) return;
      const double d = (x[j] - x[i]).norm();
      const double gap = d - r[i] - r[j];
      const double r_min = std::min(r[i], r[j]);
      const bool same = clump && (*clump)[i] != 0 && (*clump)[i] == (*clump)[j];
      if (gap < touching_gap * r_min && !same) ++s.touching;
      if (gap < 0) {
        s.overlap_volume += lens_volume(r[i], r[j], d);
        if (!same) s.max_overlap = std::max(s.max_overlap, -gap / r_min);
      }
    });
  }
  return s;
}

// Largest overlap of a grain with the container walls, / its radius.
double max_wall_overlap(const Container& c, const std::vector<Vec3>& x,
                        const std::vector<double>& r) {
  double worst = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    double gap = std::min(x[i].z(), c.top() - x[i].z());
    if (c.shape == Container::Shape::kCylinder) {
      gap = std::min(gap, 0.5 * c.diameter - std::hypot(x[i].x(), x[i].y()));
    } else {
      gap = std::min(
          {gap, 0.5 * c.size.x() - std::abs(x[i].x()), 0.5 * c.size.y() - std::abs(x[i].y())});
    }
    worst = std::max(worst, (r[i] - gap) / r[i]);
  }
  return worst;
}

// Random sequential insertion without overlaps, largest grains first. Returns false when a grain
// finds no free place in `attempts` tries.
bool insert_randomly(const Container& c, const std::vector<double>& radii,
                     const std::vector<std::uint32_t>& order, std::mt19937_64& rng,
                     std::vector<Vec3>& centers) {
  const double r_max = radii[order.front()];
  const Vec3 lower = c.shape == Container::Shape::kCylinder
                         ? Vec3(-0.5 * c.diameter, -0.5 * c.diameter, 0)
                         : Vec3(-0.5 * c.size.x(), -0.5 * c.size.y(), 0);
  const Vec3 upper = -lower + Vec3(0, 0, c.top());
  SphereGrid grid(lower, upper, 2.0 * r_max);
  centers.assign(radii.size(), Vec3::Zero());
  constexpr int kAttempts = 5000;
  for (const std::uint32_t i : order) {
    const double r = radii[i];
    bool placed = false;
    for (int a = 0; a < kAttempts && !placed; ++a) {
      Vec3 x;
      if (c.shape == Container::Shape::kCylinder) {
        const double room = 0.5 * c.diameter - r;
        if (room <= 0) return false;
        // Uniform in the disc: rejection from the square (no sqrt bias, platform independent).
        double u, v;
        do {
          u = 2.0 * uniform_01(rng) - 1.0;
          v = 2.0 * uniform_01(rng) - 1.0;
        } while (u * u + v * v > 1.0);
        x = Vec3(room * u, room * v, r + (c.height - 2.0 * r) * uniform_01(rng));
      } else {
        for (int d = 0; d < 2; ++d) {
          x[d] = -0.5 * c.size[d] + r + (c.size[d] - 2.0 * r) * uniform_01(rng);
        }
        x.z() = r + (c.size.z() - 2.0 * r) * uniform_01(rng);
      }
      bool free = true;
      grid.for_each_near(x, [&](std::uint32_t j) {
        if (!free) return;
        const double reach = r + radii[j];
        if ((centers[j] - x).squaredNorm() < reach * reach) free = false;
      });
      if (free) {
        centers[i] = x;
        grid.insert(i, x);
        placed = true;
      }
    }
    if (!placed) return false;
  }
  return true;
}

}  // namespace

double packing_porosity(const Container& container, const std::vector<Vec3>& centers,
                        const std::vector<double>& radii) {
  double solid = 0;
  for (std::size_t i = 0; i < centers.size(); ++i) {
    solid += sphere_volume(radii[i]) - container.volume_outside(centers[i], radii[i]);
  }
  // Pairwise lenses (members of a clump included: its union counts once; triple overlaps inside a
  // template are not corrected, which the shipped templates do not have).
  solid -= pair_stats(centers, radii, 0.0).overlap_volume;
  return 1.0 - solid / container.volume();
}

namespace {

// A template grain's spheres relative to its centre (empty: a plain sphere), full size.
struct GrainShape {
  std::vector<Vec3> offsets;  // member centres from the grain centre
  std::vector<double> radii;  // member radii
};
struct GrainShapes {
  std::vector<GrainShape> shape;     // per grain
  std::vector<double> insert_radius;  // bounding radius of each grain at full size
};
// The frictionless, damped scene the grains grow in, and what maps its spheres back to grains.
struct GrowthScene {
  std::unique_ptr<Simulation> sim;
  std::vector<double> sphere_radius;  // full size, per sphere id
  std::vector<std::uint32_t> sphere_clump;
  std::vector<std::vector<ParticleId>> clump_members;
};

// Template grains: chosen at random (exact count), each a clump of the template scaled to the
// grain's volume, randomly oriented. A separate random stream from the insertion.
GrainShapes template_shapes(const std::vector<double>& radii, const PackingSettings& settings) {
  const std::size_t n = radii.size();
  GrainShapes g;
  g.shape.resize(n);
  g.insert_radius = radii;
  std::vector<GrainShape>& shape = g.shape;
  std::vector<double>& insert_radius = g.insert_radius;
  if (settings.template_fraction > 0 && !settings.clump_template.radii.empty()) {
    const ClumpTemplate& t = settings.clump_template;
    std::vector<ClumpMember> unit;
    for (std::size_t k = 0; k < t.radii.size(); ++k)
      unit.push_back({t.positions[k], t.radii[k], 1});
    const ClumpMassProperties unit_props = clump_mass_properties(unit);
    std::mt19937_64 pick(settings.seed ^ 0x7e3a1a7e5ULL);
    std::vector<std::uint32_t> chosen(n);
    std::iota(chosen.begin(), chosen.end(), 0u);
    const std::size_t template_count = static_cast<std::size_t>(
        std::llround(std::clamp(settings.template_fraction, 0.0, 1.0) * static_cast<double>(n)));
    // Partial Fisher-Yates with an unbiased bounded draw: the first template_count are chosen.
    for (std::size_t k = 0; k < template_count; ++k) {
      const std::uint64_t bound = n - k;
      const std::uint64_t limit = ~0ULL - (~0ULL % bound);
      std::uint64_t v;
      do {
        v = pick();
      } while (v >= limit);
      std::swap(chosen[k], chosen[k + v % bound]);
    }
    for (std::size_t k = 0; k < template_count; ++k) {
      const std::uint32_t i = chosen[k];
      const double scale = std::cbrt(sphere_volume(radii[i]) / unit_props.volume);
      // Uniform random rotation (Shoemake's method from three uniforms).
      const double u1 = uniform_01(pick), u2 = uniform_01(pick), u3 = uniform_01(pick);
      const Eigen::Quaterniond q(
          std::sqrt(u1) * std::cos(2 * kPi * u3), std::sqrt(1 - u1) * std::sin(2 * kPi * u2),
          std::sqrt(1 - u1) * std::cos(2 * kPi * u2), std::sqrt(u1) * std::sin(2 * kPi * u3));
      double bound_radius = 0;
      for (std::size_t m = 0; m < t.radii.size(); ++m) {
        const Vec3 offset = scale * (q * (t.positions[m] - unit_props.center_of_mass));
        shape[i].offsets.push_back(offset);
        shape[i].radii.push_back(scale * t.radii[m]);
        bound_radius = std::max(bound_radius, offset.norm() + scale * t.radii[m]);
      }
      insert_radius[i] = bound_radius;
    }
  }
  return g;
}

// Loose insertion at a reduced size (grains as their bounding spheres); shrink further if the
// container is too full for it. Returns the centres; `start_factor`: the size they were
// inserted at.
std::vector<Vec3> insert_loose(const Container& container, const std::vector<double>& insert_radius,
                               const PackingSettings& settings, double& start_factor) {
  const std::size_t n = insert_radius.size();
  std::vector<std::uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    return insert_radius[a] > insert_radius[b];
  });
  std::mt19937_64 rng(settings.seed);
  start_factor = std::min(
      1.0, std::cbrt(settings.insertion_solid_fraction / (1.0 - settings.target_porosity)));
  std::vector<Vec3> centers;
  std::vector<double> small(n);
  for (int attempt = 0;; ++attempt) {
    for (std::size_t i = 0; i < n; ++i) small[i] = start_factor * insert_radius[i];
    if (insert_randomly(container, small, order, rng, centers)) break;
    if (attempt == 20) {
      throw InputError(
          fmt::format("could not insert {} grains into the {} even at {:.2g} of their "
                      "size; use fewer or smaller grains",
                      n, container.describe(), start_factor));
    }
    start_factor *= 0.9;
  }

  return centers;
}

// Growth in a frictionless, damped DEM scene with the container walls. Spheres in grain order
// (a template grain's members consecutively), so ids follow the grains.
GrowthScene growth_scene(const Container& container, const std::vector<double>& radii,
                         const std::vector<GrainShape>& shape, const std::vector<Vec3>& centers,
                         double start_factor, const PackingSettings& settings) {
  Material m;
  m.name = "packing";
  m.density = settings.density;
  m.contact_modulus = settings.contact_modulus;
  m.stiffness_ratio = 0.3;
  m.friction_angle = 0.0;
  m.normal_restitution = 0.3;
  MaterialTable materials({m});
  ParticleStore particles, full;
  GrowthScene scene;
  std::vector<double>& sphere_radius = scene.sphere_radius;
  std::vector<std::uint32_t>& sphere_clump = scene.sphere_clump;
  std::vector<std::vector<ParticleId>>& clump_members = scene.clump_members;
  const std::size_t n = radii.size();
  for (std::size_t i = 0; i < n; ++i) {
    if (shape[i].radii.empty()) {
      particles.add(centers[i], start_factor * radii[i], m.density, 0);
      full.add(centers[i], radii[i], m.density, 0);
      sphere_radius.push_back(radii[i]);
      sphere_clump.push_back(0);
      continue;
    }
    clump_members.emplace_back();
    for (std::size_t k = 0; k < shape[i].radii.size(); ++k) {
      const Vec3 x = centers[i] + start_factor * shape[i].offsets[k];
      clump_members.back().push_back(
          particles.add(x, start_factor * shape[i].radii[k], m.density, 0));
      full.add(x, shape[i].radii[k], m.density, 0);
      sphere_radius.push_back(shape[i].radii[k]);
      sphere_clump.push_back(static_cast<std::uint32_t>(clump_members.size()));
    }
  }
  const std::vector<Wall> walls = container.walls(0);
  SimulationSettings sim_settings;
  // The time step of the full-size spheres (the smallest masses relative to stiffness).
  sim_settings.time_step =
      0.3 * estimate_critical_time_step(full, materials, walls, settings.local_damping).value;
  sim_settings.gravity = Vec3::Zero();
  sim_settings.local_damping = settings.local_damping;
  double mean_radius = 0;
  for (double r : radii) mean_radius += r / static_cast<double>(n);
  sim_settings.skin = 0.3 * mean_radius;
  scene.sim = std::make_unique<Simulation>(materials, std::move(particles), walls, sim_settings);
  for (const std::vector<ParticleId>& members : clump_members) scene.sim->add_clump(members);

  return scene;
}

}  // namespace

void PackedSample::checkpoint(StateArchive& a) {
  a(centers, radii, clump, template_clumps, grain_diameters, porosity, nominal_porosity,
    max_overlap, coordination_number, steps, seconds, scale_factor);
}

PackedSample generate_packing(const Container& container, std::vector<double> diameters,
                              const PackingSettings& settings, double* scale_factor) {
  const auto start = std::chrono::steady_clock::now();
  const std::size_t n = diameters.size();
  if (n == 0) throw InputError("a sample needs at least one grain");
  // Scale the grains so that their volume is exactly the solid volume at the target porosity.
  double volume = 0;
  for (double d : diameters) volume += kPi / 6.0 * d * d * d;
  const double solid = (1.0 - settings.target_porosity) * container.volume();
  const double factor = std::cbrt(solid / volume);
  if (scale_factor) *scale_factor = factor;
  std::vector<double> radii(n);
  for (std::size_t i = 0; i < n; ++i) radii[i] = 0.5 * factor * diameters[i];
  const double r_max = *std::max_element(radii.begin(), radii.end());
  if (2.0 * r_max >= container.smallest_dimension()) {
    throw InputError(
        fmt::format("the largest grain (d = {:.4g} mm after scaling) does not fit in the {}",
                    2e3 * r_max, container.describe()));
  }

  GrainShapes shapes = template_shapes(radii, settings);
  const std::vector<double>& insert_radius = shapes.insert_radius;
  const double bound_max = *std::max_element(insert_radius.begin(), insert_radius.end());
  if (2.0 * bound_max >= container.smallest_dimension()) {
    throw InputError(
        fmt::format("the largest grain ({:.4g} mm across after scaling) does not fit "
                    "in the {}",
                    2e3 * bound_max, container.describe()));
  }

  double start_factor = 1.0;
  const std::vector<Vec3> centers = insert_loose(container, insert_radius, settings, start_factor);
  GrowthScene scene =
      growth_scene(container, radii, shapes.shape, centers, start_factor, settings);
  Simulation& sim = *scene.sim;
  const std::vector<double>& sphere_radius = scene.sphere_radius;
  const std::vector<std::uint32_t>& sphere_clump = scene.sphere_clump;
  const std::size_t spheres = sphere_radius.size();
  const std::uint64_t grow_every = 10;
  double current = start_factor;
  std::uint64_t steps = 0;
  for (std::uint64_t s = 0; s < settings.growth_steps; s += grow_every) {
    const double next =
        start_factor + (1.0 - start_factor) *
                           static_cast<double>(std::min(s + grow_every, settings.growth_steps)) /
                           static_cast<double>(settings.growth_steps);
    sim.scale_sizes(next / current);
    current = next;
    sim.run_steps(grow_every);
    steps += grow_every;
  }
  // The last growth factor is not exactly 1 / start_factor in floating point: set the radii.
  auto collect = [&](std::vector<Vec3>& x, std::vector<double>& r) {
    const ParticleStore& p = sim.particles();
    x.resize(spheres);
    r.resize(spheres);
    for (std::size_t id = 0; id < spheres; ++id) {
      const std::uint32_t i = p.index_of(static_cast<ParticleId>(id));
      x[id] = p.position[i];
      r[id] = p.radius[i];
    }
  };
  PackedSample out;
  double worst = 0;
  const std::uint64_t check_every = 500;
  for (std::uint64_t s = 0;; s += check_every) {
    collect(out.centers, out.radii);
    const PairStats st = pair_stats(out.centers, sphere_radius, 0.0, &sphere_clump);
    worst = std::max(st.max_overlap, max_wall_overlap(container, out.centers, sphere_radius));
    if (worst <= settings.overlap_tolerance) break;
    if (s >= settings.max_relaxation_steps) {
      // Jammed: the grains cannot reach full size without overlapping. Their effective porosity
      // (overlaps removed) is roughly the loosest the target could be.
      const double reached = packing_porosity(container, out.centers, sphere_radius);
      throw InputError(fmt::format(
          "target porosity {:.4g} cannot be reached in the {} for this size distribution: after "
          "{} steps the grains are jammed with overlaps up to {:.2g} % of a radius (tolerance "
          "{:.2g} %), effective porosity {:.4g}; ask for a porosity of at least about {:.3g}",
          settings.target_porosity, container.describe(), steps, 100.0 * worst,
          100.0 * settings.overlap_tolerance, reached, reached + 0.01));
    }
    sim.run_steps(check_every);
    steps += check_every;
  }
  out.radii = sphere_radius;
  out.clump = sphere_clump;
  out.template_clumps = scene.clump_members.size();
  out.max_overlap = worst;
  out.porosity = packing_porosity(container, out.centers, out.radii);
  double nominal = 0;
  out.grain_diameters.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    nominal += sphere_volume(radii[i]);  // a template grain's union has the grain's volume
    out.grain_diameters[i] = 2.0 * radii[i];
  }
  out.nominal_porosity = 1.0 - nominal / container.volume();
  out.coordination_number =
      2.0 *
      static_cast<double>(
          pair_stats(out.centers, out.radii, settings.touching_gap, &sphere_clump).touching) /
      static_cast<double>(n);
  out.steps = steps;
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  out.scale_factor = factor;
  return out;
}

}  // namespace micpdem
