#include "unitcell/config.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <limits>
#include <set>

#include "core/error.hpp"
#include "io/toml_reader.hpp"

namespace micpdem::unitcell {

namespace {

// A number in [lo, hi] (both included).
double in_range(TableReader& r, const std::string& key, double fallback, double lo, double hi,
                const std::string& valid) {
  return r.number(
      key, fallback, [&](double v) { return v >= lo && v <= hi; }, valid);
}

void read_geometry(const toml::table& t, const std::string& f, UnitCellConfig& c) {
  TableReader r(t, f, "[geometry]");
  c.grain_radius = in_range(r, "grain_radius", c.grain_radius, 1e-7, 1.0,
                            "must be a grain radius in [1e-7, 1] m");
  c.gap_ratio = in_range(r, "gap_ratio", c.gap_ratio, 0.001, 0.2, "must be g/R in [0.001, 0.2]");
  c.coupling_offset_ratio =
      in_range(r, "coupling_offset_ratio", c.coupling_offset_ratio, 0.0, 0.9,
               "must be in [0, 0.9] (coupled cap starts this x R beyond the grain centre)");
  r.finish();
}

void read_levels(const toml::table& t, const std::string& f, UnitCellConfig& c) {
  TableReader r(t, f, "[levels]");
  if (const toml::node* n = r.get("percent")) {
    const std::string valid = "must be increasing cementation levels in (0, 100] %";
    const toml::array* a = n->as_array();
    if (a == nullptr) r.fail("percent", describe(*n), valid);
    c.levels.clear();
    for (const toml::node& e : *a) {
      const double v = r.number_of(
          "percent", e, [](double v) { return v > 0 && v <= 100; }, valid);
      if (!c.levels.empty() && v <= c.levels.back()) r.fail("percent", describe(*n), valid);
      c.levels.push_back(v);
    }
    if (c.levels.empty()) r.fail("percent", "[]", "must list at least one level");
  }
  c.mapping.mapping = r.choice("mapping", LevelMapping::kRadiusFraction,
                               {{"radius_fraction", LevelMapping::kRadiusFraction},
                                {"pore_volume", LevelMapping::kPoreVolume},
                                {"dvorkin_contact", LevelMapping::kDvorkinContact}});
  c.mapping.bridging_fraction = in_range(r, "bridging_fraction", 1.0, 1e-6, 1.0,
                                         "must be the share of calcite in the bridges, in (0, 1]");
  c.mapping.porosity = in_range(r, "porosity", 0.4, 0.05, 0.95, "must be in [0.05, 0.95]");
  c.mapping.coordination_number =
      in_range(r, "coordination_number", 6.0, 1.0, 20.0, "must be contacts per grain in [1, 20]");
  c.mapping.max_bridge_radius_ratio =
      in_range(r, "max_bridge_radius_ratio", 0.97, 0.05, 1.0, "must be a/R in [0.05, 1]");
  r.finish();
}

// The cement's softening: its integration and the crack band or gradient regularisation.
// Keys of the other regularisation are read (so that finish() lists them as valid) and refused.
void read_softening(TableReader& r, double grain_radius, MaterialParameters& m) {
  m.explicit_softening =
      r.choice("softening_integration", true, {{"explicit", true}, {"implicit", false}});
  const bool gradient =
      r.choice("softening_regularisation", false, {{"crack_band", false}, {"gradient", true}});
  if (gradient) {
    // The field equation needs the implicit update, and the crack band would regularise twice.
    if (const toml::node* n = r.get("softening_band_ratio")) {
      r.fail("softening_band_ratio", describe(*n),
             "is the crack band's width; with softening_regularisation = \"gradient\" the "
             "length is gradient_length_ratio");
    }
    if (const toml::node* n = r.get("softening_integration"); n && m.explicit_softening) {
      r.fail("softening_integration", describe(*n),
             "must be \"implicit\" with softening_regularisation = \"gradient\"");
    }
    m.explicit_softening = false;
    m.softening_reference_length = 0;
    m.nonlocal_length =
        grain_radius * in_range(r, "gradient_length_ratio", kDefaultGradientLengthRatio, 1e-4, 10.0,
                                "must be a gradient length l / R in [1e-4, 10]");
    m.nonlocal_weight =
        in_range(r, "nonlocal_weight", m.nonlocal_weight, 1.0, 10.0,
                 "must be the over-nonlocal weight w in [1, 10] (w > 1 regularises)");
  } else {
    for (const char* key : {"gradient_length_ratio", "nonlocal_weight"}) {
      if (const toml::node* n = r.get(key)) {
        r.fail(key, describe(*n),
               "needs softening_regularisation = \"gradient\" (the crack band's length is "
               "softening_band_ratio)");
      }
    }
    m.softening_reference_length =
        grain_radius *
        in_range(r, "softening_band_ratio", kDefaultSofteningBandRatio, 0.0, 100.0,
                 "must be a crack-band width / R in [0, 100] (0: no regularisation)");
  }
}

// [grain] or (`cement`) [cement]: elastic constants; the cement's yield and softening.
void read_material(const toml::table& t, const std::string& f, const char* name, bool cement,
                   double grain_radius, MaterialParameters& m) {
  const double inf = std::numeric_limits<double>::infinity();
  TableReader r(t, f, fmt::format("[{}]", name));
  m.young_modulus =
      in_range(r, "young_modulus", m.young_modulus, 1.0, 1e13, "must be in [1, 1e13] Pa");
  m.poisson_ratio =
      in_range(r, "poisson_ratio", m.poisson_ratio, 0.0, 0.49, "must be in [0, 0.49]");
  if (cement) {
    m.model = r.choice("model", MaterialModel::kJ2Rankine,
                       {{"elastic", MaterialModel::kElastic},
                        {"j2", MaterialModel::kJ2},
                        {"j2_rankine", MaterialModel::kJ2Rankine}});
    m.compressive_yield_stress = in_range(r, "compressive_yield_stress", m.compressive_yield_stress,
                                          1.0, inf, "must be a stress > 1 Pa");
    m.tensile_yield_stress = in_range(r, "tensile_yield_stress", m.tensile_yield_stress, 1.0, inf,
                                      "must be a stress > 1 Pa");
    m.tension_softening = r.boolean("tension_softening", m.tension_softening);
    m.tensile_ultimate_strain =
        in_range(r, "tensile_ultimate_strain", m.tensile_ultimate_strain, 0.0, 1.0,
                 "must be a strain in [0, 1] (softening ends there)");
    // The softening runs from the strain at the tensile strength to the ultimate strain; with
    // the ultimate strain below the former the law has no softening branch and would silently be
    // the cut-off (e.g. a porous-cement modulus of 60 MPa with the default 0.35e-3).
    const double yield_strain = m.tensile_yield_stress / m.young_modulus;
    if (m.model == MaterialModel::kJ2Rankine && m.tension_softening &&
        !(m.tensile_ultimate_strain > yield_strain)) {
      r.fail("tensile_ultimate_strain", fmt::format("{:g}", m.tensile_ultimate_strain),
             fmt::format("must exceed the strain at the tensile strength, tensile_yield_stress / "
                         "young_modulus = {:g}, with tension_softening = true",
                         yield_strain));
    }
    read_softening(r, grain_radius, m);
  }
  r.finish();
}

void read_mesh(const toml::table& t, const std::string& f, MeshSizes& mesh) {
  TableReader r(t, f, "[mesh]");
  mesh.size_max = in_range(r, "size_max", mesh.size_max, 0.01, 2.0, "must be in [0.01, 2] R");
  mesh.size_min = in_range(r, "size_min", mesh.size_min, 1e-4, 0.5, "must be in [1e-4, 0.5] R");
  mesh.neck_factor =
      in_range(r, "neck_factor", mesh.neck_factor, 0.05, 20.0, "must be in [0.05, 20]");
  mesh.rim_size = in_range(r, "rim_size", mesh.rim_size, 1e-3, 1.0, "must be in [1e-3, 1] R");
  mesh.growth = in_range(r, "growth", mesh.growth, 0.05, 5.0, "must be in [0.05, 5]");
  mesh.bridge_size_ratio = in_range(r, "bridge_size_ratio", mesh.bridge_size_ratio, 0.0, 1.0,
                                    "must be in [0, 1] (element size / bridge radius; 0: off)");
  r.finish();
}

void read_load(const toml::table& t, const std::string& f, UnitCellConfig& c) {
  TableReader r(t, f, "[load]");
  if (r.has("cases")) {
    const std::string valid =
        "must list \"tension\", \"compression\", \"shear\", \"bending\", \"twist\"";
    const std::vector<std::pair<std::string, LoadCase>> names = {
        {"tension", LoadCase::kTension},
        {"compression", LoadCase::kCompression},
        {"shear", LoadCase::kShear},
        {"bending", LoadCase::kBending},
        {"twist", LoadCase::kTwist}};
    c.cases.clear();
    for (const std::string& name : r.string_list("cases", valid)) {
      auto it =
          std::find_if(names.begin(), names.end(), [&](const auto& p) { return p.first == name; });
      if (it == names.end()) r.fail_node("cases", valid);
      c.cases.push_back(it->second);
    }
  }
  LoadCaseOptions& load = c.load;
  const auto increments = [&](const char* key, int fallback, double lo, double hi) {
    const std::string valid = fmt::format("must be an increment count in [{:g}, {:g}]", lo, hi);
    return static_cast<int>(in_range(r, key, fallback, lo, hi, valid));
  };
  load.steps = increments("steps", load.steps, 2, 1000);
  load.softening_steps = increments("softening_steps", load.softening_steps, 2, 1000);
  load.max_increments = increments("max_increments", load.max_increments, 10, 100000);
  load.final_multiple = in_range(r, "final_multiple", load.final_multiple, 0.5, 100,
                                 "must be in [0.5, 100] (x strength estimate / stiffness)");
  load.stop_fraction = in_range(r, "stop_fraction", load.stop_fraction, 0, 0.99,
                                "must be in [0, 0.99] (x peak force)");
  load.tolerance = in_range(r, "tolerance", load.tolerance, 1e-12, 1e-3,
                            "must be in [1e-12, 1e-3] (unbalanced force / reaction)");
  r.finish();
}

// [table]: the level table whose friction and rolling columns the output copies.
void read_table(const toml::table& t, const std::filesystem::path& file, UnitCellConfig& c) {
  TableReader r(t, file.string(), "[table]");
  const std::string source =
      r.string("friction_source", "../../data/cementation_bond_params.csv", "must be a path");
  c.friction_table = file.parent_path() / source;
  if (!std::filesystem::is_regular_file(c.friction_table)) {
    r.fail("friction_source", "\"" + source + "\"",
           "file not found at " + c.friction_table.string());
  }
  r.finish();
}

}  // namespace

UnitCellConfig load_unit_cell_config(const std::filesystem::path& file) {
  UnitCellConfig c;
  c.file = file;
  const std::string f = file.string();
  const toml::table root = parse_toml_file(file);
  const std::set<std::string> known = {"geometry", "levels", "grain", "cement",
                                       "mesh",     "load",   "table"};
  for (const auto& [key, node] : root) {
    if (!known.count(std::string(key.str())) || !node.is_table()) {
      throw InputError(fmt::format(
          "{}: top-level key '{}': must be one of the tables [geometry] [levels] [grain] "
          "[cement] [mesh] [load] [table]",
          f, key.str()));
    }
  }
  const toml::table empty;
  const auto table = [&](const char* key) -> const toml::table& {
    const toml::table* t = root[key].as_table();
    return t ? *t : empty;
  };
  read_geometry(table("geometry"), f, c);
  read_levels(table("levels"), f, c);
  read_material(table("grain"), f, "grain", false, c.grain_radius, c.grain);
  read_material(table("cement"), f, "cement", true, c.grain_radius, c.cement);
  read_mesh(table("mesh"), f, c.mesh);
  read_load(table("load"), f, c);
  read_table(table("table"), file, c);
  return c;
}

}  // namespace micpdem::unitcell
