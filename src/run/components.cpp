#include "run/components.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "bonds/bond_weight_check.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/state_archive.hpp"
#include "damage/damage_tracker.hpp"
#include "io/build.hpp"
#include "io/output.hpp"
#include "io/scenario.hpp"
#include "lab/compression.hpp"
#include "lab/heap.hpp"
#include "lab/triaxial.hpp"
#include "sim/simulation.hpp"
#include "sim/time_step.hpp"

namespace micpdem {

namespace {

using json = nlohmann::json;

// [bonds]: the bonds are made at create_at_time (before the step that reaches it), the time step
// follows them, and they are checked against the weight they carry (docs/bonds.md).
class BondCreationRun final : public RunComponent {
 public:
  explicit BondCreationRun(RunContext& c)
      : scenario_(c.scenario), built_(c.built), file_(c.scenario_file), log_(c.log) {}
  std::string name() const override { return "bonds"; }

  void before_step(Simulation& sim) override {
    if (bonded_ || sim.time() < built_.bond_time * (1 - 1e-12)) return;
    created_ = sim.create_bonds(built_.bond_creation, built_.bond_factory);
    bonded_ = true;
    log_.info(fmt::format("  t = {:.6g} s: {} bonds created", sim.time(), created_));
    if (built_.bond_time_step > 0) {
      sim.set_time_step(built_.bond_time_step);
      log_.info(fmt::format("  time step from now on {:.4g} s ([bonds] time_step)", sim.time_step()));
    }
    const double bond_dt = estimate_bond_critical_time_step(sim);
    if (built_.bond_time_step_auto) {
      const double step = built_.bond_time_step_safety * std::min(built_.critical.value, bond_dt);
      if (std::isfinite(step) && step > 0) sim.set_time_step(step);
      log_.info(fmt::format("  time step from now on {:.4g} s ([bonds] time_step = \"auto\": {:g} "
                            "x the bonds' critical {:.4g} s and the grains' {:.4g} s)",
                            sim.time_step(), built_.bond_time_step_safety, bond_dt,
                            built_.critical.value));
    }
    if (sim.time_step() > bond_dt) {
      const std::string message = fmt::format(
          "{}: time step {:g} s is above the critical time step {:.4g} s of the bonds (stiffer "
          "than the grain contacts); lower [simulation] time_step or set [bonds] time_step{}",
          file_.string(), sim.time_step(), bond_dt,
          scenario_.allow_time_step_above_critical ? " (allowed by allow_time_step_above_critical)"
                                                   : "");
      if (!scenario_.allow_time_step_above_critical) throw InputError(message);
      log_.warning(message);
    }
    weight_ = check_bonds_against_weight(sim.particles(), sim.bonds().id_1, sim.bonds().id_2,
                                         sim.bonds().parameters, sim.settings().gravity);
    if (weight_.weak > 0) {
      log_.warning(fmt::format(
          "{} of {} bonds ({:.1f} %) are weaker than {:g} x the weight they carry (weakest "
          "{:.3g} x): they may break under the sample's own weight; a grain scaled up by s "
          "carries s x more weight per unit of bond strength (docs/bonds.md \"Bonds and "
          "gravity\")",
          weight_.weak, weight_.bonds,
          100.0 * static_cast<double>(weight_.weak) / static_cast<double>(weight_.bonds),
          weight_.threshold, weight_.min_ratio));
    }
    double max_level = 0, min_level = 100;
    for (const BondParameters& b : sim.bonds().parameters) {
      max_level = std::max(max_level, b.level);
      min_level = std::min(min_level, b.level);
    }
    const auto& range = built_.bond_table_range;
    if (created_ && (max_level > range.second || min_level < range.first)) {
      log_.warning(fmt::format(
          "bond levels {}-{} % reach outside the table's {}-{} %: those bonds use the table's "
          "nearest row",
          min_level, max_level, range.first, range.second));
    }
  }

  void snapshot(const Simulation& sim, const std::filesystem::path& folder) const override {
    write_file_atomically(folder / "cracks.csv", cracks_csv(sim));
  }

  void finish(const Simulation& sim, const std::filesystem::path& folder, json& summary,
              std::vector<std::string>&) override {
    write_file_atomically(folder / "cracks.csv", cracks_csv(sim));
    write_file_atomically(folder / "cracks.vtu", cracks_vtu(sim));
    std::size_t by_mode[4] = {0, 0, 0, 0};
    std::size_t wall_broken = 0;
    for (const CrackRecord& c : sim.cracks()) {
      ++by_mode[static_cast<int>(c.mode)];
      wall_broken += c.wall >= 0;
    }
    json& b = summary["bonds"];
    b = {{"created", sim.bonds().size() + sim.wall_bonds().size()},
         {"created_on_walls", sim.wall_bonds().size()},
         {"broken_on_walls", wall_broken},
         {"intact", sim.intact_bond_count()},
         {"broken", sim.cracks().size()},
         {"broken_in_tension", by_mode[1]},
         {"broken_in_shear", by_mode[2]},
         {"broken_by_moment", by_mode[3]},
         {"sliding_after_break", static_cast<std::size_t>(std::count(
                                     sim.bonds().sliding.begin(), sim.bonds().sliding.end(), 1))},
         // null: the table's twist_resistance_coeff column, or elastic
         {"twist_friction_coefficient", scenario_.bonds.twist_friction_given
                                            ? json(scenario_.bonds.twist_friction_coefficient)
                                            : json(nullptr)},
         {"cementation", scenario_.cementation.source}};
    if (weight_.bonds > 0) {
      b["weight_check"] = {{"threshold", weight_.threshold},
                           {"bonds_checked", weight_.bonds},
                           {"weaker_than_threshold", weight_.weak},
                           {"min_strength_to_carried_weight", weight_.min_ratio},
                           {"median_strength_to_carried_weight", weight_.median_ratio},
                           {"min_strength_to_grain_weight", weight_.surface_min_ratio}};
    }
  }

  void checkpoint(StateArchive& a) override {
    a(bonded_, created_);
    a(weight_.threshold, weight_.bonds, weight_.weak, weight_.min_ratio, weight_.median_ratio,
      weight_.surface_min_ratio);
  }

 private:
  const Scenario& scenario_;
  const BuiltScenario& built_;
  std::filesystem::path file_;
  RunLog& log_;
  bool bonded_ = false;
  std::size_t created_ = 0;
  BondWeightCheck weight_;
};

// [heap] or [slump]: outputs <name>_profile.csv, <name>_convergence.csv, summary "<name>".
class HeapRun final : public RunComponent {
 public:
  HeapRun(const HeapConfig& config, Simulation& sim, std::string name)
      : heap_(config, sim), name_(std::move(name)), mould_(config.mould),
        lifted_(config.lift_speed > 0) {}
  std::string name() const override { return name_; }
  void log_setup(RunLog& log) const override {
    log.info(fmt::format("  {} test: settle in '{}', then {} it; profile bins {:.3g} mm", name_,
                         mould_, lifted_ ? "lift" : "remove", heap_.bin_width() * 1e3));
  }
  std::optional<std::string> after_step(Simulation& sim) override {
    if (!heap_.update(sim)) return std::nullopt;
    return name_ + " test: " + heap_.end_reason();
  }
  std::optional<ComponentProgress> progress() const override {
    static const char* const kPhases[][2] = {
        {"settle", "settling in the mould"}, {"lift", "lifting the mould"},
        {"rest", "coming to rest"}, {"done", "done"}};
    const std::string phase = heap_.phase();
    for (const auto& p : kPhases) {
      if (phase == p[0]) return ComponentProgress{p[1]};
    }
    return ComponentProgress{phase};
  }
  void finish(const Simulation&, const std::filesystem::path& folder, json& summary,
              std::vector<std::string>&) override {
    if (!heap_.measurements().empty()) {
      write_file_atomically(folder / (name_ + "_profile.csv"),
                            heap_profile_csv(heap_.profile(), heap_.measurements().back().fit));
    }
    write_file_atomically(folder / (name_ + "_convergence.csv"), heap_.convergence_csv());
    json h = {{"converged", heap_.converged()},
              {"end", heap_.end_reason()},
              {"mould_removed_at", heap_.lift_time()},
              {"bin_width", heap_.bin_width()},
              {"measurements", heap_.measurements().size()}};
    if (!heap_.measurements().empty()) {
      const HeapMeasurement& m = heap_.measurements().back();
      h["theta_deg"] = m.fit.theta * 180.0 / M_PI;
      h["eta"] = m.fit.eta;
      h["mu"] = m.fit.mu;
      h["base_half_width"] = m.fit.base_half_width;
      h["height"] = m.fit.height;
      h["fit_rmse"] = m.fit.rmse;
      h["repose_angle_deg"] = m.fit.repose_angle * 180.0 / M_PI;
      h["at_unbalanced_force"] = m.threshold;
      h["at_time"] = m.time;
    }
    summary[name_] = h;
  }
  void checkpoint(StateArchive& a) override { a(heap_); }

 private:
  HeapTest heap_;
  std::string name_, mould_;
  bool lifted_;
};

// [compression]: unconfined compression between platens (docs/ucs.md).
class CompressionRun final : public LoadingTest {
 public:
  CompressionRun(const CompressionConfig& config, Simulation& sim, RunLog& log)
      : test_(config, sim), max_strain_(config.max_axial_strain), log_(log) {}
  std::string name() const override { return "compression"; }
  std::optional<std::string> after_step(Simulation& sim) override {
    const bool done = test_.update(sim);
    for (const std::string& w : test_.take_warnings()) log_.warning(w);
    if (!done) return std::nullopt;
    return "compression test: " + test_.end_reason();
  }
  std::string load_name() const override {
    return "UCS axial stress (top platen force / initial area) [Pa]";
  }
  std::optional<LoadPoint> latest_load() const override {
    if (test_.records().empty()) return std::nullopt;
    const CompressionRecord& r = test_.records().back();
    return LoadPoint{test_.records().size(), r.axial_stress, r.axial_strain};
  }
  std::optional<ComponentProgress> progress() const override {
    if (!test_.started() || test_.records().empty()) return ComponentProgress{"waiting"};
    return ComponentProgress{"compressing",
                             std::clamp(test_.records().back().axial_strain / max_strain_, 0.0, 1.0)};
  }
  void finish(const Simulation&, const std::filesystem::path& folder, json& summary,
              std::vector<std::string>&) override {
    write_file_atomically(folder / "compression.csv", test_.csv());
    const CompressionSummary c = test_.summary();
    summary["compression"] = {
        {"peak_stress", c.peak_stress},
        {"strain_at_peak", c.strain_at_peak},
        {"peak_found", c.peak_found},
        {"initial_stiffness", c.initial_stiffness},
        {"initial_stiffness_range", "0-30 % of the peak, rising branch"},
        {"e50", c.e50},
        {"max_inertial_number", c.max_inertial_number},
        {"love_weber_max_relative_difference_20_90_percent_of_peak", c.love_weber_max_difference},
        {"broken_bond_fraction", c.broken_fraction},
        {"initial_height", c.initial_height},
        {"area", c.area},
        {"stress_definition", "top platen force / initial area"},
        {"peak_detection", c.peak_quasi_static ? "quasi_static" : "max"},
        {"quasi_static_rows", c.quasi_static_rows},
        {"rows", c.rows},
        {"inertial_number_at_peak", c.inertial_number_at_peak},
        {"max_stress", c.max_stress},
        {"strain_at_max_stress", c.strain_at_max_stress},
        {"end", test_.end_reason()}};
  }
  void checkpoint(StateArchive& a) override { a(test_); }

 private:
  CompressionTest test_;
  double max_strain_;
  RunLog& log_;
};

// [triaxial]: membrane, consolidation, shearing (docs/triaxial.md).
class TriaxialRun final : public LoadingTest {
 public:
  TriaxialRun(const TriaxialConfig& config, Simulation& sim, RunLog& log)
      : test_(config, sim), confining_pressure_(config.confining_pressure),
        max_strain_(config.max_axial_strain), log_(log) {}
  std::string name() const override { return "triaxial"; }
  std::optional<std::string> after_step(Simulation& sim) override {
    const bool done = test_.update(sim);
    for (const std::string& w : test_.take_warnings()) log_.warning(w);
    if (!done) return std::nullopt;
    return "triaxial test: " + test_.end_reason();
  }
  std::string load_name() const override { return "triaxial deviator stress q [Pa]"; }
  std::optional<LoadPoint> latest_load() const override {
    if (test_.records().empty()) return std::nullopt;
    const TriaxialRecord& r = test_.records().back();
    return LoadPoint{test_.records().size(), r.deviator, r.axial_strain};
  }
  std::optional<ComponentProgress> progress() const override {
    const std::string phase = test_.phase();
    if (phase != "shearing" || test_.records().empty()) return ComponentProgress{phase};
    return ComponentProgress{phase,
                             std::clamp(test_.records().back().axial_strain / max_strain_, 0.0, 1.0)};
  }
  void finish(const Simulation&, const std::filesystem::path& folder, json& summary,
              std::vector<std::string>&) override {
    write_file_atomically(folder / "triaxial.csv", test_.csv());
    write_file_atomically(folder / "triaxial_consolidation.csv", test_.consolidation_csv());
    write_file_atomically(folder / "triaxial_radius_profile.csv", test_.radius_profile_csv());
    const TriaxialSummary t = test_.summary();
    summary["triaxial"] = {
        {"confining_pressure", confining_pressure_},
        {"consolidated", t.consolidated},
        {"consolidation_time", t.consolidation_time},
        {"porosity_after_consolidation", t.porosity_after_consolidation},
        {"peak_deviator", t.peak_deviator},
        {"axial_strain_at_peak", t.axial_strain_at_peak},
        {"peak_found", t.peak_found},
        {"deviator_at_end", t.deviator_at_end},
        {"axial_strain_at_end", t.axial_strain_at_end},
        {"volumetric_strain_at_end", t.volumetric_strain_at_end},
        {"initial_stiffness", t.initial_stiffness},
        {"initial_stiffness_range", "0-30 % of the peak deviator, rising branch"},
        {"e50", t.e50},
        {"max_lateral_stress_relative_deviation", t.max_lateral_deviation},
        {"max_love_weber_lateral_relative_deviation", t.max_love_weber_lateral_deviation},
        {"max_inertial_number", t.max_inertial_number},
        {"broken_bond_fraction", t.broken_fraction},
        {"initial_height", t.initial_height},
        {"initial_diameter", t.initial_diameter},
        {"mid_height_radius_change", t.mid_height_radius_change},
        {"end_radius_change", t.end_radius_change},
        {"bulging", t.mid_height_radius_change > t.end_radius_change},
        {"membrane_coverage", t.membrane_coverage},
        {"stress_definition",
         "axial: top platen force / (membrane volume / height); lateral: membrane radial force / "
         "(2 pi R H), R = sqrt(V / (pi H))"},
        {"end", test_.end_reason()}};
  }
  void checkpoint(StateArchive& a) override { a(test_); }

 private:
  TriaxialTest test_;
  double confining_pressure_, max_strain_;
  RunLog& log_;
};

// [damage]: follows the loading tests' load (docs/damage.md); maps written at the end.
class DamageRun final : public RunComponent {
 public:
  DamageRun(const DamageConfig& config, std::vector<LoadingTest*> loading)
      : tracker_(config), loading_(std::move(loading)) {}
  std::string name() const override { return "damage"; }
  void attach_outputs(VtkWriter& vtk) override {
    vtk.add_point_arrays([this](const Simulation& s) { return tracker_.point_arrays(s); });
    vtk.add_collection("damage_pairs", [this](const Simulation& s) { return tracker_.pairs_vtu(s); });
  }
  std::optional<std::string> after_step(Simulation& sim) override {
    for (const LoadingTest* test : loading_) {
      const std::optional<LoadPoint> p = test->latest_load();
      if (!p) continue;
      if (!tracker_.has_reference()) tracker_.set_load_name(test->load_name());
      tracker_.observe(sim, p->rows, p->load, p->strain);
    }
    return std::nullopt;
  }
  void finish(const Simulation& sim, const std::filesystem::path& folder, json& summary,
              std::vector<std::string>& warnings) override {
    summary["damage"] = tracker_.finish(sim, folder, warnings);
  }
  void checkpoint(StateArchive& a) override { a(tracker_); }

 private:
  DamageTracker tracker_;
  std::vector<LoadingTest*> loading_;
};

}  // namespace

const std::vector<ComponentEntry>& component_registry() {
  static const std::vector<ComponentEntry> registry = {
      {"bonds", [](const RunContext& c) { return c.built.bonds; },
       [](RunContext& c, const std::vector<LoadingTest*>&) -> std::unique_ptr<RunComponent> {
         return std::make_unique<BondCreationRun>(c);
       },
       {}},
      {"heap", [](const RunContext& c) { return c.scenario.heap.enabled; },
       [](RunContext& c, const std::vector<LoadingTest*>&) -> std::unique_ptr<RunComponent> {
         return std::make_unique<HeapRun>(c.scenario.heap, c.sim, "heap");
       },
       {"slump"}},
      {"slump", [](const RunContext& c) { return c.scenario.slump.enabled; },
       [](RunContext& c, const std::vector<LoadingTest*>&) -> std::unique_ptr<RunComponent> {
         return std::make_unique<HeapRun>(c.scenario.slump, c.sim, "slump");
       },
       {"heap"}},
      {"compression", [](const RunContext& c) { return c.scenario.compression.enabled; },
       [](RunContext& c, const std::vector<LoadingTest*>&) -> std::unique_ptr<RunComponent> {
         return std::make_unique<CompressionRun>(c.scenario.compression, c.sim, c.log);
       },
       {}},
      {"triaxial", [](const RunContext& c) { return c.scenario.triaxial.enabled; },
       [](RunContext& c, const std::vector<LoadingTest*>&) -> std::unique_ptr<RunComponent> {
         return std::make_unique<TriaxialRun>(c.scenario.triaxial, c.sim, c.log);
       },
       {}},
      {"damage", [](const RunContext& c) { return c.scenario.damage.enabled; },
       [](RunContext& c, const std::vector<LoadingTest*>& loading) -> std::unique_ptr<RunComponent> {
         return std::make_unique<DamageRun>(c.scenario.damage, loading);
       },
       {}},
  };
  return registry;
}

std::vector<std::unique_ptr<RunComponent>> make_run_components(RunContext& context) {
  std::vector<std::unique_ptr<RunComponent>> components;
  std::vector<LoadingTest*> loading;
  std::vector<const ComponentEntry*> enabled;
  for (const ComponentEntry& entry : component_registry()) {
    if (entry.enabled(context)) enabled.push_back(&entry);
  }
  for (const ComponentEntry* a : enabled) {
    for (const ComponentEntry* b : enabled) {
      if (std::find_if(a->excludes.begin(), a->excludes.end(), [&](const char* t) {
            return std::string(t) == b->table;
          }) != a->excludes.end()) {
        throw InputError(fmt::format("[{}] and [{}] cannot both run: keep one", a->table, b->table));
      }
    }
  }
  for (const ComponentEntry* entry : enabled) {
    components.push_back(entry->make(context, loading));
    if (auto* test = dynamic_cast<LoadingTest*>(components.back().get())) loading.push_back(test);
  }
  return components;
}

}  // namespace micpdem
