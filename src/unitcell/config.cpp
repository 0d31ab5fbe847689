#include "unitcell/config.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <limits>
#include <set>
#include <sstream>

#include "core/error.hpp"

namespace micpdem::unitcell {

namespace {

// One TOML table; remembers the keys read so that unknown ones are rejected (typos).
class Reader {
 public:
  Reader(const toml::table* table, std::string file, std::string name)
      : table_(table), file_(std::move(file)), name_(std::move(name)) {}

  [[noreturn]] void fail(const std::string& key, const std::string& value,
                         const std::string& valid) const {
    throw InputError(fmt::format("{}: [{}] key '{}' = {}: {}", file_, name_, key, value, valid));
  }
  const toml::node* get(const std::string& key) {
    seen_.insert(key);
    return table_ ? table_->get(key) : nullptr;
  }
  double number(const std::string& key, double fallback, double lo, double hi,
                const std::string& valid) {
    const toml::node* n = get(key);
    if (!n) return fallback;
    const auto v = n->value<double>();
    if (!v || !(*v >= lo && *v <= hi)) fail(key, describe(*n), valid);
    return *v;
  }
  bool boolean(const std::string& key, bool fallback) {
    const toml::node* n = get(key);
    if (!n) return fallback;
    if (!n->is_boolean()) fail(key, describe(*n), "must be true or false");
    return **n->as_boolean();
  }
  std::string string(const std::string& key, const std::string& fallback,
                     const std::vector<std::string>& allowed) {
    const toml::node* n = get(key);
    if (!n) return fallback;
    std::string valid = "must be one of";
    for (const auto& a : allowed) valid += " \"" + a + "\"";
    if (!n->is_string()) fail(key, describe(*n), valid);
    const std::string v = **n->as_string();
    if (!allowed.empty() && std::find(allowed.begin(), allowed.end(), v) == allowed.end()) {
      fail(key, "\"" + v + "\"", valid);
    }
    return v;
  }
  // Present in the table (without counting as read).
  const toml::node* peek(const std::string& key) const {
    return table_ ? table_->get(key) : nullptr;
  }
  const toml::array* array(const std::string& key) {
    const toml::node* n = get(key);
    if (!n) return nullptr;
    if (!n->is_array()) fail(key, describe(*n), "must be an array");
    return n->as_array();
  }
  void finish() const {
    if (!table_) return;
    for (const auto& [key, node] : *table_) {
      if (!seen_.count(std::string(key.str()))) {
        fail(std::string(key.str()), describe(node),
             "unknown key (docs/unitcell.md lists the valid ones)");
      }
    }
  }
  static std::string describe(const toml::node& n) {
    std::ostringstream out;
    if (n.is_string()) {
      out << '"' << n.as_string()->get() << '"';
    } else if (n.is_table()) {
      out << "a table";
    } else {
      n.visit([&](auto&& v) { out << v; });
    }
    std::string s = out.str();
    std::replace(s.begin(), s.end(), '\n', ' ');
    return s;
  }

 private:
  const toml::table* table_;
  std::string file_, name_;
  std::set<std::string> seen_;
};

}  // namespace

UnitCellConfig load_unit_cell_config(const std::filesystem::path& file) {
  UnitCellConfig c;
  c.file = file;
  const std::string f = file.string();
  toml::table root;
  try {
    root = toml::parse_file(f);
  } catch (const toml::parse_error& e) {
    throw InputError(fmt::format("{}:{}: {}", f, e.source().begin.line, e.description()));
  }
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
  const double inf = std::numeric_limits<double>::infinity();
  {
    Reader r(root["geometry"].as_table(), f, "geometry");
    c.grain_radius = r.number("grain_radius", c.grain_radius, 1e-7, 1.0,
                              "must be a grain radius in [1e-7, 1] m");
    c.gap_ratio = r.number("gap_ratio", c.gap_ratio, 0.001, 0.2, "must be g/R in [0.001, 0.2]");
    c.coupling_offset_ratio =
        r.number("coupling_offset_ratio", c.coupling_offset_ratio, 0.0, 0.9,
                 "must be in [0, 0.9] (coupled cap starts this x R beyond the grain centre)");
    r.finish();
  }
  {
    Reader r(root["levels"].as_table(), f, "levels");
    if (const toml::array* a = r.array("percent")) {
      c.levels.clear();
      for (const auto& n : *a) {
        const auto v = n.value<double>();
        if (!v || !(*v > 0 && *v <= 100) || (!c.levels.empty() && *v <= c.levels.back())) {
          r.fail("percent", Reader::describe(*a),
                 "must be increasing cementation levels in (0, 100] %");
        }
        c.levels.push_back(*v);
      }
      if (c.levels.empty()) r.fail("percent", "[]", "must list at least one level");
    }
    const std::string mapping = r.string("mapping", "radius_fraction",
                                         {"radius_fraction", "pore_volume", "dvorkin_contact"});
    c.mapping.mapping = mapping == "radius_fraction" ? LevelMapping::kRadiusFraction
                        : mapping == "pore_volume"   ? LevelMapping::kPoreVolume
                                                     : LevelMapping::kDvorkinContact;
    c.mapping.bridging_fraction =
        r.number("bridging_fraction", 1.0, 1e-6, 1.0,
                 "must be the share of calcite in the bridges, in (0, 1]");
    c.mapping.porosity = r.number("porosity", 0.4, 0.05, 0.95, "must be in [0.05, 0.95]");
    c.mapping.coordination_number =
        r.number("coordination_number", 6.0, 1.0, 20.0, "must be contacts per grain in [1, 20]");
    c.mapping.max_bridge_radius_ratio =
        r.number("max_bridge_radius_ratio", 0.97, 0.05, 1.0, "must be a/R in [0.05, 1]");
    r.finish();
  }
  auto read_material = [&](const char* name, MaterialParameters& m, bool cement) {
    Reader r(root[name].as_table(), f, name);
    m.young_modulus =
        r.number("young_modulus", m.young_modulus, 1.0, 1e13, "must be in [1, 1e13] Pa");
    m.poisson_ratio = r.number("poisson_ratio", m.poisson_ratio, 0.0, 0.49, "must be in [0, 0.49]");
    if (cement) {
      const std::string model = r.string("model", "j2_rankine", {"elastic", "j2", "j2_rankine"});
      m.model = model == "elastic" ? MaterialModel::kElastic
                : model == "j2"    ? MaterialModel::kJ2
                                   : MaterialModel::kJ2Rankine;
      m.compressive_yield_stress = r.number("compressive_yield_stress", m.compressive_yield_stress,
                                            1.0, inf, "must be a stress > 1 Pa");
      m.tensile_yield_stress = r.number("tensile_yield_stress", m.tensile_yield_stress, 1.0, inf,
                                        "must be a stress > 1 Pa");
      m.tension_softening = r.boolean("tension_softening", m.tension_softening);
      m.tensile_ultimate_strain =
          r.number("tensile_ultimate_strain", m.tensile_ultimate_strain, 0.0, 1.0,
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
      const std::string integration =
          r.string("softening_integration", "explicit", {"explicit", "implicit"});
      m.explicit_softening = integration == "explicit";
      const std::string regularisation =
          r.string("softening_regularisation", "crack_band", {"crack_band", "gradient"});
      if (regularisation == "gradient") {
        // The field equation needs the implicit update, and the crack band would regularise twice.
        if (const toml::node* n = r.peek("softening_band_ratio")) {
          r.fail("softening_band_ratio", Reader::describe(*n),
                 "is the crack band's width; with softening_regularisation = \"gradient\" the "
                 "length is gradient_length_ratio");
        }
        if (const toml::node* n = r.peek("softening_integration"); n && m.explicit_softening) {
          r.fail("softening_integration", Reader::describe(*n),
                 "must be \"implicit\" with softening_regularisation = \"gradient\"");
        }
        m.explicit_softening = false;
        m.softening_reference_length = 0;
        m.nonlocal_length =
            c.grain_radius * r.number("gradient_length_ratio", kDefaultGradientLengthRatio, 1e-4,
                                      10.0, "must be a gradient length l / R in [1e-4, 10]");
        m.nonlocal_weight =
            r.number("nonlocal_weight", m.nonlocal_weight, 1.0, 10.0,
                     "must be the over-nonlocal weight w in [1, 10] (w > 1 regularises)");
      } else {
        for (const char* key : {"gradient_length_ratio", "nonlocal_weight"}) {
          if (const toml::node* n = r.peek(key)) {
            r.fail(key, Reader::describe(*n),
                   "needs softening_regularisation = \"gradient\" (the crack band's length is "
                   "softening_band_ratio)");
          }
        }
        m.softening_reference_length =
            c.grain_radius *
            r.number("softening_band_ratio", kDefaultSofteningBandRatio, 0.0, 100.0,
                     "must be a crack-band width / R in [0, 100] (0: no regularisation)");
      }
    }
    r.finish();
  };
  read_material("grain", c.grain, false);
  read_material("cement", c.cement, true);
  {
    Reader r(root["mesh"].as_table(), f, "mesh");
    c.mesh.size_max = r.number("size_max", c.mesh.size_max, 0.01, 2.0, "must be in [0.01, 2] R");
    c.mesh.size_min = r.number("size_min", c.mesh.size_min, 1e-4, 0.5, "must be in [1e-4, 0.5] R");
    c.mesh.neck_factor =
        r.number("neck_factor", c.mesh.neck_factor, 0.05, 20.0, "must be in [0.05, 20]");
    c.mesh.rim_size = r.number("rim_size", c.mesh.rim_size, 1e-3, 1.0, "must be in [1e-3, 1] R");
    c.mesh.growth = r.number("growth", c.mesh.growth, 0.05, 5.0, "must be in [0.05, 5]");
    c.mesh.bridge_size_ratio = r.number("bridge_size_ratio", c.mesh.bridge_size_ratio, 0.0, 1.0,
                                        "must be in [0, 1] (element size / bridge radius; 0: off)");
    r.finish();
  }
  {
    Reader r(root["load"].as_table(), f, "load");
    if (const toml::array* a = r.array("cases")) {
      c.cases.clear();
      for (const auto& n : *a) {
        const auto v = n.value<std::string>();
        const std::vector<std::pair<std::string, LoadCase>> names = {
            {"tension", LoadCase::kTension},
            {"compression", LoadCase::kCompression},
            {"shear", LoadCase::kShear},
            {"bending", LoadCase::kBending},
            {"twist", LoadCase::kTwist}};
        auto it = std::find_if(names.begin(), names.end(),
                               [&](const auto& p) { return v && p.first == *v; });
        if (it == names.end()) {
          r.fail("cases", Reader::describe(*a),
                 "must list \"tension\", \"compression\", \"shear\", \"bending\", \"twist\"");
        }
        c.cases.push_back(it->second);
      }
    }
    c.load.steps = static_cast<int>(
        r.number("steps", c.load.steps, 2, 1000, "must be an increment count in [2, 1000]"));
    c.load.softening_steps =
        static_cast<int>(r.number("softening_steps", c.load.softening_steps, 2, 1000,
                                  "must be an increment count in [2, 1000]"));
    c.load.max_increments =
        static_cast<int>(r.number("max_increments", c.load.max_increments, 10, 100000,
                                  "must be an increment count in [10, 100000]"));
    c.load.final_multiple = r.number("final_multiple", c.load.final_multiple, 0.5, 100,
                                     "must be in [0.5, 100] (x strength estimate / stiffness)");
    c.load.stop_fraction = r.number("stop_fraction", c.load.stop_fraction, 0, 0.99,
                                    "must be in [0, 0.99] (x peak force)");
    c.load.tolerance = r.number("tolerance", c.load.tolerance, 1e-12, 1e-3,
                                "must be in [1e-12, 1e-3] (unbalanced force / reaction)");
    r.finish();
  }
  {
    Reader r(root["table"].as_table(), f, "table");
    const toml::node* n = r.get("friction_source");
    std::string source = "../../data/cementation_bond_params.csv";
    if (n) {
      if (!n->is_string()) r.fail("friction_source", Reader::describe(*n), "must be a path");
      source = **n->as_string();
    }
    c.friction_table = file.parent_path() / source;
    if (!std::filesystem::is_regular_file(c.friction_table)) {
      r.fail("friction_source", "\"" + source + "\"",
             "file not found at " + c.friction_table.string());
    }
    r.finish();
  }
  return c;
}

}  // namespace micpdem::unitcell
