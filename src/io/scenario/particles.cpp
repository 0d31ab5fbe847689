#include <fmt/format.h>

#include <cmath>

#include "core/error.hpp"
#include "io/scenario/sections.hpp"

namespace micpdem::scenario_sections {

namespace {

// A lattice that large would take hours to make and more memory than a machine has; above
// 2^32 the particle ids would wrap.
constexpr double kMaxLatticeSites = 1e8;

ParticleSourceConfig read_particles(TableReader& r, const std::filesystem::path& folder) {
  ParticleSourceConfig s;
  s.material = r.required_string("material", "must name a [[material]]");
  s.velocity = r.vec3("velocity", Vec3::Zero(), "m/s");
  s.angular_velocity = r.vec3("angular_velocity", Vec3::Zero(), "rad/s");
  using Kind = ParticleSourceConfig::Kind;
  s.kind =
      r.choice("type", Kind::kFile,
               {{"file", Kind::kFile}, {"sphere", Kind::kSphere}, {"lattice", Kind::kLattice}});
  if (s.kind == Kind::kFile) {
    const std::string valid = "must be a path to a text file of 'x y z r' lines (m)";
    const std::string file = r.required_string("file", valid);
    s.file = folder / file;
    if (!std::filesystem::is_regular_file(s.file)) {
      r.fail("file", "\"" + file + "\"", "file not found at " + s.file.string() + "; " + valid);
    }
    s.max_overlap = r.number(
        "max_overlap", 0.5, [](double v) { return v >= 0 && v <= 1; },
        "must be a number in [0, 1] (overlap of two spheres relative to the smaller radius)");
  } else if (s.kind == Kind::kSphere) {
    s.center = r.required_vec3("center", "m");
    s.radius = r.required_number("radius", positive, "must be a number > 0 (m)");
    s.fixed = r.boolean("fixed", false);
    const std::vector<VectorPath> motion =
        read_motion(r, {"motion_velocity", "motion_angular_velocity"}, "m/s and rad/s");
    s.velocity_path = motion[0];
    s.angular_velocity_path = motion[1];
    if (!s.velocity_path.empty() || !s.angular_velocity_path.empty()) {
      if (!s.fixed)
        r.fail("motion_time", "(given)",
               "needs 'fixed = true': only a kinematically "
               "driven sphere follows a prescribed motion");
      if (!s.velocity_path.empty() && r.has("velocity")) {
        r.fail("velocity", describe(*r.get("velocity")),
               "give either 'velocity' or 'motion_velocity'");
      }
      if (!s.angular_velocity_path.empty() && r.has("angular_velocity")) {
        r.fail("angular_velocity", describe(*r.get("angular_velocity")),
               "give either 'angular_velocity' or 'motion_angular_velocity'");
      }
    }
  } else {  // Kind::kLattice
    s.lower = r.required_vec3("lower", "m");
    s.upper = r.required_vec3("upper", "m");
    s.radius = r.required_number("radius", positive, "must be a number > 0 (m)");
    s.spacing = r.required_number("spacing", positive, "must be a number > 0 (m)");
    s.jitter = r.number("jitter", 0.0, non_negative, "must be a number >= 0 (m)");
    if (s.spacing < 2.0 * (s.radius + s.jitter)) {
      r.fail("spacing", fmt::format("{}", s.spacing),
             fmt::format("must be >= 2 * (radius + jitter) = {} so that spheres do not overlap",
                         2.0 * (s.radius + s.jitter)));
    }
    for (int c = 0; c < 3; ++c) {
      if (s.upper[c] < s.lower[c]) {
        r.fail("upper", fmt::format("[{}, {}, {}]", s.upper.x(), s.upper.y(), s.upper.z()),
               "must be >= 'lower' on every axis");
      }
    }
    // Sites per axis as build_simulation counts them, in double so that nothing overflows.
    double sites = 1;
    for (int c = 0; c < 3; ++c) {
      sites *= std::floor((s.upper[c] - s.lower[c]) / s.spacing + 1e-9) + 1;
    }
    if (sites > kMaxLatticeSites) {
      r.fail("spacing", fmt::format("{}", s.spacing),
             fmt::format("gives {:.3g} lattice sites in the box from 'lower' to 'upper': at most "
                         "{:.0e}; give a larger spacing or a smaller box",
                         sites, kMaxLatticeSites));
    }
  }
  r.finish();
  return s;
}

}  // namespace

// Every [[particles]] source; none is allowed only beside a [sample].
std::vector<ParticleSourceConfig> read_particle_sources(const toml::table& root,
                                                        const std::string& file,
                                                        const std::filesystem::path& folder,
                                                        const std::set<std::string>& materials,
                                                        bool has_sample) {
  std::vector<ParticleSourceConfig> out;
  const auto particle_tables = table_array(root, "particles", file);
  if (particle_tables.empty() && !has_sample) {
    throw InputError(fmt::format(
        "{}: no [[particles]] table and no [sample]: add at least one particle source", file));
  }
  for (std::size_t i = 0; i < particle_tables.size(); ++i) {
    TableReader r(*particle_tables[i], file, fmt::format("[[particles]] #{}", i + 1));
    ParticleSourceConfig source = read_particles(r, folder);
    check_material(r, "material", source.material, materials);
    out.push_back(source);
  }
  return out;
}

}  // namespace micpdem::scenario_sections
