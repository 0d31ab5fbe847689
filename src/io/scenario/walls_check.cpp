#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "io/scenario/sections.hpp"

namespace micpdem::scenario_sections {

// The walls a bond or a lab test names exist, with the normals the lab tests need, and wall
// names are unique.
void check_wall_names(const Scenario& s, const std::vector<WallReference>& wall_references,
                      const std::string& file) {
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
}

}  // namespace micpdem::scenario_sections
