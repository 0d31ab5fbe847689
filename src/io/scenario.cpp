#include "io/scenario.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <set>
#include <string>

#include "contact/contact_models.hpp"
#include "core/error.hpp"
#include "io/overrides.hpp"
#include "io/scenario/sections.hpp"
#include "io/toml_reader.hpp"

namespace micpdem {

namespace {

using namespace scenario_sections;

// Refuses a [sweep] and any top-level key that is not a scenario table.
void check_top_level(const toml::table& root, const std::string& file) {
  if (root.contains("sweep")) {
    throw InputError(fmt::format(
        "{}: has a [sweep] table: run its cases with 'micpdem sweep {} --out DIR' (micpdem run "
        "takes a single case; docs/sweep.md)",
        file, file));
  }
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
}

// One contact model per scene, and bonds only with a model that takes them (ContactModelRow::bonds:
// the bonds' hand-over to friction and their sliding contacts use the linear law).
void check_contact_models(const Scenario& s, const std::string& file) {
  for (const Material& m : s.materials) {
    if (m.contact_model != s.materials.front().contact_model) {
      throw InputError(fmt::format(
          "{}: [[material]] '{}' has contact_model = \"{}\" and '{}' \"{}\": every material of a "
          "scenario takes the same contact model",
          file, s.materials.front().name, contact_model_row(s.materials.front().contact_model).name,
          m.name, contact_model_row(m.contact_model).name));
    }
  }
  if (s.materials.empty() || !s.bonds.enabled) return;
  const ContactModelRow& model = contact_model_row(s.materials.front().contact_model);
  if (!model.bonds) {
    throw InputError(fmt::format(
        "{}: [bonds] with contact_model = \"{}\": bonded scenarios take the {} contact law "
        "(remove contact_model or the [bonds] table)",
        file, model.name, contact_models().front().name));
  }
}

// The scenario in `root`, parsed from `path` (or given as text under that name). The tables are
// read in this order, so that of two errors in a file the same one is always reported.
Scenario scenario_from_table(const toml::table& root, const std::filesystem::path& path) {
  const std::string file = path.string();
  check_top_level(root, file);
  Scenario s;
  s.file = path;
  const std::filesystem::path folder = path.parent_path();
  // Walls the lab tests name, checked once all walls are known (so that a wrong name is refused
  // before any packing or output).
  std::vector<WallReference> wall_references;
  const toml::table empty;
  const auto table_or_empty = [&](const char* key) -> const toml::table& {
    const toml::table* t = subtable(root, key, file);
    return t ? *t : empty;
  };
  read_simulation(table_or_empty("simulation"), path, s);
  const bool lab_test_stops = root.contains("heap") || root.contains("compression") ||
                              root.contains("triaxial") || root.contains("slump");
  s.stop = read_stop(table_or_empty("stop"), file, lab_test_stops);
  s.output = read_output(table_or_empty("output"), file);
  s.materials = read_materials(root, file);
  const std::set<std::string> materials = material_names(s.materials);
  s.particles = read_particle_sources(root, file, folder, materials, root.contains("sample"));
  if (const toml::table* t = subtable(root, "bonds", file)) s.bonds = read_bonds(*t, file, folder);
  if (const toml::table* t = subtable(root, "cementation", file)) {
    if (!s.bonds.enabled) {
      throw InputError(fmt::format(
          "{}: [cementation] needs a [bonds] table (levels set bond parameters)", file));
    }
    s.cementation = read_cementation(*t, file, folder);
  } else if (s.bonds.enabled && !s.bonds.explicit_parameters) {
    throw InputError(
        fmt::format("{}: [bonds] with parameters = \"table\" needs a [cementation] table (model = "
                    "\"homogeneous\" / \"binary\" / \"graded\") to give the levels",
                    file));
  }
  s.walls = read_walls(root, file, materials);
  if (const toml::table* t = subtable(root, "compression", file)) {
    s.compression = read_compression(*t, file, wall_references);
  }
  if (const toml::table* t = subtable(root, "triaxial", file)) {
    if (root.contains("compression")) {
      throw InputError(fmt::format(
          "{}: [triaxial] and [compression] cannot both drive the platen: keep one", file));
    }
    s.triaxial = read_triaxial(*t, file, wall_references);
  }
  if (const toml::table* t = subtable(root, "damage", file)) {
    if (!root.contains("compression") && !root.contains("triaxial")) {
      throw InputError(fmt::format(
          "{}: [damage] needs a loading test to follow: add [compression] or [triaxial]", file));
    }
    s.damage = read_damage(*t, file);
  }
  if (const toml::table* t = subtable(root, "heap", file)) {
    s.heap = read_heap(*t, file, /*slump=*/false, materials, wall_references);
  }
  if (const toml::table* t = subtable(root, "slump", file)) {
    if (root.contains("heap")) {
      throw InputError(fmt::format("{}: [heap] and [slump] cannot both run: keep one", file));
    }
    s.slump = read_heap(*t, file, /*slump=*/true, materials, wall_references);
  }
  if (const toml::table* t = subtable(root, "sample", file)) {
    s.sample = read_sample(*t, file, folder, s.seed, materials);
  }
  check_wall_names(s, wall_references, file);
  check_contact_models(s, file);
  return s;
}

}  // namespace

Scenario load_scenario(const std::filesystem::path& path) {
  if (!std::filesystem::is_regular_file(path)) {
    throw InputError(
        fmt::format("{}: scenario file not found (give the path to a .toml file)", path.string()));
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
