#include "io/build.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <map>
#include <memory>
#include <random>
#include <sstream>

#include "bonds/bond_parameters.hpp"
#include "core/error.hpp"
#include "sample/clumping.hpp"
#include "sample/size_distribution.hpp"

namespace micpdem {

std::vector<SphereRecord> read_sphere_file(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) {
    throw InputError(
        fmt::format("{}: particle file not found or unreadable (expected a text file "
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
        throw InputError(
            fmt::format("{}:{}: value '{}' is not a finite number (expected 'x y z r' "
                        "in metres)",
                        file.string(), line_number, token));
      }
      values.push_back(v);
    }
    if (values.empty()) continue;
    if (values.size() != 4 && values.size() != 5) {
      throw InputError(fmt::format(
          "{}:{}: found {} numbers in '{}': expected 4, 'x y z r' (m), or 5 with a clump number",
          file.string(), line_number, values.size(), content));
    }
    std::uint64_t clump = 0;
    if (values.size() == 5) {
      if (values[4] < 0 || values[4] != std::floor(values[4]) || values[4] > 1e15) {
        throw InputError(fmt::format("{}:{}: clump number {}: must be an integer >= 0 (0: none)",
                                     file.string(), line_number, values[4]));
      }
      clump = static_cast<std::uint64_t>(values[4]);
    }
    if (values[3] <= 0.0) {
      throw InputError(fmt::format("{}:{}: radius r = {}: must be > 0 (m)", file.string(),
                                   line_number, values[3]));
    }
    out.push_back({Vec3(values[0], values[1], values[2]), values[3], clump, line_number});
  }
  if (out.empty()) {
    throw InputError(
        fmt::format("{}: no particles found (expected 'x y z r' lines in metres)", file.string()));
  }
  return out;
}

SphereOverlap worst_overlap(const std::vector<SphereRecord>& spheres) {
  SphereOverlap worst;
  if (spheres.size() < 2) return worst;
  double r_max = 0;
  Vec3 lower = spheres.front().center;
  for (const SphereRecord& s : spheres) {
    r_max = std::max(r_max, s.radius);
    lower = lower.cwiseMin(s.center);
  }
  // Cells of 2 r_max: every overlapping pair lies in one cell or two neighbouring ones. Sorted
  // cell keys instead of a dense grid, so that a far-away sphere costs nothing.
  const double cell = 2.0 * r_max;
  using Key = std::array<std::int64_t, 3>;
  auto key_of = [&](const Vec3& x) {
    Key k;
    for (int c = 0; c < 3; ++c) {
      k[c] = static_cast<std::int64_t>(std::min(std::floor((x[c] - lower[c]) / cell), 1e15));
    }
    return k;
  };
  std::vector<std::pair<Key, std::size_t>> cells(spheres.size());
  for (std::size_t i = 0; i < spheres.size(); ++i) cells[i] = {key_of(spheres[i].center), i};
  std::sort(cells.begin(), cells.end());
  for (std::size_t i = 0; i < spheres.size(); ++i) {
    const SphereRecord& s = spheres[i];
    const Key k = key_of(s.center);
    for (std::int64_t dx = -1; dx <= 1; ++dx) {
      for (std::int64_t dy = -1; dy <= 1; ++dy) {
        for (std::int64_t dz = -1; dz <= 1; ++dz) {
          const Key n = {k[0] + dx, k[1] + dy, k[2] + dz};
          auto it = std::lower_bound(cells.begin(), cells.end(), std::make_pair(n, std::size_t{0}));
          for (; it != cells.end() && it->first == n; ++it) {
            const std::size_t j = it->second;
            if (j <= i) continue;  // each pair once
            const SphereRecord& t = spheres[j];
            if (s.clump > 0 && s.clump == t.clump) continue;  // a clump's members overlap
            const double distance = (s.center - t.center).norm();
            const double relative = (s.radius + t.radius - distance) / std::min(s.radius, t.radius);
            if (relative > worst.relative) worst = {relative, i, j, distance == 0.0};
          }
        }
      }
    }
  }
  return worst;
}

namespace {
// Uniform in [0, 1) from the top 53 bits: the same numbers on every platform, unlike
// std::uniform_real_distribution whose algorithm is implementation-defined.
double uniform01(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

}  // namespace

namespace {

// Overlapping spheres in a particle file: a warning above 1 % of the smaller radius, an error
// above the source's max_overlap or for two spheres at one place (a file written twice, say).
void check_overlaps(const std::vector<SphereRecord>& records, const ParticleSourceConfig& src,
                    std::size_t source_number, std::vector<std::string>& warnings) {
  const SphereOverlap worst = worst_overlap(records);
  if (worst.relative <= 0.01) return;
  const SphereRecord& a = records[worst.a];
  const SphereRecord& b = records[worst.b];
  const std::string file = src.file.string();
  if (worst.duplicate) {
    throw InputError(fmt::format(
        "{}:{}: the sphere duplicates the one on line {} (same centre): remove one of them", file,
        b.line, a.line));
  }
  const std::string what = fmt::format(
      "{}:{}: the sphere overlaps the one on line {} by {:.3g} of the smaller radius (the worst "
      "pair in the file)",
      file, b.line, a.line, worst.relative);
  if (worst.relative > src.max_overlap) {
    throw InputError(fmt::format(
        "{}: more than [[particles]] #{} key 'max_overlap' = {:g} allows (fix the file or raise "
        "max_overlap, at most 1)",
        what, source_number, src.max_overlap));
  }
  warnings.push_back(what);
}

// Adds [output] track_particles, checked against the `grain_count` particles made, to `tracked`
// (which holds the fixed spheres); sorted, without repeats.
void add_tracked_particles(const Scenario& s, std::size_t grain_count, const std::string& file,
                           std::vector<ParticleId>& tracked) {
  for (const std::uint64_t id : s.output.track_particles) {
    if (id >= grain_count) {
      throw InputError(fmt::format(
          "{}: [output] key 'track_particles' = {}: must name particle ids 0-{} (the scenario "
          "makes {} particles)",
          file, id, grain_count == 0 ? 0 : grain_count - 1, grain_count));
    }
    tracked.push_back(static_cast<ParticleId>(id));
  }
  std::sort(tracked.begin(), tracked.end());
  tracked.erase(std::unique(tracked.begin(), tracked.end()), tracked.end());
}

// [bonds] and [cementation]: when and how bonds are made, and each bond's parameters.
void set_up_bonds(const Scenario& s, std::size_t grain_count, BuiltScenario& built) {
  built.bonds = true;
  built.bond_time = s.bonds.create_at_time;
  built.bond_time_step = s.bonds.time_step;
  built.bond_time_step_auto = s.bonds.time_step_auto;
  built.bond_time_step_safety = s.time_step_safety;
  built.bond_creation.distance_factor = s.bonds.distance_factor;
  switch (s.bonds.reference) {
    case BondConfig::Reference::kKeepCompression:
      built.bond_creation.reference = BondCreation::Reference::kKeepCompression;
      break;
    case BondConfig::Reference::kStressFree:
      built.bond_creation.reference = BondCreation::Reference::kStressFree;
      break;
    case BondConfig::Reference::kYade:
      built.bond_creation.reference = BondCreation::Reference::kYade;
      break;
  }
  const std::vector<Wall>& all_walls = built.simulation->walls();
  for (const std::string& name : s.bonds.walls) {
    for (std::size_t w = 0; w < all_walls.size(); ++w) {
      if (all_walls[w].name == name) {
        built.bond_creation.walls.push_back(static_cast<std::uint16_t>(w));
      }
    }
  }
  const BondConfig config = s.bonds;
  // [bonds] cohesion_scaling = "bond_number": every strength per r^2 (and per r^3) times the
  // grain scale factor s, so that strength / weight is that of the real-size grains.
  const double cohesion_factor =
      config.cohesion_scaling_bond_number ? built.sample.grain_scale_factor : 1.0;
  auto scale_cohesions = [cohesion_factor](BondTableRow row) {
    row.normal_cohesion *= cohesion_factor;
    row.shear_cohesion *= cohesion_factor;
    row.rolling_cohesion *= cohesion_factor;  // NaN (absent) stays NaN
    row.twist_cohesion *= cohesion_factor;
    return row;
  };
  const Simulation* sim = built.simulation.get();
  auto radius_of = [sim](ParticleId id) {
    return sim->particles().radius[sim->particles().index_of(id)];
  };
  if (config.explicit_parameters) {
    BondTableRow row;
    row.level = 100.0;
    row.normal_cohesion = config.normal_cohesion;
    row.shear_cohesion = config.shear_cohesion;
    row.elastic_modulus = config.contact_modulus;
    row.stiffness_ratio = config.stiffness_ratio;
    row.sliding_friction_coeff = std::tan(config.friction_angle);
    row.rolling_resistance = config.rolling_friction_coefficient;
    row = scale_cohesions(row);
    BondConfig c = config;
    c.friction_from_angle = false;
    const std::uint64_t seed = s.seed;
    built.bond_factory = [row, c, radius_of, seed](ParticleId a, ParticleId b) {
      BondParameters p = bond_parameters_from_row(row, radius_of(a), radius_of(b), c);
      spread_bond_strengths(p, c, seed, a, b);
      return std::optional<BondParameters>(p);
    };
  } else {
    const auto table = std::make_shared<BondTable>(scaled_bond_table(config));
    built.bond_table_range = {table->min_level(), table->max_level()};
    std::vector<double> levels;
    const CementationConfig& cem = s.cementation;
    if (cem.model == CementationConfig::Model::kHomogeneous) {
      levels.assign(grain_count, cem.level);
    } else {
      // A separate stream from the lattice jitter, so that changing one does not reshuffle the
      // other.
      levels = assign_grain_levels(grain_count, cem.groups, 0.0, s.seed ^ 0x9e3779b97f4a7c15ULL);
    }
    built.simulation->set_grain_levels(levels);
    const auto shared_levels = std::make_shared<std::vector<double>>(std::move(levels));
    const std::uint64_t seed = s.seed;
    built.bond_factory = [table, shared_levels, config, radius_of, scale_cohesions, seed](
                             ParticleId a, ParticleId b) {
      const double level =
          bond_level((*shared_levels)[a], (*shared_levels)[b], config.level_rule);
      if (level <= 0.0 && !config.bond_zero_level) return std::optional<BondParameters>();
      BondParameters p =
          bond_parameters_from_row(scale_cohesions(table->at(level, config.interpolation)),
                                   radius_of(a), radius_of(b), config);
      p.level = level;  // the bond's own level, also where the table clamps
      spread_bond_strengths(p, config, seed, a, b);
      return std::optional<BondParameters>(p);
    };
  }
}

}  // namespace

BondTable scaled_bond_table(const BondConfig& config) {
  BondTable read = BondTable::read_csv(config.table);
  try {
    read = read.scaled(config.table_scale);
  } catch (const InputError& e) {
    throw InputError(fmt::format("{}: [bonds.table_scale] {}", config.table.string(), e.what()));
  }
  try {
    read = read.scaled({}, config.table_scale_exponent);
  } catch (const InputError& e) {
    throw InputError(
        fmt::format("{}: [bonds.table_scale_exponent] {}", config.table.string(), e.what()));
  }
  return read;
}

BuiltScenario build_simulation(const Scenario& s, const PackedSample* packed) {
  const std::string file = s.file.string();
  std::map<std::string, MaterialIndex> material_index;
  for (std::size_t i = 0; i < s.materials.size(); ++i) {
    material_index[s.materials[i].name] = static_cast<MaterialIndex>(i);
  }
  MaterialTable materials(s.materials);
  ParticleStore particles;
  BuiltScenario built;
  std::vector<std::vector<ParticleId>> clump_groups;
  std::vector<Wall> walls;
  if (s.sample.enabled) {
    const MaterialIndex mat = material_index.at(s.sample.material);
    const SampleSource source{mat, s.materials[mat].density, s.seed, s.file.string() + ": [sample]"};
    generate_sample(s.sample, source, particles, walls, clump_groups, built.sample, packed);
  }
  std::mt19937_64 rng(s.seed);
  struct Motion {
    ParticleId id;
    VectorPath velocity, angular_velocity;
  };
  std::vector<Motion> motions;
  std::size_t source_number = 0;
  for (const ParticleSourceConfig& src : s.particles) {
    ++source_number;
    const MaterialIndex mat = material_index.at(src.material);
    const double density = s.materials[mat].density;
    switch (src.kind) {
      case ParticleSourceConfig::Kind::kFile: {
        std::map<std::uint64_t, std::vector<ParticleId>> groups;
        const std::vector<SphereRecord> records = read_sphere_file(src.file);
        check_overlaps(records, src, source_number, built.warnings);
        for (const SphereRecord& rec : records) {
          const ParticleId id = particles.add(rec.center, rec.radius, density, mat, src.velocity,
                                              src.angular_velocity);
          if (rec.clump > 0) groups[rec.clump].push_back(id);
        }
        for (auto& [number, members] : groups) {
          if (members.size() < 2) {
            throw InputError(
                fmt::format("{}: clump number {} has a single sphere: a clump needs "
                            "at least two (use 0 for a free sphere)",
                            src.file.string(), number));
          }
          clump_groups.push_back(std::move(members));
        }
        break;
      }
      case ParticleSourceConfig::Kind::kSphere: {
        const ParticleId id = particles.add(src.center, src.radius, density, mat, src.velocity,
                                            src.angular_velocity, src.fixed);
        if (src.fixed) built.tracked_particles.push_back(id);
        if (!src.velocity_path.empty() || !src.angular_velocity_path.empty()) {
          motions.push_back({id, src.velocity_path, src.angular_velocity_path});
        }
        break;
      }
      case ParticleSourceConfig::Kind::kLattice: {
        const Vec3 extent = src.upper - src.lower;
        // load_scenario caps the sites at 1e8, so each count fits an int.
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
  for (const WallConfig& wc : s.walls) {
    Wall w = wc.wall;
    w.material = material_index.at(wc.material);
    walls.push_back(w);
  }

  built.critical = estimate_critical_time_step(particles, materials, walls, s.local_damping);
  if (built.critical.overflow) {
    throw InputError(fmt::format(
        "{}: a contact stiffness overflows (not a finite number): check the [[material]] "
        "contact_modulus and stiffness coefficients (Pa; sand is about 1e7-1e9)",
        file));
  }
  // [bonds] time_step must suit the grain contacts too (the bonds are checked when made).
  if (s.bonds.time_step > built.critical.value && !s.allow_time_step_above_critical) {
    throw InputError(fmt::format(
        "{}: [bonds] key 'time_step' = {:g}: must be <= the critical time step {:.4g} s of the "
        "grain contacts; lower it, or set allow_time_step_above_critical = true",
        file, s.bonds.time_step, built.critical.value));
  }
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
  const std::size_t grain_count = particles.size();
  add_tracked_particles(s, grain_count, file, built.tracked_particles);
  built.simulation = std::make_unique<Simulation>(std::move(materials), std::move(particles),
                                                  std::move(walls), settings);
  for (Motion& m : motions) {
    built.simulation->set_prescribed_motion(m.id, std::move(m.velocity),
                                            std::move(m.angular_velocity));
  }
  for (const std::vector<ParticleId>& group : clump_groups) {
    try {
      built.simulation->add_clump(group);
    } catch (const std::invalid_argument& e) {
      throw InputError(fmt::format("{}: cannot make a clump of particles {}: {}", file,
                                   fmt::join(group, ", "), e.what()));
    }
  }
  if (s.bonds.enabled) set_up_bonds(s, grain_count, built);
  return built;
}

}  // namespace micpdem
