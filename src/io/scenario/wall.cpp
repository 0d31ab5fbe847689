#include <fmt/format.h>

#include <cmath>

#include "core/error.hpp"
#include "io/scenario/sections.hpp"

namespace micpdem::scenario_sections {

namespace {

WallConfig read_wall(TableReader& r, std::size_t index) {
  WallConfig c;
  Wall& w = c.wall;
  w.name = r.name("name", fmt::format("wall{}", index), "the wall's name, used in history.csv");
  c.material = r.required_string("material", "must name a [[material]]");
  w.shape = r.required_choice<WallShape>("type", {{"plane", WallShape::kPlane},
                                                  {"plate", WallShape::kPlate},
                                                  {"cylinder", WallShape::kCylinder}});
  if (w.shape == WallShape::kPlane) {
    w.origin = r.required_vec3("point", "m");
    w.normal = r.unit_vec3("normal", Vec3::UnitZ());
  } else if (w.shape == WallShape::kPlate) {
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
  } else {  // WallShape::kCylinder
    w.origin = r.required_vec3("base_center", "m");
    w.normal = r.unit_vec3("axis", Vec3::UnitZ());
    w.radius = r.required_number("radius", positive, "must be a number > 0 (m)");
    w.height = r.required_number("height", positive, "must be a number > 0 (m)");
  }
  w.velocity = r.vec3("velocity", Vec3::Zero(), "m/s");
  w.velocity_path = read_motion(r, {"motion_velocity"}, "m/s")[0];
  if (!w.velocity_path.empty()) {
    if (r.has("velocity")) {
      r.fail("velocity", describe(*r.get("velocity")),
             "give either 'velocity' or 'motion_velocity'");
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

// Every [[wall]].
std::vector<WallConfig> read_walls(const toml::table& root, const std::string& file,
                                   const std::set<std::string>& materials) {
  std::vector<WallConfig> out;
  const auto wall_tables = table_array(root, "wall", file);
  for (std::size_t i = 0; i < wall_tables.size(); ++i) {
    TableReader r(*wall_tables[i], file, fmt::format("[[wall]] #{}", i + 1));
    WallConfig w = read_wall(r, i + 1);
    check_material(r, "material", w.material, materials);
    out.push_back(w);
  }
  return out;
}

}  // namespace micpdem::scenario_sections
