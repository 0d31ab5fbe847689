#include "io/build.hpp"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <map>
#include <random>
#include <sstream>

#include "core/error.hpp"

namespace micpdem {

std::vector<SphereRecord> read_sphere_file(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) {
    throw InputError(fmt::format("{}: particle file not found or unreadable (expected a text file "
                                 "of 'x y z r' lines in metres)",
                                 file.string()));
  }
  std::vector<SphereRecord> out;
  std::string line;
  std::size_t line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    const auto hash = line.find('#');
    const std::string content = line.substr(0, hash);
    std::istringstream fields(content);
    std::vector<double> values;
    std::string token;
    while (fields >> token) {
      char* end = nullptr;
      const double v = std::strtod(token.c_str(), &end);
      if (end == token.c_str() || *end != '\0' || !std::isfinite(v)) {
        throw InputError(fmt::format("{}:{}: value '{}' is not a finite number (expected 'x y z r' "
                                     "in metres)",
                                     file.string(), line_number, token));
      }
      values.push_back(v);
    }
    if (values.empty()) continue;
    if (values.size() != 4) {
      throw InputError(fmt::format("{}:{}: found {} numbers in '{}': expected 4, 'x y z r' (m)",
                                   file.string(), line_number, values.size(), content));
    }
    if (values[3] <= 0.0) {
      throw InputError(fmt::format("{}:{}: radius r = {}: must be > 0 (m)", file.string(),
                                   line_number, values[3]));
    }
    out.push_back({Vec3(values[0], values[1], values[2]), values[3]});
  }
  if (out.empty()) {
    throw InputError(fmt::format("{}: no particles found (expected 'x y z r' lines in metres)",
                                 file.string()));
  }
  return out;
}

namespace {
// Uniform in [0, 1) from the top 53 bits: the same numbers on every platform, unlike
// std::uniform_real_distribution whose algorithm is implementation-defined.
double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }
}  // namespace

BuiltScenario build_simulation(const Scenario& s) {
  const std::string file = s.file.string();
  std::map<std::string, MaterialIndex> material_index;
  for (std::size_t i = 0; i < s.materials.size(); ++i) {
    material_index[s.materials[i].name] = static_cast<MaterialIndex>(i);
  }
  MaterialTable materials(s.materials);
  ParticleStore particles;
  std::mt19937_64 rng(s.seed);
  for (const ParticleSourceConfig& src : s.particles) {
    const MaterialIndex mat = material_index.at(src.material);
    const double density = s.materials[mat].density;
    switch (src.kind) {
      case ParticleSourceConfig::Kind::kFile:
        for (const SphereRecord& rec : read_sphere_file(src.file)) {
          particles.add(rec.center, rec.radius, density, mat, src.velocity, src.angular_velocity);
        }
        break;
      case ParticleSourceConfig::Kind::kSphere:
        particles.add(src.center, src.radius, density, mat, src.velocity, src.angular_velocity,
                      src.fixed);
        break;
      case ParticleSourceConfig::Kind::kLattice: {
        const Vec3 extent = src.upper - src.lower;
        const int nx = static_cast<int>(std::floor(extent.x() / src.spacing + 1e-9)) + 1;
        const int ny = static_cast<int>(std::floor(extent.y() / src.spacing + 1e-9)) + 1;
        const int nz = static_cast<int>(std::floor(extent.z() / src.spacing + 1e-9)) + 1;
        for (int k = 0; k < nz; ++k) {
          for (int j = 0; j < ny; ++j) {
            for (int i = 0; i < nx; ++i) {
              Vec3 x = src.lower + src.spacing * Vec3(i, j, k);
              for (int c = 0; c < 3; ++c) x[c] += src.jitter * (2.0 * uniform01(rng) - 1.0);
              particles.add(x, src.radius, density, mat, src.velocity, src.angular_velocity);
            }
          }
        }
        break;
      }
    }
  }
  std::vector<Wall> walls;
  for (const WallConfig& wc : s.walls) {
    Wall w = wc.wall;
    w.material = material_index.at(wc.material);
    walls.push_back(w);
  }

  BuiltScenario built;
  built.critical = estimate_critical_time_step(particles, materials, walls, s.local_damping);
  if (s.time_step) {
    built.time_step = *s.time_step;
    built.time_step_from_user = true;
    if (built.time_step > built.critical.value && !s.allow_time_step_above_critical) {
      throw InputError(fmt::format(
          "{}: [simulation] key 'time_step' = {:g}: must be <= the critical time step {:.4g} s "
          "(normal {:.4g} s, tangential {:.4g} s); lower it, or set "
          "allow_time_step_above_critical = true",
          file, built.time_step, built.critical.value, built.critical.normal,
          built.critical.tangential));
    }
  } else {
    if (!std::isfinite(built.critical.value)) {
      throw InputError(fmt::format(
          "{}: [simulation] has no 'time_step' and no contact stiffness to estimate one from: set "
          "time_step (s)",
          file));
    }
    built.time_step = s.time_step_safety * built.critical.value;
  }
  SimulationSettings settings;
  settings.time_step = built.time_step;
  settings.gravity = s.gravity;
  settings.local_damping = s.local_damping;
  settings.skin = s.verlet_skin;
  settings.sort_interval = s.sort_interval;
  built.simulation = std::make_unique<Simulation>(std::move(materials), std::move(particles),
                                                  std::move(walls), settings);
  return built;
}

}  // namespace micpdem
