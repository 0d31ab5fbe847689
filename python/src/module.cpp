// The Python module micpdem._core (pybind11): scenarios, a Simulation that steps as `micpdem run`
// does (bonds created at [bonds] create_at_time), read-only numpy views of the particle arrays,
// contacts, bonds and cracks as structured arrays. The pure-Python part (python/micpdem/) adds
// the dict -> TOML conversion, micpdem.run() and the result folder readers. docs/python.md.
#include <omp.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cstring>
#include <limits>
#include <optional>
#include <tuple>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "core/error.hpp"
#include "io/build.hpp"
#include "io/scenario.hpp"
#include "micpdem/version.hpp"
#include "sim/simulation.hpp"
#include "sim/time_step.hpp"

namespace py = pybind11;
using namespace micpdem;

static_assert(sizeof(Vec3) == 3 * sizeof(double), "Vec3 must be three packed doubles");
static_assert(sizeof(std::uint8_t) == sizeof(bool), "fixed flags viewed as numpy bool");

namespace {

py::object vec_list(const Vec3& v) { return py::make_tuple(v.x(), v.y(), v.z()); }

std::vector<std::string> lab_tests_of(const Scenario& s) {
  std::vector<std::string> out;
  if (s.heap.enabled) out.push_back("heap");
  if (s.slump.enabled) out.push_back("slump");
  if (s.compression.enabled) out.push_back("compression");
  if (s.triaxial.enabled) out.push_back("triaxial");
  if (s.damage.enabled) out.push_back("damage");
  return out;
}

// One simulation built from a scenario, stepped as the run loop of `micpdem run` steps it
// (src/app/run_command.cpp): bonds are created before the first step at or after [bonds]
// create_at_time, with [bonds] time_step and the bonds' critical time step check. The lab tests
// ([heap], [compression], ...) are not driven here (micpdem.run() runs the program for them).
class PySimulation {
 public:
  PySimulation(const Scenario& scenario, int threads) : scenario_(scenario), threads_(threads) {
    if (threads < 1) {
      throw InputError(fmt::format("threads = {}: must be an integer >= 1", threads));
    }
    omp_set_num_threads(threads_);  // a [sample] packing is generated in the build
    built_ = build_simulation(scenario_);
    bonded_ = !built_.bonds;
    create_bonds_when_due();
  }

  Simulation& sim() { return *built_.simulation; }
  const Simulation& sim() const { return *built_.simulation; }
  const BuiltScenario& built() const { return built_; }
  const Scenario& scenario() const { return scenario_; }
  int threads() const { return threads_; }
  bool bonded() const { return bonded_; }
  std::size_t bonds_created() const { return bonds_created_; }

  // Steps n times with the GIL released (in chunks, so that Ctrl-C is seen).
  void step(std::uint64_t n) {
    guard_idle();
    std::uint64_t done = 0;
    while (done < n) {
      const std::uint64_t chunk = std::min<std::uint64_t>(n - done, kChunk);
      run_released([&] {
        for (std::uint64_t s = 0; s < chunk; ++s) advance();
      });
      done += chunk;
      flush_warnings();
      if (PyErr_CheckSignals() != 0) throw py::error_already_set();
    }
  }

  // Steps until a stop condition; returns its name. until: s; steps: a number of steps from now;
  // use_stop: the scenario's [stop] conditions as `micpdem run` tests them; callback(sim) every
  // `every` steps, with the GIL held; a callback that returns False stops the run.
  std::string run(std::optional<double> until, std::optional<std::uint64_t> steps,
                  py::object callback, std::uint64_t every, bool use_stop, py::object self) {
    guard_idle();
    if (every == 0) throw py::value_error("every must be an integer >= 1 (steps)");
    if (until && !(*until == *until)) throw py::value_error("until must be a number (s)");
    const StopConfig& stop = scenario_.stop;
    const bool bounded = until || steps ||
                         (use_stop && (stop.max_steps > 0 || std::isfinite(stop.max_time) ||
                                       stop.kinetic_energy_below > 0 ||
                                       stop.unbalanced_force_below > 0));
    if (!bounded) {
      throw py::value_error(
          "run() needs until= (s), steps= or a [stop] condition of the scenario (use_stop=True)");
    }
    if (steps && *steps == 0) return "steps";
    if (until && sim().time() >= *until * (1 - 1e-12)) return "until";
    const std::uint64_t first = sim().step_count();
    std::string reason;
    std::uint64_t since_callback = 0;
    while (reason.empty()) {
      const std::uint64_t chunk = callback.is_none() ? kChunk : every - since_callback;
      run_released([&] {
        for (std::uint64_t s = 0; s < chunk && reason.empty(); ++s) {
          advance();
          ++since_callback;
          reason = stop_reason(until, steps ? std::optional<std::uint64_t>(first + *steps)
                                            : std::nullopt,
                               use_stop);
        }
      });
      flush_warnings();
      if (PyErr_CheckSignals() != 0) throw py::error_already_set();
      if (!callback.is_none() && since_callback >= every) {
        since_callback = 0;
        py::object r = callback(self);
        if (!r.is_none() && reason.empty()) {
          const int truth = PyObject_IsTrue(r.ptr());
          if (truth < 0) throw py::error_already_set();
          if (truth == 0) reason = "callback";
        }
      }
    }
    return reason;
  }

  void set_velocity(const std::vector<ParticleId>& ids, py::array_t<double> v, bool angular) {
    guard_idle();
    ParticleStore& p = sim().particles();
    const auto rows = check_rows(v, ids.size(), angular ? "angular velocity" : "velocity");
    for (std::size_t k = 0; k < ids.size(); ++k) {
      const std::uint32_t i = checked_index(ids[k]);
      if (p.clump[i] != kNoClump) {
        throw py::value_error(fmt::format(
            "particle {} is a member of clump {}: its velocity is the clump's", ids[k], p.clump[i]));
      }
      const double* row = v.data() + (rows == 1 ? 0 : 3 * k);
      (angular ? p.angular_velocity : p.velocity)[i] = Vec3(row[0], row[1], row[2]);
    }
  }

  void fix(const std::vector<ParticleId>& ids, bool fixed) {
    guard_idle();
    ParticleStore& p = sim().particles();
    for (ParticleId id : ids) {
      const std::uint32_t i = checked_index(id);
      if (p.clump[i] != kNoClump) {
        throw py::value_error(
            fmt::format("particle {} is a member of clump {}: clumps cannot be fixed", id,
                        p.clump[i]));
      }
    }
    for (ParticleId id : ids) p.fixed[p.index_of(id)] = fixed ? 1 : 0;
  }

  void set_time_step(double dt) {
    guard_idle();
    if (!(dt > 0) || !std::isfinite(dt)) throw py::value_error("time_step must be a number > 0 (s)");
    sim().set_time_step(dt);
  }

  // The messages that `micpdem run` prints as warnings, as Python RuntimeWarnings (GIL held).
  void flush_warnings() {
    std::vector<std::string> w;
    w.swap(warnings_);
    for (const std::string& message : w) {
      if (PyErr_WarnEx(PyExc_RuntimeWarning, message.c_str(), 1) != 0) {
        throw py::error_already_set();
      }
    }
  }

  std::uint32_t checked_index(ParticleId id) const {
    if (id >= sim().particles().size()) {
      throw py::index_error(fmt::format("particle id {}: valid ids are 0..{}", id,
                                        sim().particles().size() - 1));
    }
    return sim().particles().index_of(id);
  }

 private:
  static constexpr std::uint64_t kChunk = 256;

  void guard_idle() const {
    if (busy_) throw std::runtime_error("the simulation is stepping in another thread");
  }

  template <typename F>
  void run_released(F&& work) {
    busy_ = true;
    try {
      py::gil_scoped_release release;
      omp_set_num_threads(threads_);
      work();
    } catch (...) {
      busy_ = false;
      throw;
    }
    busy_ = false;
  }

  static std::size_t check_rows(const py::array_t<double>& v, std::size_t n, const char* what) {
    if (v.ndim() == 1 && v.shape(0) == 3) return 1;
    if (v.ndim() == 2 && v.shape(1) == 3 && static_cast<std::size_t>(v.shape(0)) == n) return n;
    throw py::value_error(fmt::format("{}: give shape (3,) or ({}, 3)", what, n));
  }

  // One step of the run loop: bonds when due, then Simulation::step().
  void advance() {
    create_bonds_when_due();
    sim().step();
  }

  std::string stop_reason(const std::optional<double>& until,
                          const std::optional<std::uint64_t>& last_step, bool use_stop) const {
    const Simulation& s = sim();
    const std::uint64_t step = s.step_count();
    if (last_step && step >= *last_step) return "steps";
    if (until && s.time() >= *until * (1 - 1e-12)) return "until";
    if (!use_stop) return "";
    const StopConfig& stop = scenario_.stop;
    if (stop.max_steps > 0 && step >= stop.max_steps) return "max_steps";
    if (s.time() >= stop.max_time * (1 - 1e-12)) return "max_time";
    if (step % stop.check_interval == 0 && step >= stop.min_steps) {
      if (stop.kinetic_energy_below > 0 && s.kinetic_energy() < stop.kinetic_energy_below) {
        return "kinetic_energy_below";
      }
      const double ratio = s.unbalanced_force_ratio();
      if (stop.unbalanced_force_below > 0 && ratio == ratio &&
          ratio < stop.unbalanced_force_below) {
        return "unbalanced_force_below";
      }
    }
    return "";
  }

  // As in src/app/run_command.cpp (messages kept as warnings instead of printed).
  void create_bonds_when_due() {
    Simulation& s = sim();
    if (bonded_ || s.time() < built_.bond_time * (1 - 1e-12)) return;
    bonds_created_ = s.create_bonds(built_.bond_creation, built_.bond_factory);
    bonded_ = true;
    if (built_.bond_time_step > 0) s.set_time_step(built_.bond_time_step);
    const double bond_dt = estimate_bond_critical_time_step(s);
    if (s.time_step() > bond_dt) {
      const std::string message = fmt::format(
          "{}: time step {:g} s is above the critical time step {:.4g} s of the bonds (stiffer "
          "than the grain contacts); lower [simulation] time_step or set [bonds] time_step{}",
          scenario_.file.string(), s.time_step(), bond_dt,
          scenario_.allow_time_step_above_critical ? " (allowed by allow_time_step_above_critical)"
                                                   : "");
      if (!scenario_.allow_time_step_above_critical) throw InputError(message);
      warnings_.push_back(message);
    }
    double max_level = 0, min_level = 100;
    for (const BondParameters& b : s.bonds().parameters) {
      max_level = std::max(max_level, b.level);
      min_level = std::min(min_level, b.level);
    }
    if (bonds_created_ && (max_level > built_.bond_table_range.second ||
                           min_level < built_.bond_table_range.first)) {
      warnings_.push_back(fmt::format(
          "bond levels {}-{} % reach outside the table's {}-{} %: those bonds use the table's "
          "nearest row",
          min_level, max_level, built_.bond_table_range.first, built_.bond_table_range.second));
    }
  }

  Scenario scenario_;
  BuiltScenario built_;
  int threads_ = 1;
  bool bonded_ = false;
  std::size_t bonds_created_ = 0;
  std::vector<std::string> warnings_;
  std::atomic<bool> busy_{false};
};

// A read-only numpy view of a std::vector that the Simulation owns; `owner` (the Python
// Simulation) is the array's base, so the memory lives as long as the array.
template <typename T>
py::array view(const std::vector<T>& data, std::vector<py::ssize_t> shape,
               std::vector<py::ssize_t> strides, py::dtype dtype, py::handle owner) {
  py::array a(dtype, std::move(shape), std::move(strides), data.data(), owner);
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

py::array vec3_view(const std::vector<Vec3>& data, py::handle owner) {
  const auto n = static_cast<py::ssize_t>(data.size());
  return py::array(view(data, {n, 3}, {3 * sizeof(double), sizeof(double)},
                        py::dtype::of<double>(), owner));
}

template <typename T>
py::array scalar_view(const std::vector<T>& data, py::handle owner, py::dtype dtype) {
  return view(data, {static_cast<py::ssize_t>(data.size())}, {sizeof(T)}, dtype, owner);
}

// Structured arrays (copies) of contacts, bonds and cracks.
#pragma pack(push, 1)
struct ContactRow {
  std::uint32_t id_1, id_2;
  std::int32_t wall;
  double normal[3];
  double penetration;
  double normal_force;
  double shear_force[3];
  double force[3];
  double rolling_moment[3];
  double twist_moment[3];
  bool bonded;
};
struct BondRow {
  std::uint32_t id_1, id_2;
  std::int32_t wall;
  bool intact, broken, sliding;
  double level;
  double normal[3];
  double normal_force;
  double shear_force[3];
  double rolling_moment[3];
  double twist_moment[3];
  double reference_penetration;
  double normal_stiffness, shear_stiffness, normal_adhesion, shear_adhesion;
};
struct CrackRow {
  double time;
  std::uint64_t step;
  std::uint32_t id_1, id_2;
  std::int32_t wall;
  double position[3];
  std::uint8_t mode;
  double bending_moment, twist_moment, normal_force, shear_force, level;
};
#pragma pack(pop)

void put(double* out, const Vec3& v) {
  out[0] = v.x();
  out[1] = v.y();
  out[2] = v.z();
}

py::dtype make_dtype(const std::vector<std::pair<std::string, std::string>>& fields,
                     std::size_t itemsize) {
  py::list names, formats;
  for (const auto& [n, f] : fields) {
    names.append(n);
    formats.append(f);
  }
  py::dict d;
  d["names"] = names;
  d["formats"] = formats;
  py::dtype dt = py::dtype::from_args(d);
  if (static_cast<std::size_t>(dt.itemsize()) != itemsize) {
    throw std::logic_error("structured dtype does not match its C++ row");
  }
  return dt;
}

template <typename Row>
py::array rows_array(const std::vector<Row>& rows, const py::dtype& dtype) {
  py::array a(dtype, std::vector<py::ssize_t>{static_cast<py::ssize_t>(rows.size())}, std::vector<py::ssize_t>{});
  if (!rows.empty()) std::memcpy(a.mutable_data(), rows.data(), rows.size() * sizeof(Row));
  return a;
}

py::array contacts_array(const Simulation& sim) {
  // Never destroyed: a static Python object must not outlive the interpreter.
  static const py::dtype& dtype = *new py::dtype(make_dtype(
      {{"id_1", "<u4"},           {"id_2", "<u4"},          {"wall", "<i4"},
       {"normal", "(3,)<f8"},     {"penetration", "<f8"},   {"normal_force", "<f8"},
       {"shear_force", "(3,)<f8"}, {"force", "(3,)<f8"},     {"rolling_moment", "(3,)<f8"},
       {"twist_moment", "(3,)<f8"}, {"bonded", "?"}},
      sizeof(ContactRow)));
  const ParticleStore& p = sim.particles();
  const NeighborList& nl = sim.neighbors();
  const ContactSlots& pairs = sim.pair_contacts();
  const ContactSlots& walls = sim.wall_contacts();
  // Intact grain-grain bonds, for the `bonded` flag (bonds are sorted by (id_1, id_2)).
  const BondSlots& bonds = sim.bonds();
  auto bonded = [&](ParticleId a, ParticleId b) {
    std::size_t lo = 0, hi = bonds.size();
    while (lo < hi) {
      const std::size_t mid = (lo + hi) / 2;
      if (std::pair(bonds.id_1[mid], bonds.id_2[mid]) < std::pair(a, b)) {
        lo = mid + 1;
      } else {
        hi = mid;
      }
    }
    return lo < bonds.size() && bonds.id_1[lo] == a && bonds.id_2[lo] == b && bonds.intact[lo];
  };
  std::vector<ContactRow> rows;
  auto add = [&](ParticleId a, ParticleId b, int wall, const ContactSlots& slots, std::size_t e) {
    const ContactHistory& h = slots.history[e];
    ContactRow r{};
    r.id_1 = a;
    r.id_2 = b;
    r.wall = wall;
    put(r.normal, h.normal);
    r.penetration = h.penetration;
    r.normal_force = h.normal_force;
    put(r.shear_force, h.shear_force);
    put(r.force, Vec3(h.normal_force * h.normal + h.shear_force));
    if (slots.has_moments()) {
      put(r.rolling_moment, slots.moment_history[e].rolling_moment);
      put(r.twist_moment, slots.moment_history[e].twist_moment);
    }
    r.bonded = wall < 0 && bonded(a, b);
    rows.push_back(r);
  };
  for (std::size_t i = 0; i < p.size() && nl.build_count() > 0; ++i) {
    for (std::uint32_t e = nl.pair_start[i]; e < nl.pair_start[i + 1]; ++e) {
      if (pairs.active[e]) add(p.id[i], nl.pair_partner_id[e], -1, pairs, e);
    }
    for (std::uint32_t e = nl.wall_start[i]; e < nl.wall_start[i + 1]; ++e) {
      if (walls.active[e]) add(p.id[i], p.id[i], nl.wall_index[e], walls, e);
    }
  }
  std::sort(rows.begin(), rows.end(), [](const ContactRow& x, const ContactRow& y) {
    return std::tuple(x.id_1, x.wall, x.id_2) < std::tuple(y.id_1, y.wall, y.id_2);
  });
  return rows_array(rows, dtype);
}

py::array bonds_array(const Simulation& sim) {
  // Never destroyed: a static Python object must not outlive the interpreter.
  static const py::dtype& dtype = *new py::dtype(make_dtype(
      {{"id_1", "<u4"},
       {"id_2", "<u4"},
       {"wall", "<i4"},
       {"intact", "?"},
       {"broken", "?"},
       {"sliding", "?"},
       {"level", "<f8"},
       {"normal", "(3,)<f8"},
       {"normal_force", "<f8"},
       {"shear_force", "(3,)<f8"},
       {"rolling_moment", "(3,)<f8"},
       {"twist_moment", "(3,)<f8"},
       {"reference_penetration", "<f8"},
       {"normal_stiffness", "<f8"},
       {"shear_stiffness", "<f8"},
       {"normal_adhesion", "<f8"},
       {"shear_adhesion", "<f8"}},
      sizeof(BondRow)));
  std::vector<BondRow> rows;
  auto add = [&](ParticleId a, ParticleId b, int wall, const BondParameters& bp,
                 const BondState& s, bool intact, bool sliding) {
    BondRow r{};
    r.id_1 = a;
    r.id_2 = b;
    r.wall = wall;
    r.intact = intact;
    r.broken = !intact;
    r.sliding = sliding;
    r.level = bp.level;
    put(r.normal, s.normal);
    r.normal_force = s.normal_force;
    put(r.shear_force, s.shear_force);
    put(r.rolling_moment, s.rolling_moment);
    put(r.twist_moment, s.twist_moment);
    r.reference_penetration = s.reference_penetration;
    r.normal_stiffness = bp.normal_stiffness;
    r.shear_stiffness = bp.shear_stiffness;
    r.normal_adhesion = bp.normal_adhesion;
    r.shear_adhesion = bp.shear_adhesion;
    rows.push_back(r);
  };
  const BondSlots& b = sim.bonds();
  for (std::size_t k = 0; k < b.size(); ++k) {
    add(b.id_1[k], b.id_2[k], -1, b.parameters[k], b.state[k], b.intact[k], b.sliding[k]);
  }
  const WallBondSlots& w = sim.wall_bonds();
  for (std::size_t k = 0; k < w.size(); ++k) {
    add(w.id[k], w.id[k], w.wall[k], w.parameters[k], w.state[k], w.intact[k], w.sliding[k]);
  }
  return rows_array(rows, dtype);
}

py::array cracks_array(const Simulation& sim) {
  // Never destroyed: a static Python object must not outlive the interpreter.
  static const py::dtype& dtype = *new py::dtype(make_dtype(
      {{"time", "<f8"},
       {"step", "<u8"},
       {"id_1", "<u4"},
       {"id_2", "<u4"},
       {"wall", "<i4"},
       {"position", "(3,)<f8"},
       {"mode", "u1"},
       {"bending_moment", "<f8"},
       {"twist_moment", "<f8"},
       {"normal_force", "<f8"},
       {"shear_force", "<f8"},
       {"level", "<f8"}},
      sizeof(CrackRow)));
  std::vector<CrackRow> rows;
  for (const CrackRecord& c : sim.cracks()) {
    CrackRow r{};
    r.time = c.time;
    r.step = c.step;
    r.id_1 = c.id_1;
    r.id_2 = c.id_2;
    r.wall = c.wall;
    put(r.position, c.position);
    r.mode = static_cast<std::uint8_t>(c.mode);
    r.bending_moment = c.bending_moment;
    r.twist_moment = c.twist_moment;
    r.normal_force = c.normal_force;
    r.shear_force = c.shear_force;
    r.level = c.level;
    rows.push_back(r);
  }
  return rows_array(rows, dtype);
}

py::object finite_or_none(double v) {
  return std::isfinite(v) ? py::object(py::float_(v)) : py::object(py::none());
}

py::dict summary_dict(const PySimulation& ps) {
  const Simulation& sim = ps.sim();
  const ContactStatistics c = sim.contact_statistics();
  py::dict d;
  d["name"] = ps.scenario().name;
  d["scenario"] = ps.scenario().file.string();
  d["seed"] = ps.scenario().seed;
  d["threads"] = ps.threads();
  d["steps"] = sim.step_count();
  d["simulated_time"] = sim.time();
  d["time_step"] = sim.time_step();
  d["critical_time_step"] = ps.built().critical.value;
  d["particles"] = sim.particles().size();
  d["clumps"] = sim.clumps().size();
  d["walls"] = sim.walls().size();
  d["neighbor_list_builds"] = sim.neighbors().build_count();
  d["state_hash"] = sim.state_hash();
  py::dict f;
  f["kinetic_energy"] = sim.kinetic_energy();
  f["elastic_energy"] = sim.elastic_energy();
  f["unbalanced_force_ratio"] = finite_or_none(sim.unbalanced_force_ratio());
  f["contact_count"] = c.contact_count;
  f["wall_contact_count"] = c.wall_contact_count;
  f["mean_contact_force"] = c.mean_contact_force;
  d["final"] = f;
  if (ps.built().bonds) {
    py::dict b;
    b["created"] = ps.bonded() ? py::object(py::int_(sim.bonds().size() + sim.wall_bonds().size()))
                               : py::object(py::none());
    b["create_at_time"] = ps.built().bond_time;
    b["intact"] = sim.intact_bond_count();
    b["broken"] = sim.cracks().size();
    d["bonds"] = b;
  }
  d["lab_tests"] = lab_tests_of(ps.scenario());
  return d;
}

py::list walls_list(const Simulation& sim) {
  py::list out;
  for (const Wall& w : sim.walls()) {
    py::dict d;
    d["name"] = w.name;
    d["origin"] = vec_list(w.origin);
    d["velocity"] = vec_list(w.velocity);
    d["active"] = w.active;
    d["force"] = vec_list(w.force);
    d["torque"] = vec_list(w.torque);
    d["radial_force"] = w.radial_force;
    out.append(d);
  }
  return out;
}

std::vector<ParticleId> as_ids(py::handle ids) {
  if (py::isinstance<py::int_>(ids)) return {ids.cast<ParticleId>()};
  auto a = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>::ensure(ids);
  if (!a) throw py::type_error("ids must be an integer or a sequence of integers");
  std::vector<ParticleId> out;
  out.reserve(a.size());
  for (py::ssize_t k = 0; k < a.size(); ++k) {
    const std::int64_t v = a.data()[k];
    if (v < 0 || v > static_cast<std::int64_t>(std::numeric_limits<ParticleId>::max())) {
      throw py::index_error(fmt::format("particle id {}: must be >= 0", v));
    }
    out.push_back(static_cast<ParticleId>(v));
  }
  return out;
}

}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "micpdem engine bindings (use the micpdem package, docs/python.md)";
  m.attr("version") = std::string(kVersion);
  m.attr("git_revision") = std::string(kGitRevision);
  py::register_exception<InputError>(m, "ScenarioError", PyExc_ValueError);

  py::class_<Scenario, std::shared_ptr<Scenario>>(m, "Scenario", py::dynamic_attr())
      .def_property_readonly("file", [](const Scenario& s) { return s.file.string(); })
      .def_property_readonly("name", [](const Scenario& s) { return s.name; })
      .def_property_readonly("seed", [](const Scenario& s) { return s.seed; })
      .def_property_readonly("time_step", [](const Scenario& s) { return s.time_step; })
      .def_property_readonly("gravity", [](const Scenario& s) { return vec_list(s.gravity); })
      .def_property_readonly("max_steps", [](const Scenario& s) { return s.stop.max_steps; })
      .def_property_readonly("max_time",
                             [](const Scenario& s) { return finite_or_none(s.stop.max_time); })
      .def_property_readonly("materials",
                             [](const Scenario& s) {
                               std::vector<std::string> names;
                               for (const Material& mat : s.materials) names.push_back(mat.name);
                               return names;
                             })
      .def_property_readonly("bonds", [](const Scenario& s) { return s.bonds.enabled; })
      .def_property_readonly("bond_time", [](const Scenario& s) { return s.bonds.create_at_time; })
      .def_property_readonly("lab_tests", &lab_tests_of)
      .def("__repr__", [](const Scenario& s) {
        return fmt::format("<micpdem.Scenario '{}' from {}>", s.name, s.file.string());
      });

  m.def(
      "load_scenario_file",
      [](const std::string& path) { return std::make_shared<Scenario>(load_scenario(path)); },
      py::arg("path"));
  m.def(
      "load_scenario_text",
      [](const std::string& text, const std::string& name) {
        return std::make_shared<Scenario>(load_scenario_text(text, name));
      },
      py::arg("text"), py::arg("name"));

  py::class_<PySimulation>(m, "Simulation")
      .def(py::init([](const Scenario& s, int threads) {
             auto sim = std::make_unique<PySimulation>(s, threads);
             sim->flush_warnings();
             return sim;
           }),
           py::arg("scenario"), py::arg("threads") = 1)
      .def("step", &PySimulation::step, py::arg("n") = 1)
      .def(
          "run",
          [](py::object self, std::optional<double> until, std::optional<std::uint64_t> steps,
             py::object callback, std::uint64_t every, bool use_stop) {
            return self.cast<PySimulation&>().run(until, steps, callback, every, use_stop, self);
          },
          py::arg("until") = py::none(), py::arg("steps") = py::none(),
          py::arg("callback") = py::none(), py::arg("every") = 100, py::arg("use_stop") = false)
      .def_property_readonly("time", [](const PySimulation& s) { return s.sim().time(); })
      .def_property_readonly("step_count",
                             [](const PySimulation& s) { return s.sim().step_count(); })
      .def_property_readonly("time_step", [](const PySimulation& s) { return s.sim().time_step(); })
      .def("set_time_step", &PySimulation::set_time_step, py::arg("time_step"))
      .def_property_readonly("threads", &PySimulation::threads)
      .def_property_readonly("size",
                             [](const PySimulation& s) { return s.sim().particles().size(); })
      .def("__len__", [](const PySimulation& s) { return s.sim().particles().size(); })
      .def("state_hash", [](const PySimulation& s) { return s.sim().state_hash(); })
      .def("kinetic_energy", [](const PySimulation& s) { return s.sim().kinetic_energy(); })
      .def("elastic_energy", [](const PySimulation& s) { return s.sim().elastic_energy(); })
      .def("unbalanced_force_ratio",
           [](const PySimulation& s) { return s.sim().unbalanced_force_ratio(); })
      .def_property_readonly("summary", &summary_dict)
      .def_property_readonly("walls", [](const PySimulation& s) { return walls_list(s.sim()); })
      .def_property_readonly("bonded", &PySimulation::bonded)
      // Views, storage order (see docs/python.md); the Python object is the base of each.
      .def_property_readonly("positions",
                             [](py::object self) {
                               return vec3_view(self.cast<PySimulation&>().sim().particles().position, self);
                             })
      .def_property_readonly("velocities",
                             [](py::object self) {
                               return vec3_view(self.cast<PySimulation&>().sim().particles().velocity, self);
                             })
      .def_property_readonly(
          "angular_velocities",
          [](py::object self) {
            return vec3_view(self.cast<PySimulation&>().sim().particles().angular_velocity, self);
          })
      .def_property_readonly("forces",
                             [](py::object self) {
                               return vec3_view(self.cast<PySimulation&>().sim().particles().force, self);
                             })
      .def_property_readonly("torques",
                             [](py::object self) {
                               return vec3_view(self.cast<PySimulation&>().sim().particles().torque, self);
                             })
      .def_property_readonly("radii",
                             [](py::object self) {
                               return scalar_view(self.cast<PySimulation&>().sim().particles().radius,
                                                  self, py::dtype::of<double>());
                             })
      .def_property_readonly("masses",
                             [](py::object self) {
                               return scalar_view(self.cast<PySimulation&>().sim().particles().mass,
                                                  self, py::dtype::of<double>());
                             })
      .def_property_readonly("ids",
                             [](py::object self) {
                               return scalar_view(self.cast<PySimulation&>().sim().particles().id,
                                                  self, py::dtype::of<std::uint32_t>());
                             })
      .def_property_readonly("clump_ids",
                             [](py::object self) {
                               return scalar_view(self.cast<PySimulation&>().sim().particles().clump,
                                                  self, py::dtype::of<std::int32_t>());
                             })
      .def_property_readonly("fixed",
                             [](py::object self) {
                               return scalar_view(self.cast<PySimulation&>().sim().particles().fixed,
                                                  self, py::dtype("?"));
                             })
      .def_property_readonly(
          "material_indices",
          [](py::object self) {
            return scalar_view(self.cast<PySimulation&>().sim().particles().material, self,
                               py::dtype::of<std::uint16_t>());
          })
      .def_property_readonly(
          "order",
          [](const PySimulation& s) {
            const auto& v = s.sim().particles().index_of_id();
            return py::array_t<std::uint32_t>(static_cast<py::ssize_t>(v.size()), v.data());
          })
      .def(
          "index_of",
          [](const PySimulation& s, py::handle ids) {
            const std::vector<ParticleId> v = as_ids(ids);
            py::array_t<std::int64_t> out(static_cast<py::ssize_t>(v.size()));
            for (std::size_t k = 0; k < v.size(); ++k) out.mutable_data()[k] = s.checked_index(v[k]);
            return out;
          },
          py::arg("ids"))
      .def(
          "_address",
          [](PySimulation& s, const std::string& what) -> std::uintptr_t {
            const ParticleStore& p = s.sim().particles();
            if (what == "positions") return reinterpret_cast<std::uintptr_t>(p.position.data());
            if (what == "velocities") return reinterpret_cast<std::uintptr_t>(p.velocity.data());
            if (what == "radii") return reinterpret_cast<std::uintptr_t>(p.radius.data());
            if (what == "ids") return reinterpret_cast<std::uintptr_t>(p.id.data());
            throw py::value_error("unknown array " + what);
          },
          py::arg("what"))
      .def("contacts", [](const PySimulation& s) { return contacts_array(s.sim()); })
      .def("bonds", [](const PySimulation& s) { return bonds_array(s.sim()); })
      .def("cracks", [](const PySimulation& s) { return cracks_array(s.sim()); })
      .def(
          "set_velocity",
          [](PySimulation& s, py::handle ids, py::array_t<double, py::array::c_style |
                                                                     py::array::forcecast> v) {
            s.set_velocity(as_ids(ids), v, false);
          },
          py::arg("ids"), py::arg("velocity"))
      .def(
          "set_angular_velocity",
          [](PySimulation& s, py::handle ids, py::array_t<double, py::array::c_style |
                                                                     py::array::forcecast> v) {
            s.set_velocity(as_ids(ids), v, true);
          },
          py::arg("ids"), py::arg("angular_velocity"))
      .def(
          "fix", [](PySimulation& s, py::handle ids, bool fixed) { s.fix(as_ids(ids), fixed); },
          py::arg("ids"), py::arg("fixed") = true);
}
