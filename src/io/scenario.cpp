#include "io/scenario.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <numbers>
#include <set>
#include <sstream>
#include <vector>

#include "core/error.hpp"
#include "io/overrides.hpp"
#include "io/toml_reader.hpp"

namespace micpdem {

namespace {

constexpr double kDegree = std::numbers::pi / 180.0;
// A lattice that large would take hours to make and more memory than a machine has; above
// 2^32 the particle ids would wrap.
constexpr double kMaxLatticeSites = 1e8;

Material read_material(TableReader& r) {
  Material m;
  if (!r.has("name")) r.fail_missing("name", "must be a string naming the material");
  m.name = r.name("name", "", "the material's name");
  m.density = r.required_number("density", positive, "must be a number > 0 (kg/m^3)");
  m.contact_modulus =
      r.required_number("contact_modulus", positive, "must be a number > 0 (Pa; k_n = E_c R)");
  m.stiffness_ratio =
      r.number("stiffness_ratio", 0.25, non_negative, "must be a number >= 0 (k_s/k_n)");
  m.friction_angle = kDegree * r.number(
                                   "friction_angle_deg", 0.5 / kDegree,
                                   [](double v) { return v >= 0.0 && v < 90.0; },
                                   "must be a number in [0, 90) (degrees)");
  m.rolling_stiffness_coefficient =
      r.number("rolling_stiffness_coefficient", 0.0, non_negative,
               "must be a number >= 0 (k_r = coeff * k_s * R1 * R2; 0: no rolling moment)");
  m.rolling_friction_coefficient = r.number(
      "rolling_friction_coefficient", std::numeric_limits<double>::infinity(), non_negative,
      "must be a number >= 0 (|M_r| <= coeff * R * |F_n|; omit the key for an elastic moment)");
  m.twist_stiffness_coefficient =
      r.number("twist_stiffness_coefficient", 0.0, non_negative,
               "must be a number >= 0 (k_tw = coeff * k_s * R1 * R2; 0: no twisting moment)");
  m.twist_friction_coefficient = r.number(
      "twist_friction_coefficient", std::numeric_limits<double>::infinity(), non_negative,
      "must be a number >= 0 (|M_tw| <= coeff * R * |F_n|; omit the key for an elastic moment)");
  m.normal_restitution = r.number(
      "normal_restitution", 1.0, [](double v) { return v > 0.0 && v <= 1.0; },
      "must be a number in (0, 1] (1: no viscous damping)");
  r.finish();
  return m;
}

// A prescribed motion: `motion_time = [t0, t1, ...]` (s, strictly increasing) and, for each
// `value_key` given, an array of as many [x, y, z] vectors; piecewise linear in time, held at the
// end values outside the times. Returns empty paths when `motion_time` is absent (and refuses
// value arrays without it).
std::vector<VectorPath> read_motion(TableReader& r, const std::vector<std::string>& value_keys,
                                    const std::string& unit_of_values) {
  std::vector<VectorPath> paths(value_keys.size());
  const std::string time_valid =
      "must be an array of at least one time (s), each >= 0 and larger than the one before";
  const toml::node* time_node = r.get("motion_time");
  if (time_node == nullptr) {
    for (const std::string& key : value_keys) {
      if (r.has(key)) r.fail(key, describe(*r.get(key)), "needs 'motion_time' (s) beside it");
    }
    return paths;
  }
  const toml::array* time_array = time_node->as_array();
  if (time_array == nullptr || time_array->empty()) {
    r.fail("motion_time", describe(*time_node), time_valid);
  }
  std::vector<double> times;
  for (const toml::node& e : *time_array) {
    const double t =
        r.number_of("motion_time", e, [](double v) { return v >= 0.0; }, time_valid);
    if (!times.empty() && t <= times.back()) r.fail("motion_time", describe(*time_node), time_valid);
    times.push_back(t);
  }
  bool any = false;
  for (std::size_t k = 0; k < value_keys.size(); ++k) {
    const std::string& key = value_keys[k];
    const toml::node* node = r.get(key);
    if (node == nullptr) continue;
    any = true;
    const std::string valid = fmt::format(
        "must be an array of {} vectors [x, y, z] ({}), one per 'motion_time'", times.size(),
        unit_of_values);
    const toml::array* array = node->as_array();
    if (array == nullptr || array->size() != times.size()) r.fail(key, describe(*node), valid);
    std::vector<Vec3> values;
    for (const toml::node& e : *array) values.push_back(r.vec3_of(key, e, unit_of_values));
    paths[k] = VectorPath(times, std::move(values));
  }
  if (!any) {
    std::string names;
    for (const std::string& key : value_keys) names += (names.empty() ? "'" : " or '") + key + "'";
    r.fail("motion_time", describe(*time_node), "needs " + names + " beside it");
  }
  return paths;
}

ParticleSourceConfig read_particles(TableReader& r, const std::filesystem::path& folder) {
  ParticleSourceConfig s;
  const std::string type = r.string("type", "file", "must be \"file\", \"sphere\" or \"lattice\"");
  s.material = r.required_string("material", "must name a [[material]]");
  s.velocity = r.vec3("velocity", Vec3::Zero(), "m/s");
  s.angular_velocity = r.vec3("angular_velocity", Vec3::Zero(), "rad/s");
  if (type == "file") {
    s.kind = ParticleSourceConfig::Kind::kFile;
    const std::string valid = "must be a path to a text file of 'x y z r' lines (m)";
    const std::string file = r.required_string("file", valid);
    s.file = folder / file;
    if (!std::filesystem::is_regular_file(s.file)) {
      r.fail("file", "\"" + file + "\"", "file not found at " + s.file.string() + "; " + valid);
    }
    s.max_overlap = r.number(
        "max_overlap", 0.5, [](double v) { return v >= 0 && v <= 1; },
        "must be a number in [0, 1] (overlap of two spheres relative to the smaller radius)");
  } else if (type == "sphere") {
    s.kind = ParticleSourceConfig::Kind::kSphere;
    s.center = r.required_vec3("center", "m");
    s.radius = r.required_number("radius", positive, "must be a number > 0 (m)");
    s.fixed = r.boolean("fixed", false);
    const std::vector<VectorPath> motion =
        read_motion(r, {"motion_velocity", "motion_angular_velocity"}, "m/s and rad/s");
    s.velocity_path = motion[0];
    s.angular_velocity_path = motion[1];
    if (!s.velocity_path.empty() || !s.angular_velocity_path.empty()) {
      if (!s.fixed) r.fail("motion_time", "(given)", "needs 'fixed = true': only a kinematically "
                                                     "driven sphere follows a prescribed motion");
      if (!s.velocity_path.empty() && r.has("velocity")) {
        r.fail("velocity", describe(*r.get("velocity")), "give either 'velocity' or 'motion_velocity'");
      }
      if (!s.angular_velocity_path.empty() && r.has("angular_velocity")) {
        r.fail("angular_velocity", describe(*r.get("angular_velocity")),
               "give either 'angular_velocity' or 'motion_angular_velocity'");
      }
    }
  } else if (type == "lattice") {
    s.kind = ParticleSourceConfig::Kind::kLattice;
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
  } else {
    r.fail("type", "\"" + type + "\"", "must be \"file\", \"sphere\" or \"lattice\"");
  }
  r.finish();
  return s;
}

WallConfig read_wall(TableReader& r, std::size_t index) {
  WallConfig c;
  Wall& w = c.wall;
  w.name = r.name("name", fmt::format("wall{}", index), "the wall's name, used in history.csv");
  c.material = r.required_string("material", "must name a [[material]]");
  const std::string type =
      r.required_string("type", "must be \"plane\", \"plate\" or \"cylinder\"");
  if (type == "plane") {
    w.shape = WallShape::kPlane;
    w.origin = r.required_vec3("point", "m");
    w.normal = r.unit_vec3("normal", Vec3::UnitZ());
  } else if (type == "plate") {
    w.shape = WallShape::kPlate;
    w.origin = r.required_vec3("center", "m");
    w.normal = r.unit_vec3("normal", Vec3::UnitZ());
    Vec3 u = r.unit_vec3("axis_u", std::abs(w.normal.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY());
    u -= u.dot(w.normal) * w.normal;  // make it in-plane
    if (u.norm() < 1e-9) r.fail("axis_u", "parallel to normal", "must not be parallel to 'normal'");
    w.axis_u = u.normalized();
    w.axis_v = w.normal.cross(w.axis_u);
    const Vec3 size = r.required_vec3("half_size", "m; [half extent along axis_u, along v, 0]");
    if (size.x() <= 0 || size.y() <= 0) {
      r.fail("half_size", fmt::format("[{}, {}, {}]", size.x(), size.y(), size.z()),
             "must have positive first two entries (m)");
    }
    w.half_extent_u = size.x();
    w.half_extent_v = size.y();
  } else if (type == "cylinder") {
    w.shape = WallShape::kCylinder;
    w.origin = r.required_vec3("base_center", "m");
    w.normal = r.unit_vec3("axis", Vec3::UnitZ());
    w.radius = r.required_number("radius", positive, "must be a number > 0 (m)");
    w.height = r.required_number("height", positive, "must be a number > 0 (m)");
  } else {
    r.fail("type", "\"" + type + "\"", "must be \"plane\", \"plate\" or \"cylinder\"");
  }
  w.velocity = r.vec3("velocity", Vec3::Zero(), "m/s");
  w.velocity_path = read_motion(r, {"motion_velocity"}, "m/s")[0];
  if (!w.velocity_path.empty()) {
    if (r.has("velocity")) {
      r.fail("velocity", describe(*r.get("velocity")), "give either 'velocity' or 'motion_velocity'");
    }
    w.velocity = w.velocity_path.at(0.0);
  }
  w.motion_start_time =
      r.number("motion_start_time", 0.0, non_negative, "must be a number >= 0 (s)");
  w.activation_time = r.number("activation_time", 0.0, non_negative, "must be a number >= 0 (s)");
  w.removal_time = r.number(
      "removal_time", std::numeric_limits<double>::infinity(),
      [&](double v) { return v > w.activation_time; }, "must be a number > activation_time (s)");
  r.finish();
  return c;
}

}  // namespace

// [sample] with its sub-tables [sample.distribution], [sample.clumps], [sample.packing].
static void read_sample(const toml::table& t, const std::string& file,
                        const std::filesystem::path& folder, Scenario& s) {
  SampleConfig& c = s.sample;
  c.enabled = true;
  TableReader r(t, file, "[sample]");
  c.material = r.required_string("material", "must name a [[material]] for the grains");
  const std::string shape = r.string("shape", "cylinder", "must be \"cylinder\" or \"box\"");
  if (shape == "cylinder") {
    c.container.shape = Container::Shape::kCylinder;
    c.container.diameter = r.required_number("diameter", positive, "must be a number > 0 (m)");
    c.container.height = r.required_number("height", positive, "must be a number > 0 (m)");
  } else if (shape == "box") {
    c.container.shape = Container::Shape::kBox;
    c.container.size = r.required_vec3("size", "m");
    if (c.container.size.minCoeff() <= 0) {
      r.fail("size",
             fmt::format("[{}, {}, {}]", c.container.size.x(), c.container.size.y(),
                         c.container.size.z()),
             "must be three numbers > 0 (m)");
    }
  } else {
    r.fail("shape", "\"" + shape + "\"", "must be \"cylinder\" or \"box\"");
  }
  c.porosity = r.required_number(
      "porosity", [](double v) { return v > 0.0 && v < 1.0; },
      "must be a number in (0, 1) (void volume / container volume)");
  c.packing.target_porosity = c.porosity;
  const std::string scaling_valid = "must be \"none\", \"grain_size\" or \"sample_size\"";
  const std::string scaling = r.string("scaling", "none", scaling_valid);
  if (scaling == "none") {
    c.scaling = SampleConfig::Scaling::kNone;
  } else if (scaling == "grain_size") {
    c.scaling = SampleConfig::Scaling::kGrainSize;
  } else if (scaling == "sample_size") {
    c.scaling = SampleConfig::Scaling::kSampleSize;
  } else {
    r.fail("scaling", "\"" + scaling + "\"", scaling_valid);
  }
  const bool has_grains = r.has("grains");
  c.grains = static_cast<std::size_t>(r.count("grains", 0, "must be an integer >= 1"));
  if (has_grains && c.grains == 0) r.fail("grains", "0", "must be an integer >= 1");
  c.grain_scale_factor = r.number("grain_scale_factor", 0.0, positive, "must be a number > 0");
  if (c.scaling == SampleConfig::Scaling::kNone && (has_grains || c.grain_scale_factor > 0)) {
    r.fail("scaling", "\"none\"",
           "grains / grain_scale_factor need scaling = \"grain_size\" or \"sample_size\" (with "
           "\"none\" the container and real grain sizes fix the number of grains)");
  }
  if (c.scaling == SampleConfig::Scaling::kGrainSize && has_grains == (c.grain_scale_factor > 0)) {
    r.fail("scaling", "\"grain_size\"", "needs exactly one of grains or grain_scale_factor");
  }
  if (c.scaling == SampleConfig::Scaling::kSampleSize && !has_grains) {
    r.fail_missing("grains", "scaling = \"sample_size\" needs the number of grains (integer >= 1)");
  }
  c.container_walls = r.boolean("container_walls", true);
  const std::string save_valid =
      "must be a plain file name (letters, digits, '.', '_', '-'; written in the output folder)";
  c.save = r.string("save", "packing.txt", save_valid);
  const bool plain = c.save != "." && c.save != ".." &&
                     c.save.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                              "0123456789._-") == std::string::npos;
  if (!plain) r.fail("save", "\"" + c.save + "\"", save_valid);
  const std::string dist_where = "[sample.distribution]";
  const toml::node* dist_node = r.has("distribution") ? t.get("distribution") : nullptr;
  if (dist_node == nullptr || !dist_node->is_table()) {
    throw InputError(
        fmt::format("{}: [sample] needs a {} table (type = \"mono\" / \"uniform\" / "
                    "\"mixture\" / \"sieve\")",
                    file, dist_where));
  }
  {
    TableReader d(*dist_node->as_table(), file, dist_where);
    const std::string valid = "must be \"mono\", \"uniform\", \"mixture\" or \"sieve\"";
    c.distribution_type = d.required_string("type", valid);
    if (c.distribution_type == "mono") {
      c.diameter = d.required_number("diameter", positive, "must be a number > 0 (m)");
    } else if (c.distribution_type == "uniform") {
      c.min_diameter = d.required_number("min_diameter", positive, "must be a number > 0 (m)");
      c.max_diameter = d.required_number(
          "max_diameter", [&](double v) { return v > c.min_diameter; },
          "must be a number > min_diameter (m)");
    } else if (c.distribution_type == "mixture") {
      for (const char* key : {"diameters", "mass_fractions"}) {
        const toml::node* node = d.has(key) ? dist_node->as_table()->get(key) : nullptr;
        const std::string what = std::string(key) == "diameters"
                                     ? "must be an array of numbers > 0 (m)"
                                     : "must be an array of numbers > 0, one per diameter";
        if (node == nullptr) d.fail_missing(key, what);
        auto array = node->as_array();
        if (!array || array->empty()) d.fail(key, describe(*node), what);
        std::vector<double>& out = std::string(key) == "diameters" ? c.diameters : c.mass_fractions;
        for (const toml::node& e : *array) out.push_back(d.number_of(key, e, positive, what));
      }
      if (c.diameters.size() != c.mass_fractions.size()) {
        d.fail("mass_fractions", fmt::format("{} values", c.mass_fractions.size()),
               fmt::format("must have one value per diameter ({})", c.diameters.size()));
      }
    } else if (c.distribution_type == "sieve") {
      const std::string name =
          d.required_string("file",
                            "must be the path of a sieve CSV (sieve_mm, percent_passing), e.g. "
                            "data/sand_psd.csv");
      c.sieve_file = folder / name;
      if (!std::filesystem::is_regular_file(c.sieve_file)) {
        d.fail("file", "\"" + name + "\"", "file not found at " + c.sieve_file.string());
      }
    } else {
      d.fail("type", "\"" + c.distribution_type + "\"", valid);
    }
    d.finish();
  }
  if (r.has("clumps")) {
    const toml::node* node = t.get("clumps");
    if (!node->is_table()) r.fail("clumps", describe(*node), "must be a table [sample.clumps]");
    TableReader k(*node->as_table(), file, "[sample.clumps]");
    c.clump_fraction = k.required_number(
        "fraction", [](double v) { return v >= 0.0 && v <= 1.0; },
        "must be a number in [0, 1] (fraction of the grains that end up in clumps)");
    const std::string kind = k.string("kind", "triad", "must be \"dyad\" or \"triad\"");
    if (kind != "dyad" && kind != "triad") {
      k.fail("kind", "\"" + kind + "\"", "must be \"dyad\" or \"triad\"");
    }
    c.clump_size = kind == "dyad" ? 2 : 3;
    c.touching_gap = k.number("touching_gap", 0.05, non_negative,
                              "must be a number >= 0 (gap / smaller radius below which two grains "
                              "touch)");
    k.finish();
  }
  if (r.has("templates")) {
    const toml::node* node = t.get("templates");
    if (!node->is_table())
      r.fail("templates", describe(*node), "must be a table [sample.templates]");
    TableReader k(*node->as_table(), file, "[sample.templates]");
    c.template_fraction = k.required_number(
        "fraction", [](double v) { return v >= 0.0 && v <= 1.0; },
        "must be a number in [0, 1] (fraction of the inserted grains made of the template)");
    c.template_shape = k.string("shape", "row", "must be \"row\" or \"triangle\"");
    if (c.template_shape != "row" && c.template_shape != "triangle") {
      k.fail("shape", "\"" + c.template_shape + "\"", "must be \"row\" or \"triangle\"");
    }
    c.template_spheres = static_cast<int>(
        k.count("spheres", 3, "must be an integer from 2 to 10 (spheres in the row)"));
    if (c.template_spheres < 2 || c.template_spheres > 10) {
      k.fail("spheres", std::to_string(c.template_spheres), "must be an integer from 2 to 10");
    }
    k.finish();
  }
  if (r.has("packing")) {
    const toml::node* node = t.get("packing");
    if (!node->is_table()) r.fail("packing", describe(*node), "must be a table [sample.packing]");
    TableReader k(*node->as_table(), file, "[sample.packing]");
    PackingSettings& p = c.packing;
    p.insertion_solid_fraction = k.number(
        "insertion_solid_fraction", p.insertion_solid_fraction,
        [](double v) { return v > 0.0 && v <= 0.4; }, "must be a number in (0, 0.4]");
    p.growth_steps = k.count("growth_steps", p.growth_steps, "must be an integer >= 10");
    if (p.growth_steps < 10)
      k.fail("growth_steps", std::to_string(p.growth_steps), "must be >= 10");
    p.max_relaxation_steps =
        k.count("max_relaxation_steps", p.max_relaxation_steps, "must be an integer >= 0");
    p.overlap_tolerance = k.number("overlap_tolerance", p.overlap_tolerance, positive,
                                   "must be a number > 0 (overlap / smaller radius)");
    p.local_damping = k.number(
        "local_damping", p.local_damping, [](double v) { return v >= 0.0 && v < 1.0; },
        "must be a number in [0, 1)");
    k.finish();
  }
  c.packing.seed = s.seed;
  r.finish();
}

// [heap] and [slump] share the procedure and its keys (docs/heap.md, docs/slump.md).
static void read_heap(TableReader& r, HeapConfig& h, bool slump) {
  h.enabled = true;
  if (slump) {
    // The box's two short walls go at once; the profile runs along x on both sides.
    std::vector<std::string> walls = {"x_min", "x_max"};
    if (r.has("walls")) {
      walls = r.string_list("walls", "must be a non-empty array of wall names (removed at once)");
      if (walls.empty()) r.fail("walls", "[]", "must be a non-empty array of wall names");
    }
    h.mould = walls.front();
    h.also_removed.assign(walls.begin() + 1, walls.end());
    h.strip_profile = true;
    h.axis_at_centroid = true;
    h.strip_half_width = r.number("strip_half_width", 0.0, non_negative,
                                  "must be a number >= 0 (m; 0: every grain counts)");
  } else {
    h.mould = r.string("mould", h.mould, "must name the [[wall]] (or [sample] wall) to lift");
  }
  h.floor = r.string("floor", h.floor, "must name the wall the heap rests on");
  h.floor_material = r.string("floor_material", "",
                              "must name a [[material]] for the floor (omit it: the floor keeps its own)");
  if (r.has("remove_at_start")) {
    h.remove_at_start = r.string_list("remove_at_start", "must be an array of wall names");
  }
  const auto ratio = [](double v) { return v > 0.0 && v < 1.0; };
  const std::string ratio_valid = "must be an unbalanced-force ratio in (0, 1)";
  h.settle_unbalanced_force =
      r.number("settle_unbalanced_force", h.settle_unbalanced_force, ratio, ratio_valid);
  if (!slump) {
    h.lift_speed = r.number("lift_speed", 0.0, non_negative,
                            "must be a number >= 0 (m/s; 0: the mould is removed at once)");
  }
  h.settle_max_time =
      r.number("settle_max_time", h.settle_max_time, positive, "must be a number > 0 (s)");
  h.settle_min_time = r.number(
      "settle_min_time", h.settle_min_time,
      [&](double v) { return v >= 0 && v <= h.settle_max_time; },
      "must be a number in [0, settle_max_time] (s)");
  h.rest_unbalanced_force =
      r.number("rest_unbalanced_force", h.rest_unbalanced_force, ratio, ratio_valid);
  h.measure_interval = r.number("measure_interval", h.measure_interval, positive,
                                "must be a number > 0 (s between profile fits)");
  h.max_time_after_removal = r.number("max_time_after_removal", h.max_time_after_removal, positive,
                                      "must be a number > 0 (s)");
  h.profile_time_after_removal =
      r.number("profile_time_after_removal", 0.0, non_negative,
               "must be a number >= 0 (s after the mould goes; 0: read the profile at rest)");
  h.theta_tolerance = kDegree * r.number("theta_tolerance_deg", h.theta_tolerance / kDegree,
                                         positive, "must be a number > 0 (degrees)");
  h.eta_tolerance = r.number("eta_tolerance", h.eta_tolerance, positive, "must be a number > 0");
  h.check_interval = r.count("check_interval", h.check_interval, "must be an integer >= 1");
  if (h.check_interval == 0) r.fail("check_interval", "0", "must be an integer >= 1 (steps)");
  h.max_steps = r.count("max_steps", h.max_steps, "must be an integer >= 1");
  h.bin_width =
      r.number("bin_width", 0.0, non_negative, "must be a number >= 0 (m; 0: the grains' d50)");
}

// The scenario in `root`, parsed from `path` (or given as text under that name).
static Scenario scenario_from_table(const toml::table& root, const std::filesystem::path& path) {
  const std::string file = path.string();
  if (root.contains("sweep")) {
    throw InputError(fmt::format(
        "{}: has a [sweep] table: run its cases with 'micpdem sweep {} --out DIR' (micpdem run "
        "takes a single case; docs/sweep.md)",
        file, file));
  }
  Scenario s;
  s.file = path;
  const std::filesystem::path folder = path.parent_path();
  // Walls the lab tests name, checked once all walls are known (so that a wrong name is refused
  // before any packing or output): table, key, name.
  struct WallReference {
    std::string table, key, name;
  };
  std::vector<WallReference> wall_references;
  for (const auto& [key, node] : root) {
    const std::string k(key.str());
    static const std::set<std::string> top = {
        "simulation",  "stop",   "output", "material",    "particles", "wall",  "bonds",
        "cementation", "sample", "heap",   "compression", "triaxial",  "slump", "damage"};
    if (!top.count(k)) {
      throw InputError(fmt::format(
          "{}: unknown top-level key '{}': valid are [simulation], [stop], [output], [[material]], "
          "[[particles]], [[wall]], [bonds], [cementation], [sample], [heap], [compression], "
          "[triaxial], [slump], [damage]",
          file, k));
    }
  }

  toml::table empty;
  {
    const toml::table* t = subtable(root, "simulation", file);
    TableReader r(t ? *t : empty, file, "[simulation]");
    const std::string name_valid = "must be a non-empty string without control characters";
    s.name = r.string("name", path.stem().string(), name_valid);
    const auto control = [](unsigned char c) { return c < 0x20 || c == 0x7f; };
    if (std::any_of(s.name.begin(), s.name.end(), control)) {
      if (r.has("name")) r.fail("name", describe(*r.get("name")), name_valid);
      std::replace_if(s.name.begin(), s.name.end(), control, '_');  // from the file name
    }
    s.seed = r.count("seed", 1, "must be an integer >= 0");
    if (r.has("time_step")) {
      s.time_step = r.number("time_step", 0.0, positive, "must be a number > 0 (s)");
    }
    s.time_step_safety = r.number(
        "time_step_safety", 0.3, [](double v) { return v > 0.0 && v <= 1.0; },
        "must be a number in (0, 1] (fraction of the critical time step)");
    s.allow_time_step_above_critical = r.boolean("allow_time_step_above_critical", false);
    const std::string health_valid =
        "must be an array of health checks that only warn: \"non_finite\", \"speed\", \"overlap\"";
    s.health_warn_only = r.string_list("health_warn_only", health_valid);
    for (const std::string& check : s.health_warn_only) {
      if (check != "non_finite" && check != "speed" && check != "overlap") {
        r.fail("health_warn_only", "\"" + check + "\"", health_valid);
      }
    }
    s.gravity = r.vec3("gravity", Vec3(0, 0, -9.81), "m/s^2");
    s.local_damping = r.number(
        "local_damping", 0.0, [](double v) { return v >= 0.0 && v < 1.0; },
        "must be a number in [0, 1) (Cundall local damping coefficient)");
    s.verlet_skin = r.number("verlet_skin", 0.0, non_negative,
                             "must be a number >= 0 (m; 0 or omitted: 0.3 x mean radius)");
    s.sort_interval = static_cast<int>(
        r.count("sort_interval", 20, "must be an integer >= 0 (neighbour-list builds; 0: never)"));
    r.finish();
  }
  {
    const toml::table* t = subtable(root, "stop", file);
    TableReader r(t ? *t : empty, file, "[stop]");
    s.stop.max_steps = r.count("max_steps", 0, "must be an integer >= 0 (0: no limit)");
    s.stop.max_time = r.number("max_time", std::numeric_limits<double>::infinity(), positive,
                               "must be a number > 0 (s)");
    s.stop.kinetic_energy_below =
        r.number("kinetic_energy_below", -1.0, positive, "must be a number > 0 (J)");
    s.stop.unbalanced_force_below =
        r.number("unbalanced_force_below", -1.0, positive, "must be a number > 0 (-)");
    s.stop.check_interval = r.count("check_interval", 100, "must be an integer >= 1 (steps)");
    if (s.stop.check_interval == 0)
      r.fail("check_interval", "0", "must be an integer >= 1 (steps)");
    s.stop.min_steps = r.count("min_steps", 0, "must be an integer >= 0 (steps)");
    r.finish();
    if (!root.contains("heap") && !root.contains("compression") && !root.contains("triaxial") &&
        !root.contains("slump") && s.stop.max_steps == 0 && !std::isfinite(s.stop.max_time) &&
        s.stop.kinetic_energy_below < 0 && s.stop.unbalanced_force_below < 0) {
      throw InputError(fmt::format(
          "{}: [stop] has no stop condition: set max_steps, max_time, kinetic_energy_below or "
          "unbalanced_force_below",
          file));
    }
  }
  {
    const toml::table* t = subtable(root, "output", file);
    TableReader r(t ? *t : empty, file, "[output]");
    s.output.history_interval = r.count("history_interval", 100, "must be an integer >= 1 (steps)");
    if (s.output.history_interval == 0) {
      r.fail("history_interval", "0", "must be an integer >= 1 (steps)");
    }
    s.output.snapshot_interval =
        r.count("snapshot_interval", 0, "must be an integer >= 0 (steps; 0: first and last only)");
    s.output.particles_vtk = r.boolean("particles_vtk", true);
    s.output.contacts_vtk = r.boolean("contacts_vtk", true);
    s.output.plots = r.boolean("plots", true);
    if (const toml::node* node = r.get("track_particles")) {
      const std::string valid = "must be an array of particle ids (integers >= 0, in the order "
                                "the particles are made)";
      const toml::array* array = node->as_array();
      if (array == nullptr) r.fail("track_particles", describe(*node), valid);
      for (const toml::node& e : *array) {
        const auto id = e.as_integer();
        if (!id || id->get() < 0) r.fail("track_particles", describe(*node), valid);
        s.output.track_particles.push_back(static_cast<std::uint64_t>(id->get()));
      }
    }
    r.finish();
  }
  const auto materials = table_array(root, "material", file);
  if (materials.empty()) {
    throw InputError(fmt::format("{}: no [[material]] table: define at least one material", file));
  }
  std::set<std::string> material_names;
  for (std::size_t i = 0; i < materials.size(); ++i) {
    TableReader r(*materials[i], file, fmt::format("[[material]] #{}", i + 1));
    Material m = read_material(r);
    if (!material_names.insert(m.name).second) {
      r.fail("name", "\"" + m.name + "\"", "must be unique among materials");
    }
    s.materials.push_back(m);
  }
  auto check_material = [&](TableReader& r, const std::string& name) {
    if (!material_names.count(name)) {
      std::string valid;
      for (const auto& n : material_names) valid += (valid.empty() ? "" : ", ") + n;
      r.fail("material", "\"" + name + "\"", "must name a [[material]]: one of " + valid);
    }
  };
  const auto check_floor_material = [&](TableReader& r, const HeapConfig& h) {
    if (h.floor_material.empty() || material_names.count(h.floor_material)) return;
    std::string valid;
    for (const auto& n : material_names) valid += (valid.empty() ? "" : ", ") + n;
    r.fail("floor_material", "\"" + h.floor_material + "\"", "must name a [[material]]: one of " + valid);
  };
  const auto particle_tables = table_array(root, "particles", file);
  if (particle_tables.empty() && !root.contains("sample")) {
    throw InputError(fmt::format(
        "{}: no [[particles]] table and no [sample]: add at least one particle source", file));
  }
  for (std::size_t i = 0; i < particle_tables.size(); ++i) {
    TableReader r(*particle_tables[i], file, fmt::format("[[particles]] #{}", i + 1));
    ParticleSourceConfig source = read_particles(r, folder);
    check_material(r, source.material);
    s.particles.push_back(source);
  }
  if (const toml::table* t = subtable(root, "bonds", file)) {
    TableReader r(*t, file, "[bonds]");
    BondConfig& b = s.bonds;
    b.enabled = true;
    b.create_at_time = r.number("create_at_time", 0.0, non_negative, "must be a number >= 0 (s)");
    // Stiff bonds (e.g. from the unit cell) need a step far below what the loose grains need
    // while they are poured; this lets the pour run at the grains' step.
    const std::string valid_step =
        "must be a number > 0 (s): the time step from the creation of the bonds on, or \"auto\" "
        "([simulation] time_step_safety x the smaller of the grains' and the bonds' critical step)";
    const toml::node* step = r.get("time_step");
    if (step != nullptr && step->is_string()) {
      const std::string text = step->value_or(std::string());
      if (text != "auto") r.fail("time_step", "\"" + text + "\"", valid_step);
      b.time_step_auto = true;
    } else {
      b.time_step = r.number("time_step", 0.0, [](double v) { return v > 0.0; }, valid_step);
    }
    b.distance_factor = r.number(
        "interaction_distance_factor", 1.0, [](double v) { return v >= 1.0 && v <= 3.0; },
        "must be a number in [1, 3] (pairs closer than factor * (R1 + R2) are bonded)");
    const std::string valid_reference = "must be \"keep_compression\", \"stress_free\" or \"yade\"";
    b.reference = r.string("reference", "keep_compression", valid_reference);
    if (b.reference != "keep_compression" && b.reference != "stress_free" &&
        b.reference != "yade") {
      r.fail("reference", "\"" + b.reference + "\"", valid_reference);
    }
    b.moment_breakage = r.boolean("moment_breakage", false);
    const std::string valid_scaling =
        "must be \"stress\" (cohesions kept when grains are scaled) or \"bond_number\" "
        "(cohesions times the grain scale factor)";
    const std::string scaling = r.string("cohesion_scaling", "stress", valid_scaling);
    if (scaling != "stress" && scaling != "bond_number") {
      r.fail("cohesion_scaling", "\"" + scaling + "\"", valid_scaling);
    }
    b.cohesion_scaling_bond_number = scaling == "bond_number";
    b.walls = r.string_list("walls",
                            "must be an array of wall names (grains touching them are bonded to "
                            "them); [] or absent: no wall bonds");
    const std::string rule = r.string("level_rule", "min", "must be \"min\", \"mean\" or \"max\"");
    if (rule == "min") {
      b.level_rule = LevelRule::kMin;
    } else if (rule == "mean") {
      b.level_rule = LevelRule::kMean;
    } else if (rule == "max") {
      b.level_rule = LevelRule::kMax;
    } else {
      r.fail("level_rule", "\"" + rule + "\"", "must be \"min\", \"mean\" or \"max\"");
    }
    b.rolling_stiffness_given = r.has("rolling_stiffness_coefficient");
    b.twist_stiffness_given = r.has("twist_stiffness_coefficient");
    b.rolling_stiffness_coefficient =
        r.number("rolling_stiffness_coefficient", 0.0, non_negative,
                 "must be a number >= 0 (k_r = coeff * k_s * R1 * R2 on bonds)");
    b.twist_stiffness_coefficient =
        r.number("twist_stiffness_coefficient", 0.0, non_negative,
                 "must be a number >= 0 (k_tw = coeff * k_s * R1 * R2 on bonds)");
    b.twist_friction_given = r.has("twist_friction_coefficient");
    b.twist_friction_coefficient = r.number(
        "twist_friction_coefficient", std::numeric_limits<double>::infinity(), non_negative,
        "must be a number >= 0 (plastic twisting moment eta_tw min(R) |F_n|; omit: elastic)");
    const std::string parameters =
        r.string("parameters", "table", "must be \"table\" or \"explicit\"");
    if (parameters == "table") {
      const std::string table = r.required_string("table",
                                                  "must be the path of a level -> bond parameter "
                                                  "CSV (e.g. data/cementation_bond_params.csv)");
      b.table = folder / table;
      if (!std::filesystem::is_regular_file(b.table)) {
        r.fail("table", "\"" + table + "\"", "file not found at " + b.table.string());
      }
      const std::string interpolation =
          r.string("interpolation", "linear", "must be \"linear\" or \"logarithmic\"");
      if (interpolation != "linear" && interpolation != "logarithmic") {
        r.fail("interpolation", "\"" + interpolation + "\"",
               "must be \"linear\" or \"logarithmic\"");
      }
      b.interpolation = interpolation == "linear" ? LevelInterpolation::kLinear
                                                  : LevelInterpolation::kLogarithmic;
      const std::string friction =
          r.string("friction", "sliding_coefficient",
                   "must be \"sliding_coefficient\" or \"friction_angle\"");
      if (friction != "sliding_coefficient" && friction != "friction_angle") {
        r.fail("friction", "\"" + friction + "\"",
               "must be \"sliding_coefficient\" or \"friction_angle\" (table column to use)");
      }
      b.friction_from_angle = friction == "friction_angle";
      b.bond_zero_level = r.boolean("bond_zero_level", false);
      if (r.has("table_scale")) {
        const toml::table* scale = t->get("table_scale")->as_table();
        const std::string valid = fmt::format(
            "must be a table of column = multiplier (> 0), columns: {}",
            fmt::join(BondTable::scalable_columns(), ", "));
        if (scale == nullptr) r.fail("table_scale", "(not a table)", valid);
        for (const auto& [key, node] : *scale) {
          const std::string name(key.str());
          const auto& names = BondTable::scalable_columns();
          const std::optional<double> v = node.value<double>();
          if (std::find(names.begin(), names.end(), name) == names.end() || !v ||
              !std::isfinite(*v) || *v <= 0) {
            throw InputError(fmt::format("{}: [bonds.table_scale] key '{}' = {}: {}", file, name,
                                         describe(node), valid));
          }
          b.table_scale.emplace_back(name, *v);
        }
      }
    } else if (parameters == "explicit") {
      b.explicit_parameters = true;
      b.normal_cohesion =
          r.required_number("normal_cohesion", non_negative,
                            "must be a number >= 0 (Pa; tensile strength C_n min(R)^2)");
      b.shear_cohesion =
          r.required_number("shear_cohesion", non_negative,
                            "must be a number >= 0 (Pa; C_s min(R)^2 + F_n tan(phi))");
      b.contact_modulus =
          r.required_number("contact_modulus", positive, "must be a number > 0 (Pa; k_n = E_c R)");
      b.stiffness_ratio = r.number("stiffness_ratio", 0.25, non_negative, "must be a number >= 0");
      b.friction_angle = kDegree * r.number(
                                       "friction_angle_deg", 0.5 / kDegree,
                                       [](double v) { return v >= 0.0 && v < 90.0; },
                                       "must be a number in [0, 90) (degrees)");
      b.rolling_friction_coefficient = r.number(
          "rolling_friction_coefficient", std::numeric_limits<double>::infinity(), non_negative,
          "must be a number >= 0 (plastic moment eta R |F_n|; omit: elastic)");
    } else {
      r.fail("parameters", "\"" + parameters + "\"", "must be \"table\" or \"explicit\"");
    }
    r.finish();
  }
  if (const toml::table* t = subtable(root, "cementation", file)) {
    TableReader r(*t, file, "[cementation]");
    if (!s.bonds.enabled) {
      throw InputError(fmt::format(
          "{}: [cementation] needs a [bonds] table (levels set bond parameters)", file));
    }
    CementationConfig& c = s.cementation;
    const std::string model =
        r.string("model", "homogeneous", "must be \"homogeneous\", \"binary\" or \"graded\"");
    const auto level_ok = [](double v) { return v >= 0.0 && v <= 100.0; };
    const std::string level_valid = "must be a level in [0, 100] (% of the pore space)";
    if (model == "homogeneous") {
      c.model = CementationConfig::Model::kHomogeneous;
      c.level = r.required_number("level", level_ok, level_valid);
      c.source = fmt::format("homogeneous {} %", c.level);
    } else if (model == "binary") {
      c.model = CementationConfig::Model::kBinary;
      c.level = r.required_number("level", level_ok, level_valid);
      c.cemented_fraction = r.required_number(
          "cemented_fraction", [](double v) { return v >= 0.0 && v <= 1.0; },
          "must be a fraction in [0, 1] of the grains");
      c.groups = {{c.cemented_fraction, c.level}};
      c.source = fmt::format("binary: {} of the grains at {} %, the rest loose",
                             c.cemented_fraction, c.level);
    } else if (model == "graded") {
      c.model = CementationConfig::Model::kGraded;
      if (r.has("groups")) {
        const toml::node* node = r.get("groups");
        const toml::array* groups = node->as_array();
        const std::string valid =
            "must be an array of [fraction, level %] pairs, fractions summing to at most 1";
        if (!groups || groups->empty()) r.fail("groups", describe(*node), valid);
        double total = 0;
        for (const toml::node& g : *groups) {
          const toml::array* pair = g.as_array();
          if (!pair || pair->size() != 2) r.fail("groups", describe(*node), valid);
          const auto value = [&](std::size_t k) {
            const toml::node& e = *pair->get(k);
            if (auto f = e.as_floating_point()) return f->get();
            if (auto i = e.as_integer()) return static_cast<double>(i->get());
            r.fail("groups", describe(*node), valid);
          };
          const CementationGroup group{value(0), value(1)};
          if (group.fraction <= 0 || group.fraction > 1 || !level_ok(group.level)) {
            r.fail("groups", describe(*node), valid);
          }
          total += group.fraction;
          c.groups.push_back(group);
        }
        if (total > 1.0 + 1e-9) r.fail("groups", describe(*node), valid);
        c.source = "graded: user groups";
      } else {
        const std::string table = r.required_string(
            "table",
            "must be the path of a graded-model CSV (e.g. data/graded_cementation_models.csv)");
        const std::filesystem::path path = folder / table;
        if (!std::filesystem::is_regular_file(path)) {
          r.fail("table", "\"" + table + "\"", "file not found at " + path.string());
        }
        const double number = r.required_number(
            "model_number", [](double v) { return v >= 1 && v == std::floor(v); },
            "must be a model number (integer >= 1) of the table");
        c.groups = read_graded_model(path, static_cast<int>(number));
        c.source = fmt::format("graded model {} of {}", number, path.string());
      }
    } else {
      r.fail("model", "\"" + model + "\"", "must be \"homogeneous\", \"binary\" or \"graded\"");
    }
    r.finish();
  } else if (s.bonds.enabled && !s.bonds.explicit_parameters) {
    throw InputError(
        fmt::format("{}: [bonds] with parameters = \"table\" needs a [cementation] table (model = "
                    "\"homogeneous\" / \"binary\" / \"graded\") to give the levels",
                    file));
  }
  const auto wall_tables = table_array(root, "wall", file);
  for (std::size_t i = 0; i < wall_tables.size(); ++i) {
    TableReader r(*wall_tables[i], file, fmt::format("[[wall]] #{}", i + 1));
    WallConfig w = read_wall(r, i + 1);
    check_material(r, w.material);
    s.walls.push_back(w);
  }
  if (const toml::table* t = subtable(root, "compression", file)) {
    TableReader r(*t, file, "[compression]");
    CompressionConfig& c = s.compression;
    c.enabled = true;
    c.top = r.string("top", c.top, "must name the moving platen wall (normal [0, 0, -1])");
    c.bottom = r.string("bottom", c.bottom, "must name the fixed platen wall");
    wall_references.push_back({"compression", "top", c.top});
    wall_references.push_back({"compression", "bottom", c.bottom});
    if (r.has("remove_at_start")) {
      c.remove_at_start = r.string_list("remove_at_start", "must be an array of wall names");
      for (const std::string& w : c.remove_at_start) {
        wall_references.push_back({"compression", "remove_at_start", w});
      }
    }
    c.start_time = r.number("start_time", 0.0, non_negative, "must be a number >= 0 (s)");
    c.release_time = r.number(
        "release_time", -1.0, [&](double v) { return v >= 0 && v <= c.start_time; },
        "must be a number in [0, start_time] (s; the lateral walls go then)");
    c.strain_rate = r.number("strain_rate", c.strain_rate, positive, "must be a number > 0 (1/s)");
    c.max_axial_strain = r.number(
        "max_axial_strain", c.max_axial_strain, [](double v) { return v > 0 && v < 1; },
        "must be a number in (0, 1)");
    c.stop_after_drop = r.number(
        "stop_after_drop", 0.0, [](double v) { return v >= 0 && v < 1; },
        "must be a number in [0, 1) (0: run to max_axial_strain)");
    c.sample_diameter = r.number("sample_diameter", 0.0, non_negative,
                                 "must be a number >= 0 (m; 0: from the grains)");
    c.record_interval = r.count("record_interval", c.record_interval, "must be an integer >= 1");
    if (c.record_interval == 0) r.fail("record_interval", "0", "must be an integer >= 1 (steps)");
    const std::string valid_peak =
        "must be \"max\" (the largest platen stress) or \"quasi_static\" (the largest where the "
        "Love-Weber stress agrees with the platen's and the inertial number is low)";
    const std::string peak = r.string("peak", "max", valid_peak);
    if (peak != "max" && peak != "quasi_static") r.fail("peak", "\"" + peak + "\"", valid_peak);
    c.peak_quasi_static = peak == "quasi_static";
    c.quasi_static_tolerance = r.number(
        "quasi_static_tolerance", c.quasi_static_tolerance, [](double v) { return v > 0 && v < 1; },
        "must be a number in (0, 1): |Love-Weber - platen| / platen of a quasi-static row");
    c.quasi_static_inertial_number = r.number("quasi_static_inertial_number",
                                              c.quasi_static_inertial_number, positive,
                                              "must be a number > 0 (largest inertial number of "
                                              "a quasi-static row)");
    r.finish();
  }
  if (const toml::table* t = subtable(root, "triaxial", file)) {
    if (root.contains("compression")) {
      throw InputError(fmt::format(
          "{}: [triaxial] and [compression] cannot both drive the platen: keep one", file));
    }
    TableReader r(*t, file, "[triaxial]");
    TriaxialConfig& c = s.triaxial;
    c.enabled = true;
    c.top = r.string("top", c.top, "must name the moving platen wall (normal [0, 0, -1])");
    c.bottom = r.string("bottom", c.bottom, "must name the fixed platen wall (normal [0, 0, 1])");
    wall_references.push_back({"triaxial", "top", c.top});
    wall_references.push_back({"triaxial", "bottom", c.bottom});
    if (r.has("remove_at_start")) {
      c.remove_at_start = r.string_list("remove_at_start", "must be an array of wall names");
      for (const std::string& w : c.remove_at_start) {
        wall_references.push_back({"triaxial", "remove_at_start", w});
      }
    }
    c.confining_pressure =
        r.required_number("confining_pressure", positive, "must be a number > 0 (Pa)");
    c.start_time = r.number("start_time", 0.0, non_negative, "must be a number >= 0 (s)");
    c.pressure_ramp_time = r.number("pressure_ramp_time", c.pressure_ramp_time, non_negative,
                                    "must be a number >= 0 (s; 0: at once)");
    const auto fraction = [](double v) { return v > 0.0 && v < 1.0; };
    c.consolidation_tolerance =
        r.number("consolidation_tolerance", c.consolidation_tolerance, fraction,
                 "must be a number in (0, 1) (fraction of the confining pressure)");
    c.consolidation_unbalanced_force =
        r.number("consolidation_unbalanced_force", c.consolidation_unbalanced_force, fraction,
                 "must be an unbalanced-force ratio in (0, 1)");
    c.consolidation_max_time = r.number("consolidation_max_time", c.consolidation_max_time,
                                        positive, "must be a number > 0 (s)");
    c.hold_checks = static_cast<int>(r.count(
        "hold_checks", static_cast<std::uint64_t>(c.hold_checks), "must be an integer >= 1"));
    if (c.hold_checks < 1) r.fail("hold_checks", "0", "must be an integer >= 1");
    c.check_interval =
        r.count("check_interval", c.check_interval, "must be an integer >= 1 (steps)");
    if (c.check_interval == 0) r.fail("check_interval", "0", "must be an integer >= 1 (steps)");
    c.max_platen_speed =
        r.number("max_platen_speed", c.max_platen_speed, positive, "must be a number > 0 (m/s)");
    c.servo_gain = r.number(
        "servo_gain", c.servo_gain, [](double v) { return v > 0 && v <= 1; },
        "must be a number in (0, 1] (fraction of the stiffness-based correction per step)");
    c.strain_rate = r.number("strain_rate", c.strain_rate, positive, "must be a number > 0 (1/s)");
    c.max_axial_strain =
        r.number("max_axial_strain", c.max_axial_strain, fraction, "must be a number in (0, 1)");
    c.stop_after_drop = r.number(
        "stop_after_drop", 0.0, [](double v) { return v >= 0 && v < 1; },
        "must be a number in [0, 1) (0: run to max_axial_strain)");
    const auto membrane_count = [&](const std::string& key, int fallback, int minimum) {
      const std::string valid = fmt::format(
          "must be 0 (automatic: about one grain per bin) or an "
          "integer >= {}",
          minimum);
      const int v = static_cast<int>(r.count(key, static_cast<std::uint64_t>(fallback), valid));
      if (v != 0 && v < minimum) r.fail(key, std::to_string(v), valid);
      return v;
    };
    c.membrane_sectors = membrane_count("membrane_sectors", 0, 3);
    c.membrane_slices = membrane_count("membrane_slices", 0, 1);
    c.membrane_update_interval = r.count("membrane_update_interval", c.membrane_update_interval,
                                         "must be an integer >= 1 (steps)");
    if (c.membrane_update_interval == 0) {
      r.fail("membrane_update_interval", "0", "must be an integer >= 1 (steps)");
    }
    c.record_interval = r.count("record_interval", c.record_interval, "must be an integer >= 1");
    if (c.record_interval == 0) r.fail("record_interval", "0", "must be an integer >= 1 (steps)");
    r.finish();
  }
  if (const toml::table* t = subtable(root, "damage", file)) {
    if (!root.contains("compression") && !root.contains("triaxial")) {
      throw InputError(fmt::format(
          "{}: [damage] needs a loading test to follow: add [compression] or [triaxial]", file));
    }
    TableReader r(*t, file, "[damage]");
    DamageConfig& d = s.damage;
    d.enabled = r.boolean("enabled", true);
    if (const toml::node* node = r.get("levels")) {
      const std::string valid = "must be an array of fractions of the peak load in (0, 1]";
      const toml::array* array = node->as_array();
      if (!array || array->empty()) r.fail("levels", describe(*node), valid);
      d.levels.clear();
      for (const toml::node& e : *array) {
        d.levels.push_back(r.number_of(
            "levels", e, [](double v) { return v > 0 && v <= 1; }, valid));
      }
    }
    const std::string branch =
        r.string("branch", "before",
                 "must be \"before\" (rising branch), \"after\" (post-peak) or "
                 "\"both\"");
    if (branch == "before") {
      d.branch = DamageConfig::Branch::kBefore;
    } else if (branch == "after") {
      d.branch = DamageConfig::Branch::kAfter;
    } else if (branch == "both") {
      d.branch = DamageConfig::Branch::kBoth;
    } else {
      r.fail("branch", "\"" + branch + "\"",
             "must be \"before\" (rising branch), \"after\" (post-peak) or \"both\"");
    }
    d.separation_fraction =
        r.number("separation_fraction", d.separation_fraction, positive,
                 "must be a number > 0 (fraction of the mean initial inter-grain distance)");
    d.strain_neighbour_factor = r.number(
        "strain_neighbour_factor", d.strain_neighbour_factor, [](double v) { return v >= 1; },
        "must be a number >= 1 (neighbours within this factor x (R_i + R_j))");
    d.map_cell_size = r.number("map_cell_size", d.map_cell_size, non_negative,
                               "must be a number >= 0 (m; 0: 1.5 mean grain diameters)");
    d.snapshot_every_rows = r.count("snapshot_every_rows", d.snapshot_every_rows,
                                    "must be an integer >= 1 (rows of the lab test)");
    if (d.snapshot_every_rows == 0) {
      r.fail("snapshot_every_rows", "0", "must be an integer >= 1 (rows of the lab test)");
    }
    d.images = r.boolean("images", d.images);
    r.finish();
  }
  if (const toml::table* t = subtable(root, "heap", file)) {
    TableReader r(*t, file, "[heap]");
    read_heap(r, s.heap, /*slump=*/false);
    wall_references.push_back({"heap", "mould", s.heap.mould});
    wall_references.push_back({"heap", "floor", s.heap.floor});
    // remove_at_start of a heap names walls removed "if present" (default "top").
    check_floor_material(r, s.heap);
    r.finish();
  }
  if (const toml::table* t = subtable(root, "slump", file)) {
    if (root.contains("heap")) {
      throw InputError(fmt::format("{}: [heap] and [slump] cannot both run: keep one", file));
    }
    TableReader r(*t, file, "[slump]");
    read_heap(r, s.slump, /*slump=*/true);
    wall_references.push_back({"slump", "walls", s.slump.mould});
    for (const std::string& w : s.slump.also_removed) {
      wall_references.push_back({"slump", "walls", w});
    }
    wall_references.push_back({"slump", "floor", s.slump.floor});
    check_floor_material(r, s.slump);
    r.finish();
  }
  if (const toml::table* t = subtable(root, "sample", file)) {
    read_sample(*t, file, folder, s);
    TableReader r(*t, file, "[sample]");
    check_material(r, s.sample.material);
  }
  // The walls a bond may name: the [[wall]]s and the [sample]'s container walls. Names must be
  // unique: bonds, wall forces in the output and the lab tests find a wall by its name.
  std::vector<std::string> wall_names;
  std::vector<Vec3> wall_normals;
  for (const WallConfig& w : s.walls) {
    wall_names.push_back(w.wall.name);
    wall_normals.push_back(w.wall.normal);
  }
  if (s.sample.enabled && s.sample.container_walls) {
    for (const Wall& w : s.sample.container.walls(0)) {
      wall_names.push_back(w.name);
      wall_normals.push_back(w.normal);
    }
  }
  for (std::size_t i = 0; i < wall_names.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (wall_names[i] != wall_names[j]) continue;
      // [[wall]]s come first: j is always a [[wall]]; i is a later [[wall]] or a container wall.
      const std::string other = i < s.walls.size() ? fmt::format("[[wall]] #{}", i + 1)
                                                   : std::string("a [sample] container wall");
      throw InputError(fmt::format(
          "{}: [[wall]] #{} key 'name' = \"{}\": {} has the same name; wall names must be unique",
          file, j + 1, wall_names[i], other));
    }
  }
  if (s.bonds.cohesion_scaling_bond_number &&
      !(s.sample.enabled && s.sample.scaling == SampleConfig::Scaling::kGrainSize)) {
    throw InputError(fmt::format(
        "{}: [bonds] key 'cohesion_scaling' = \"bond_number\": needs [sample] scaling = "
        "\"grain_size\" (the grain scale factor); use \"stress\" otherwise",
        file));
  }
  for (const std::string& name : s.bonds.walls) {
    bool found = false;
    std::string names;
    for (const std::string& w : wall_names) {
      found = found || w == name;
      if (!names.empty()) names += ", ";
      names += w;
    }
    if (!found) {
      throw InputError(
          fmt::format("{}: [bonds] key 'walls' = \"{}\": no wall has that name ([[wall]]s and "
                      "[sample] container walls: {})",
                      file, name, names.empty() ? "none" : names));
    }
  }
  // The lab tests' walls, with the checks their constructors make again on the built walls.
  for (const WallReference& ref : wall_references) {
    const auto it = std::find(wall_names.begin(), wall_names.end(), ref.name);
    if (it == wall_names.end()) {
      std::string names;
      for (const std::string& w : wall_names) names += (names.empty() ? "" : ", ") + w;
      throw InputError(fmt::format(
          "{}: [{}] key '{}' = \"{}\": no wall has that name ([[wall]]s and [sample] container "
          "walls: {})",
          file, ref.table, ref.key, ref.name, names.empty() ? "none" : names));
    }
    const Vec3& normal = wall_normals[static_cast<std::size_t>(it - wall_names.begin())];
    const bool platen = ref.table == "compression" || ref.table == "triaxial";
    if (platen && ref.key == "top" &&
        (std::abs(std::abs(normal.z()) - 1.0) > 1e-12 || normal.z() > 0)) {
      throw InputError(fmt::format(
          "{}: [{}] key 'top' = \"{}\": the top platen must face down (normal [0, 0, -1])", file,
          ref.table, ref.name));
    }
    if (ref.table == "triaxial" && ref.key == "bottom" && std::abs(normal.z() - 1.0) > 1e-12) {
      throw InputError(fmt::format(
          "{}: [triaxial] key 'bottom' = \"{}\": the bottom platen must face up (normal [0, 0, "
          "1])",
          file, ref.name));
    }
  }
  return s;
}

Scenario load_scenario(const std::filesystem::path& path) {
  if (!std::filesystem::is_regular_file(path)) {
    throw InputError(fmt::format("{}: scenario file not found (give the path to a .toml file)",
                                 path.string()));
  }
  return scenario_from_table(parse_toml_file(path), path);
}

Scenario load_scenario_text(const std::string& text, const std::filesystem::path& path) {
  return scenario_from_table(parse_toml_text(text, path), path);
}

Scenario load_scenario_table(const toml::table& root, const std::filesystem::path& path) {
  return scenario_from_table(root, path);
}

}  // namespace micpdem
