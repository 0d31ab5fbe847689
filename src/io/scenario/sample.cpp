#include <fmt/format.h>

#include <cmath>

#include "core/error.hpp"
#include "io/scenario/sections.hpp"

namespace micpdem::scenario_sections {

namespace {

// [sample.distribution]: the grain size distribution.
void read_distribution(const toml::table& t, const std::string& file,
                       const std::filesystem::path& folder, SampleConfig& c) {
  TableReader d(t, file, "[sample.distribution]");
  c.distribution_type = d.required_choice<std::string_view>(
      "type",
      {{"mono", "mono"}, {"uniform", "uniform"}, {"mixture", "mixture"}, {"sieve", "sieve"}});
  if (c.distribution_type == "mono") {
    c.diameter = d.required_number("diameter", positive, "must be a number > 0 (m)");
  } else if (c.distribution_type == "uniform") {
    c.min_diameter = d.required_number("min_diameter", positive, "must be a number > 0 (m)");
    c.max_diameter = d.required_number(
        "max_diameter", [&](double v) { return v > c.min_diameter; },
        "must be a number > min_diameter (m)");
  } else if (c.distribution_type == "mixture") {
    for (const char* key : {"diameters", "mass_fractions"}) {
      const toml::node* node = d.has(key) ? t.get(key) : nullptr;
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
  } else {  // "sieve"
    const std::string name =
        d.required_string("file",
                          "must be the path of a sieve CSV (sieve_mm, percent_passing), e.g. "
                          "data/sand_psd.csv");
    c.sieve_file = folder / name;
    if (!std::filesystem::is_regular_file(c.sieve_file)) {
      d.fail("file", "\"" + name + "\"", "file not found at " + c.sieve_file.string());
    }
  }
  d.finish();
}

// [sample.clumps]: a fraction of the grains joined into clumps.
void read_clumps(TableReader& r, const toml::table& t, SampleConfig& c) {
  const std::string& file = r.file();
  const toml::node* node = t.get("clumps");
  if (!node->is_table()) r.fail("clumps", describe(*node), "must be a table [sample.clumps]");
  TableReader k(*node->as_table(), file, "[sample.clumps]");
  c.clump_fraction = k.required_number(
      "fraction", [](double v) { return v >= 0.0 && v <= 1.0; },
      "must be a number in [0, 1] (fraction of the grains that end up in clumps)");
  c.clump_size = k.choice("kind", 3, {{"dyad", 2}, {"triad", 3}});
  c.touching_gap = k.number("touching_gap", 0.05, non_negative,
                            "must be a number >= 0 (gap / smaller radius below which two grains "
                            "touch)");
  k.finish();
}

// [sample.templates]: a fraction of the inserted grains as template clumps.
void read_templates(TableReader& r, const toml::table& t, SampleConfig& c) {
  const std::string& file = r.file();
  const toml::node* node = t.get("templates");
  if (!node->is_table()) r.fail("templates", describe(*node), "must be a table [sample.templates]");
  TableReader k(*node->as_table(), file, "[sample.templates]");
  c.template_fraction = k.required_number(
      "fraction", [](double v) { return v >= 0.0 && v <= 1.0; },
      "must be a number in [0, 1] (fraction of the inserted grains made of the template)");
  c.template_shape =
      k.choice<std::string_view>("shape", "row", {{"row", "row"}, {"triangle", "triangle"}});
  c.template_spheres = static_cast<int>(
      k.count("spheres", 3, "must be an integer from 2 to 10 (spheres in the row)"));
  if (c.template_spheres < 2 || c.template_spheres > 10) {
    k.fail("spheres", std::to_string(c.template_spheres), "must be an integer from 2 to 10");
  }
  k.finish();
}

// [sample.packing]: the packing procedure's settings.
void read_packing(TableReader& r, const toml::table& t, SampleConfig& c) {
  const std::string& file = r.file();
  const toml::node* node = t.get("packing");
  if (!node->is_table()) r.fail("packing", describe(*node), "must be a table [sample.packing]");
  TableReader k(*node->as_table(), file, "[sample.packing]");
  PackingSettings& p = c.packing;
  p.insertion_solid_fraction = k.number(
      "insertion_solid_fraction", p.insertion_solid_fraction,
      [](double v) { return v > 0.0 && v <= 0.4; }, "must be a number in (0, 0.4]");
  p.growth_steps = k.count("growth_steps", p.growth_steps, "must be an integer >= 10");
  if (p.growth_steps < 10) k.fail("growth_steps", std::to_string(p.growth_steps), "must be >= 10");
  p.max_relaxation_steps =
      k.count("max_relaxation_steps", p.max_relaxation_steps, "must be an integer >= 0");
  p.overlap_tolerance = k.number("overlap_tolerance", p.overlap_tolerance, positive,
                                 "must be a number > 0 (overlap / smaller radius)");
  p.local_damping = k.number(
      "local_damping", p.local_damping, [](double v) { return v >= 0.0 && v < 1.0; },
      "must be a number in [0, 1)");
  k.finish();
}

}  // namespace

// [sample] with its sub-tables [sample.distribution], [sample.clumps], [sample.templates] and
// [sample.packing]; `seed` is the packing's.
SampleConfig read_sample(const toml::table& t, const std::string& file,
                         const std::filesystem::path& folder, std::uint64_t seed,
                         const std::set<std::string>& materials) {
  SampleConfig c;
  c.enabled = true;
  TableReader r(t, file, "[sample]");
  c.material = r.required_string("material", "must name a [[material]] for the grains");
  using Shape = Container::Shape;
  c.container.shape =
      r.choice("shape", Shape::kCylinder, {{"cylinder", Shape::kCylinder}, {"box", Shape::kBox}});
  if (c.container.shape == Shape::kCylinder) {
    c.container.diameter = r.required_number("diameter", positive, "must be a number > 0 (m)");
    c.container.height = r.required_number("height", positive, "must be a number > 0 (m)");
  } else {  // Shape::kBox
    c.container.size = r.required_vec3("size", "m");
    if (c.container.size.minCoeff() <= 0) {
      r.fail("size",
             fmt::format("[{}, {}, {}]", c.container.size.x(), c.container.size.y(),
                         c.container.size.z()),
             "must be three numbers > 0 (m)");
    }
  }
  c.porosity = r.required_number(
      "porosity", [](double v) { return v > 0.0 && v < 1.0; },
      "must be a number in (0, 1) (void volume / container volume)");
  c.packing.target_porosity = c.porosity;
  using Scaling = SampleConfig::Scaling;
  c.scaling = r.choice("scaling", Scaling::kNone,
                       {{"none", Scaling::kNone},
                        {"grain_size", Scaling::kGrainSize},
                        {"sample_size", Scaling::kSampleSize}});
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
                     c.save.find_first_not_of(
                         "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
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
  read_distribution(*dist_node->as_table(), file, folder, c);
  if (r.has("clumps")) read_clumps(r, t, c);
  if (r.has("templates")) read_templates(r, t, c);
  if (r.has("packing")) read_packing(r, t, c);
  c.packing.seed = seed;
  r.finish();
  check_material(r, "material", c.material, materials);
  return c;
}

}  // namespace micpdem::scenario_sections
