#include "app/run_command.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <memory>
#include <optional>
#include <set>
#include <sstream>
#include <thread>
#include <nlohmann/json.hpp>
#include <toml++/toml.h>

#include "app/console_log.hpp"
#include "app/plot_command.hpp"
#include "app/progress.hpp"
#include "contact/contact_models.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/state_archive.hpp"
#include "core/state_hash.hpp"
#include "io/build.hpp"
#include "io/checkpoint.hpp"
#include "io/output.hpp"
#include "io/overrides.hpp"
#include "io/result_folder.hpp"
#include "sim/health.hpp"
#include "sim/thread_governor.hpp"
#include "run/components.hpp"
#include "micpdem/version.hpp"

namespace micpdem {

namespace {

// SIGINT / SIGTERM during a run: the loop stops at the end of the current step and writes its
// results with status "interrupted" (docs/reliability.md).
volatile std::sig_atomic_t g_stop_signal = 0;
extern "C" void request_stop(int signal_number) { g_stop_signal = signal_number; }

// Installs request_stop for SIGINT and SIGTERM while it lives, then restores what was there.
class StopSignals {
 public:
  StopSignals() {
    g_stop_signal = 0;
    struct sigaction action {};
    action.sa_handler = request_stop;
    sigemptyset(&action.sa_mask);
    sigaction(SIGINT, &action, &previous_int_);
    sigaction(SIGTERM, &action, &previous_term_);
  }
  ~StopSignals() {
    sigaction(SIGINT, &previous_int_, nullptr);
    sigaction(SIGTERM, &previous_term_, nullptr);
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

 private:
  struct sigaction previous_int_ {};
  struct sigaction previous_term_ {};
};

using json = nlohmann::json;

// The progress line shows the last component that knows where it stands (a lab test).
std::optional<ComponentProgress> component_progress(
    const std::vector<std::unique_ptr<RunComponent>>& components) {
  std::optional<ComponentProgress> shown;
  for (const auto& c : components) {
    if (std::optional<ComponentProgress> p = c->progress()) shown = std::move(p);
  }
  return shown;
}

json vec(const Vec3& v) {
  return json::array({v.x(), v.y(), v.z()});
}
json finite_or_null(double v) {
  return std::isfinite(v) ? json(v) : json(nullptr);
}

const char* shape_name(WallShape s) {
  switch (s) {
    case WallShape::kPlane:
      return "plane";
    case WallShape::kPlate:
      return "plate";
    case WallShape::kCylinder:
      return "cylinder";
  }
  return "?";
}

json resolved_parameters(const Scenario& s, const BuiltScenario& b) {
  const Simulation& sim = *b.simulation;
  json p;
  // time_step is the step in force at the end; with [bonds] time_step the step before the bonds
  // were made is initial_time_step.
  p["simulation"] = {{"time_step", sim.time_step()},
                     {"initial_time_step", b.time_step},
                     {"bonds_time_step",
                      s.bonds.time_step > 0 ? json(s.bonds.time_step) : json(nullptr)},
                     {"time_step_source", b.time_step_from_user ? "user" : "safety x critical"},
                     {"time_step_safety", s.time_step_safety},
                     {"critical_time_step", b.critical.value},
                     {"critical_time_step_normal", finite_or_null(b.critical.normal)},
                     {"critical_time_step_tangential", finite_or_null(b.critical.tangential)},
                     {"allow_time_step_above_critical", s.allow_time_step_above_critical},
                     {"gravity", vec(sim.settings().gravity)},
                     {"local_damping", sim.settings().local_damping},
                     {"verlet_skin", sim.settings().skin},
                     {"sort_interval", sim.settings().sort_interval}};
  json materials = json::array();
  for (const Material& m : sim.materials().materials()) {
    materials.push_back(
        {{"name", m.name},
         {"density", m.density},
         {"contact_modulus", m.contact_modulus},
         {"stiffness_ratio", m.stiffness_ratio},
         {"friction_angle_deg", m.friction_angle * 180.0 / M_PI},
         {"rolling_stiffness_coefficient", m.rolling_stiffness_coefficient},
         {"rolling_friction_coefficient", finite_or_null(m.rolling_friction_coefficient)},
         {"twist_stiffness_coefficient", m.twist_stiffness_coefficient},
         {"twist_friction_coefficient", finite_or_null(m.twist_friction_coefficient)},
         {"normal_restitution", m.normal_restitution}});
    if (m.contact_model == Material::ContactModel::kHertzMindlin) {
      // Only then, so that the parameters of linear-law runs read as before.
      materials.back()["contact_model"] = contact_model_row(m.contact_model).name;
      materials.back()["poisson_ratio"] = m.poisson_ratio;
      materials.back().erase("stiffness_ratio");
    }
  }
  p["materials"] = materials;
  json walls = json::array();
  for (const Wall& w : sim.walls()) {
    json j = {{"name", w.name},
              {"type", shape_name(w.shape)},
              {"material", sim.materials()[w.material].name},
              {"velocity", vec(w.velocity)},
              {"removal_time", finite_or_null(w.removal_time)}};
    walls.push_back(j);
  }
  p["walls"] = walls;
  p["stop"] = {
      {"max_steps", s.stop.max_steps},
      {"max_time", finite_or_null(s.stop.max_time)},
      {"kinetic_energy_below",
       s.stop.kinetic_energy_below > 0 ? json(s.stop.kinetic_energy_below) : json(nullptr)},
      {"unbalanced_force_below",
       s.stop.unbalanced_force_below > 0 ? json(s.stop.unbalanced_force_below) : json(nullptr)},
      {"check_interval", s.stop.check_interval},
      {"min_steps", s.stop.min_steps}};
  p["output"] = {{"history_interval", s.output.history_interval},
                 {"snapshot_interval", s.output.snapshot_interval},
                 {"particles_vtk", s.output.particles_vtk},
                 {"contacts_vtk", s.output.contacts_vtk}};
  return p;
}

// The cementation level the run stands for, so that plots and reports can pick the matching rows
// of an experiment table: homogeneous -> its level, no bonds -> 0 (loose sand); binary and graded
// samples have no single level (null), only the mass-weighted mean of their groups.
json cementation_json(const Scenario& s) {
  const CementationConfig& c = s.cementation;
  if (!s.bonds.enabled) return {{"model", "none"}, {"level", 0.0}, {"mean_level", 0.0}};
  if (c.source.empty()) return {{"model", "explicit bond parameters"}, {"level", nullptr}};
  double mean = 0;
  for (const CementationGroup& g : c.groups) mean += g.fraction * g.level;
  if (c.model == CementationConfig::Model::kHomogeneous) mean = c.level;
  const char* model = c.model == CementationConfig::Model::kHomogeneous ? "homogeneous"
                      : c.model == CementationConfig::Model::kBinary    ? "binary"
                                                                        : "graded";
  return {{"model", model},
          {"level", c.model == CementationConfig::Model::kHomogeneous ? json(c.level) : json()},
          {"mean_level", mean},
          {"source", c.source}};
}

// A fingerprint of the scenario as run (the file with its --set overrides) without its seed (and
// [sweep]): runs with equal fingerprints differ only by seed, so a report can draw them as one
// ensemble. FNV-1a over toml++'s re-serialisation, so comments and number spelling do not count.
std::string scenario_without_seed_hash(const std::filesystem::path& file,
                                       const std::vector<std::string>& set) {
  try {
    toml::table t = scenario_table_with_overrides(file, parse_key_overrides(set));
    if (toml::table* sim = t["simulation"].as_table()) sim->erase("seed");
    t.erase("sweep");
    std::ostringstream text;
    text << t;
    std::uint64_t h = 1469598103934665603ull;
    for (unsigned char ch : text.str()) h = (h ^ ch) * 1099511628211ull;
    return fmt::format("{:016x}", h);
  } catch (const std::exception&) {
    return "";
  }
}

// The scenario file, its --set overrides and the files it names that shape the run (particle
// files, bond table): a checkpoint belongs to these contents.
std::uint64_t scenario_inputs_hash(const Scenario& s, const std::filesystem::path& file,
                                   const std::vector<std::string>& set) {
  StateHash h;
  for (const std::string& o : set) {
    h.add_bytes(o.data(), o.size());
    h.add_bytes("\n", 1);
  }
  auto add = [&](const std::filesystem::path& f) {
    const std::uint64_t v = file_content_hash(f);
    h.add_bytes(&v, sizeof v);
  };
  add(file);
  for (const ParticleSourceConfig& src : s.particles) {
    if (src.kind == ParticleSourceConfig::Kind::kFile) add(src.file);
  }
  if (s.bonds.enabled && !s.bonds.explicit_parameters) add(s.bonds.table);
  return h.value();
}

json sample_json(const SampleReport& sample) {
  return {{"container", sample.container.describe()},
          {"container_volume", sample.container.volume()},
          {"geometry_scale_factor", sample.geometry_scale_factor},
          {"grains", sample.grains},
          {"spheres", sample.spheres},
          {"template_clumps", sample.template_clumps},
          {"distribution", sample.distribution},
          {"scaling", sample.scaling},
          {"grain_scale_factor", sample.grain_scale_factor},
          {"d50", sample.d50},
          {"sample_to_grain_size_ratio", sample.sample_to_grain_ratio},
          {"max_grading_deviation_percent_passing", 100.0 * sample.max_grading_deviation},
          {"target_porosity", sample.target_porosity},
          {"porosity", sample.packing.porosity},
          {"nominal_porosity", sample.packing.nominal_porosity},
          {"max_overlap_over_radius", sample.packing.max_overlap},
          {"coordination_number", sample.packing.coordination_number},
          {"clump_size", sample.clump_size},
          {"clumps", sample.clumps},
          {"grains_in_clumps", sample.grains_in_clumps},
          {"clump_fraction_requested", sample.clump_fraction_requested},
          {"clump_fraction_achieved", sample.clump_fraction_achieved},
          {"generation_steps", sample.packing.steps},
          {"generation_seconds", sample.packing.seconds},
          {"saved_as", sample.save_name}};
}

// One `micpdem run`: load -> build -> open the folder -> (resume) -> step loop -> write. Each
// phase returns the process exit code when it ends the run (2 bad input, 1 failed), nullopt to go
// on. The loop's state that a checkpoint carries is listed once, in state_fields().
class RunSession {
 public:
  explicit RunSession(const RunOptions& options) : options_(options) {}
  int run() {
    for (auto phase : {&RunSession::prepare, &RunSession::make_components,
                       &RunSession::open_result_folder, &RunSession::restore_checkpoint}) {
      if (std::optional<int> code = (this->*phase)()) return *code;
    }
    step_loop();
    if (std::optional<int> code = write_results()) return *code;
    return report_end();
  }

 private:
  using Clock = std::chrono::steady_clock;

  std::optional<int> prepare();
  void print_setup() const;
  std::optional<int> make_components();
  std::optional<int> open_result_folder();
  std::optional<int> restore_checkpoint();
  void step_loop();
  void step_once();
  void check_stop_conditions(std::uint64_t step);
  void check_health_now(bool energy_only = false);
  bool checkpoint_due(std::uint64_t step) const;
  void write_checkpoint_now();
  void state_fields(StateArchive& a);
  json summary_json() const;
  std::optional<int> write_results();
  int report_end() const;
  template <typename Work>
  void timed(Work&& work) {
    const auto t0 = Clock::now();
    work();
    output_seconds_ += std::chrono::duration<double>(Clock::now() - t0).count();
  }
  double loop_seconds_so_far() const {
    return std::chrono::duration<double>(Clock::now() - loop_start_).count();
  }

  const RunOptions& options_;
  Scenario scenario_;
  BuiltScenario built_;
  Simulation* sim_ = nullptr;
  CheckpointHeader checkpoint_header_;  // this run's: what a checkpoint it writes says
  CheckpointHeader resumed_header_;     // --resume: what the checkpoint read says
  std::string resume_payload_;
  ConsoleRunLog log_;  // the components' lines (before them: they keep a reference)
  std::vector<std::unique_ptr<RunComponent>> components_;
  std::optional<RunFileList> run_files_;
  std::optional<HistoryWriter> history_;
  std::optional<VtkWriter> vtk_;
  std::optional<Progress> progress_;
  std::optional<ThreadGovernor> governor_;  // with > 1 thread: one while that is faster
  int governed_threads_ = 1;
  std::vector<std::string> health_warned_;  // checks that have warned once already
  EnergyMonitor energy_monitor_;
  std::string stop_reason_, error_;
  std::string health_failure_;  // the health check that stopped the run, if one did
  bool interrupted_ = false;
  std::uint64_t first_step_ = 0, steps_ = 0;
  Clock::time_point loop_start_, last_checkpoint_clock_;
  double output_seconds_ = 0, loop_seconds_ = 0, stepping_seconds_ = 0;
  // Checkpoints (io/checkpoint.hpp): the state at the end of a loop iteration, so that a resumed
  // run enters the loop exactly where this one would have gone on. Totals of the runs before a
  // resume:
  std::uint64_t resumes_ = 0;
  double seconds_before_ = 0, output_seconds_before_ = 0;
  std::uint64_t one_thread_steps_before_ = 0;
  std::set<std::string> files_at_checkpoint_;
  std::optional<std::uint64_t> checkpoint_step_;  // step of the checkpoint.bin in the folder
};

std::optional<int> RunSession::prepare() {
  try {
    scenario_ =
        load_scenario_with_overrides(options_.scenario, parse_key_overrides(options_.set));
    if (options_.resume && options_.overwrite) {
      throw InputError(
          "--resume and --overwrite exclude each other: --resume continues the run in --out, "
          "--overwrite deletes it");
    }
    if (!options_.resume) check_result_folder(options_.out, options_.overwrite);
    if (options_.max_steps) scenario_.stop.max_steps = *options_.max_steps;
    const int hardware = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    if (options_.threads < 1 || (options_.threads > hardware && !options_.oversubscribe)) {
      fmt::print(stderr,
                 "error: --threads {}: must be an integer from 1 to {} (this machine's hardware "
                 "threads; --oversubscribe allows more)\n",
                 options_.threads, hardware);
      return 2;
    }
    checkpoint_header_.version = kVersion;
    checkpoint_header_.git_revision = kGitRevision;
    checkpoint_header_.scenario_hash =
        scenario_inputs_hash(scenario_, options_.scenario, options_.set);
    if (options_.resume) {
      resume_payload_ = read_checkpoint(options_.out, checkpoint_header_, resumed_header_);
    }
    // Before the build: a [sample] packing is generated there, with these threads.
    omp_set_num_threads(options_.threads);
    std::optional<PackedSample> stored_packing;
    if (options_.resume && !resumed_header_.packed_sample.empty()) {
      stored_packing.emplace();
      try {
        StateArchive archive = StateArchive::reader(resumed_header_.packed_sample);
        archive(*stored_packing);
      } catch (const CheckpointError&) {
        throw InputError(fmt::format("--resume: {}: the checkpoint is damaged (its packing)",
                                     (options_.out / kCheckpointName).string()));
      }
    }
    built_ = build_simulation(scenario_, stored_packing ? &*stored_packing : nullptr);
    if (built_.sample.generated) {
      StateArchive archive = StateArchive::writer();
      archive.save(built_.sample.packing);
      checkpoint_header_.packed_sample = archive.bytes();
    }
    checkpoint_header_.initial_hash = initial_state_hash(*built_.simulation);
    if (options_.resume && resumed_header_.initial_hash != checkpoint_header_.initial_hash) {
      throw InputError(fmt::format(
          "--resume: {}: the scenario builds other grains than the run that wrote the checkpoint",
          (options_.out / kCheckpointName).string()));
    }
  } catch (const InputError& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 2;
  }
  sim_ = built_.simulation.get();
  for (const std::string& w : built_.warnings) fmt::print(stderr, "warning: {}\n", w);
  print_setup();
  return std::nullopt;
}

void RunSession::print_setup() const {
  const Simulation& sim = *sim_;
  fmt::print("micpdem {} ({}): scenario '{}'\n", kVersion, kGitRevision, scenario_.name);
  fmt::print("  {} particles, {} walls, {} materials, {} thread(s)\n", sim.particles().size(),
             sim.walls().size(), sim.materials().size(), options_.threads);
  fmt::print("  critical time step {:.4g} s (normal {:.4g} s, tangential {:.4g} s)\n",
             built_.critical.value, built_.critical.normal, built_.critical.tangential);
  fmt::print("  time step {:.4g} s ({}; {:.3f} x critical)\n", sim.time_step(),
             built_.time_step_from_user ? "from the scenario" : "safety x critical",
             sim.time_step() / built_.critical.value);
  if (sim.time_step() > built_.critical.value) {
    fmt::print(stderr,
               "warning: time step {:.4g} s is above the critical {:.4g} s (allowed by "
               "allow_time_step_above_critical)\n",
               sim.time_step(), built_.critical.value);
  }
}

// The run's components (run/components.hpp: bond creation, lab tests, damage) resolve their
// walls before anything is written.
std::optional<int> RunSession::make_components() {
  RunContext context{scenario_, built_, *sim_, options_.scenario, log_};
  try {
    components_ = make_run_components(context);
  } catch (const InputError& e) {
    fmt::print(stderr, "error: {}: {}\n", options_.scenario.string(), e.what());
    return 2;
  }
  return std::nullopt;
}

std::optional<int> RunSession::open_result_folder() {
  if (options_.overwrite) remove_previous_results(options_.out);
  std::error_code ec;
  if (!options_.resume) std::filesystem::create_directories(options_.out, ec);
  if (ec) {
    fmt::print(stderr, "error: --out {}: cannot create the folder: {}\n", options_.out.string(),
               ec.message());
    return 2;
  }
  // From here on the folder holds this run's results: run_files.txt lists them (--overwrite).
  // A resumed run restores the list of the user's files from the checkpoint and writes it then.
  run_files_.emplace(options_.out);
  if (!options_.resume) {
    try {
      run_files_->write();
    } catch (const std::exception& e) {
      fmt::print(stderr, "error: --out {}: {}\n", options_.out.string(), e.what());
      return 1;
    }
  }
  const SampleReport& sample = built_.sample;
  if (sample.generated && !options_.resume) {
    fmt::print(
        "  sample: {} grains in a {} ({}, grain scale x{:.4g}, container / d50 = {:.3g}); porosity "
        "{:.4f} (target {:.4f}), coordination {:.3g}, grading within {:.2g} % passing; {} template "
        "clumps; {} random clumps ({:.4f} of the {} spheres, asked {:.4f}); generated in {:.1f} s "
        "({} steps)\n",
        sample.grains, sample.container.describe(), sample.scaling, sample.grain_scale_factor,
        sample.sample_to_grain_ratio, sample.packing.porosity, sample.target_porosity,
        sample.packing.coordination_number, 100.0 * sample.max_grading_deviation,
        sample.template_clumps, sample.clumps, sample.clump_fraction_achieved, sample.spheres,
        sample.clump_fraction_requested, sample.packing.seconds, sample.packing.steps);
    try {
      write_file_atomically(options_.out / "grading.csv", sample.grading_csv);
      if (!sample.packing_text.empty()) {
        write_file_atomically(options_.out / sample.save_name, sample.packing_text);
      }
    } catch (const std::exception& e) {
      fmt::print(stderr, "error: writing the sample to {}: {}\n", options_.out.string(), e.what());
      return 1;
    }
  }
  for (const auto& c : components_) c->log_setup(log_);
  const OutputConfig& out = scenario_.output;
  history_.emplace(*sim_, options_.out / "history.csv", built_.tracked_particles);
  vtk_.emplace(options_.out, out.particles_vtk, out.contacts_vtk);
  progress_.emplace(!options_.quiet, scenario_.stop.max_steps, scenario_.stop.max_time);
  for (const auto& c : components_) c->attach_outputs(*vtk_);
  if (options_.threads > 1 && !options_.fixed_threads) governor_.emplace(options_.threads);
  governed_threads_ = options_.threads;
  first_step_ = sim_->step_count();
  loop_start_ = Clock::now();
  last_checkpoint_clock_ = loop_start_;
  return std::nullopt;
}

void RunSession::state_fields(StateArchive& a) {
  a(*sim_);
  std::vector<std::string> names;
  for (const auto& c : components_) names.push_back(c->name());
  const std::vector<std::string> expected = names;
  a(names);
  if (names != expected) throw CheckpointError("the checkpoint was written for other lab tests");
  for (const auto& c : components_) c->checkpoint(a);
  a(*history_, *vtk_, *run_files_, energy_monitor_, health_warned_);
  a(resumes_, seconds_before_, output_seconds_before_, one_thread_steps_before_,
    files_at_checkpoint_);
}

std::optional<int> RunSession::restore_checkpoint() {
  if (!options_.resume) return std::nullopt;
  const std::string where = (options_.out / kCheckpointName).string();
  try {
    StateArchive archive = StateArchive::reader(resume_payload_);
    state_fields(archive);
    if (!archive.at_end()) throw CheckpointError("the checkpoint is inconsistent (bytes left)");
    history_->truncate_to_written();
    remove_files_written_after(options_.out, files_at_checkpoint_);
    ++resumes_;
    run_files_->write();
  } catch (const CheckpointError& e) {
    fmt::print(stderr, "error: --resume: {}: {}\n", where, e.what());
    return 2;
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: --resume: {}: {}\n", where, e.what());
    return 1;
  }
  resume_payload_.clear();
  resume_payload_.shrink_to_fit();
  checkpoint_step_ = sim_->step_count();  // the checkpoint in the folder until the next one
  fmt::print("  resumed from {} at step {}, t = {:.6g} s{}\n", kCheckpointName, sim_->step_count(),
             sim_->time(),
             built_.sample.generated ? " (the [sample] packing from the checkpoint, not packed again)"
                                     : "");
  return std::nullopt;
}

void RunSession::write_checkpoint_now() {
  history_->flush();
  run_files_->write();
  files_at_checkpoint_ = folder_files(options_.out);
  files_at_checkpoint_.insert(kCheckpointName);
  // The totals so far, as the resumed run will count on from them.
  const double saved_seconds = seconds_before_, saved_output = output_seconds_before_;
  const std::uint64_t saved_one_thread = one_thread_steps_before_;
  seconds_before_ += loop_seconds_so_far();
  output_seconds_before_ += output_seconds_;
  one_thread_steps_before_ += governor_ ? governor_->steps_on_one_thread() : 0;
  StateArchive archive = StateArchive::writer();
  state_fields(archive);
  seconds_before_ = saved_seconds;
  output_seconds_before_ = saved_output;
  one_thread_steps_before_ = saved_one_thread;
  CheckpointHeader header = checkpoint_header_;
  header.step = sim_->step_count();
  header.time = sim_->time();
  write_checkpoint(options_.out, header, archive.bytes());
  run_files_->write();
  checkpoint_step_ = sim_->step_count();
  last_checkpoint_clock_ = Clock::now();
}

bool RunSession::checkpoint_due(std::uint64_t step) const {
  const OutputConfig& out = scenario_.output;
  if (out.checkpoint_interval > 0 && step % out.checkpoint_interval == 0) return true;
  return out.checkpoint_wall_minutes > 0 &&
         Clock::now() - last_checkpoint_clock_ >=
             std::chrono::duration<double>(60.0 * out.checkpoint_wall_minutes);
}

void RunSession::check_health_now(bool energy_only) {
  // A check that only warns is skipped from then on; the others are still made this time.
  for (;;) {
    std::vector<std::string> skip = health_warned_;
    if (energy_only) skip.insert(skip.end(), {"non_finite", "speed", "overlap"});
    const std::optional<HealthProblem> problem =
        check_health(*sim_, HealthLimits{}, skip, &energy_monitor_);
    if (!problem) return;
    const auto& warn_only = scenario_.health_warn_only;
    if (std::find(warn_only.begin(), warn_only.end(), problem->check) == warn_only.end()) {
      health_failure_ = problem->check;
      throw std::runtime_error("health check '" + problem->check + "': " + problem->message);
    }
    fmt::print(stderr, "warning: health check '{}': {} (warned once; [simulation] "
               "health_warn_only)\n", problem->check, problem->message);
    health_warned_.push_back(problem->check);
  }
}

void RunSession::step_once() {
  Simulation& sim = *sim_;
  const OutputConfig& out = scenario_.output;
  for (const auto& c : components_) c->before_step(sim);
  if (governor_ && governor_->threads() != governed_threads_) {
    governed_threads_ = governor_->threads();
    omp_set_num_threads(governed_threads_);
  }
  const auto step_start = Clock::now();
  sim.step();
  if (governor_) {
    governor_->record_step(std::chrono::duration<double>(Clock::now() - step_start).count());
  }
  const std::uint64_t step = sim.step_count();
  if (step % out.history_interval == 0) timed([&] { history_->record(sim); });
  if (out.snapshot_interval > 0 && step % out.snapshot_interval == 0) {
    timed([&] {
      vtk_->snapshot(sim);
      history_->flush();
      for (const auto& c : components_) c->snapshot(sim, options_.out);
      run_files_->write();
    });
  }
  for (const auto& c : components_) {
    if (std::optional<std::string> done = c->after_step(sim)) stop_reason_ = *done;
  }
  check_stop_conditions(step);
}

void RunSession::check_stop_conditions(std::uint64_t step) {
  const Simulation& sim = *sim_;
  const StopConfig& stop = scenario_.stop;
  if (stop.max_steps > 0 && step >= stop.max_steps) stop_reason_ = "max_steps";
  if (sim.time() >= stop.max_time * (1 - 1e-12)) stop_reason_ = "max_time";
  // The energy balance also at steps 1, 2, 4, ... of the first check interval: its baseline
  // after the first force evaluation (initial overlaps counted), and a time step far above
  // the critical one, whose energy multiplies every step, is stopped before it overflows.
  if (step < stop.check_interval && (step & (step - 1)) == 0) check_health_now(true);
  if (step % stop.check_interval != 0) return;
  check_health_now();
  progress_->set_component(component_progress(components_));
  progress_->update(step, sim.time());
  if (!stop_reason_.empty() || step < stop.min_steps) return;
  if (stop.kinetic_energy_below > 0 && sim.kinetic_energy() < stop.kinetic_energy_below) {
    stop_reason_ = "kinetic_energy_below";
  }
  const double ratio = sim.unbalanced_force_ratio();
  if (stop.unbalanced_force_below > 0 && ratio == ratio && ratio < stop.unbalanced_force_below) {
    stop_reason_ = "unbalanced_force_below";
  }
}

void RunSession::step_loop() {
  const StopSignals stop_signals;
  try {
    if (!options_.resume) {
      for (const auto& c : components_) c->before_step(*sim_);
      timed([&] {
        history_->record(*sim_);
        vtk_->snapshot(*sim_);
      });
    }
    const bool checkpoints = scenario_.output.checkpoint_interval > 0 ||
                             scenario_.output.checkpoint_wall_minutes > 0;
    while (stop_reason_.empty()) {
      step_once();
      if (!stop_reason_.empty()) break;
      // A signal stops the run here, after this step's checks, with a checkpoint of this state.
      if (g_stop_signal != 0) {
        interrupted_ = true;
        stop_reason_ = g_stop_signal == SIGINT ? "interrupted by SIGINT" : "interrupted by SIGTERM";
        write_checkpoint_now();
        break;
      }
      if (checkpoints && checkpoint_due(sim_->step_count())) timed([&] { write_checkpoint_now(); });
    }
    check_health_now();  // the last steps since the last check interval
  } catch (const std::exception& e) {
    error_ = e.what();
    stop_reason_ = "error";
  }
  loop_seconds_ = seconds_before_ + loop_seconds_so_far();
  output_seconds_ += output_seconds_before_;
  progress_->finish(sim_->step_count(), sim_->time());
  steps_ = sim_->step_count() - first_step_;
  stepping_seconds_ = loop_seconds_ - output_seconds_;
}

json RunSession::summary_json() const {
  const Simulation& sim = *sim_;
  const ContactStatistics contacts = sim.contact_statistics();
  json summary;
  summary["program"] = "micpdem";
  summary["version"] = kVersion;
  summary["git_revision"] = kGitRevision;
  summary["scenario"] = options_.scenario.string();
  if (!options_.set.empty()) summary["overrides"] = options_.set;  // --set KEY=VALUE, in order
  summary["name"] = scenario_.name;
  summary["status"] = !error_.empty() ? "failed" : (interrupted_ ? "interrupted" : "completed");
  if (!error_.empty()) summary["error"] = error_;
  if (!health_failure_.empty()) summary["failed_health_check"] = health_failure_;
  summary["stop_reason"] = stop_reason_;
  summary["seed"] = scenario_.seed;
  summary["scenario_without_seed_hash"] =
      scenario_without_seed_hash(options_.scenario, options_.set);
  summary["cementation"] = cementation_json(scenario_);
  summary["threads"] = options_.threads;
  summary["steps_on_one_thread"] =
      one_thread_steps_before_ + (governor_ ? governor_->steps_on_one_thread() : 0);
  summary["steps"] = steps_;
  summary["simulated_time"] = sim.time();
  summary["particles"] = sim.particles().size();
  summary["clumps"] = sim.clumps().size();
  summary["wall_seconds"] = loop_seconds_;
  summary["stepping_seconds"] = stepping_seconds_;
  summary["output_seconds"] = output_seconds_;
  summary["particle_steps_per_second"] =
      stepping_seconds_ > 0
          ? static_cast<double>(sim.particles().size() * steps_) / stepping_seconds_
          : 0.0;
  summary["neighbor_list_builds"] = sim.neighbors().build_count();
  summary["resumes"] = resumes_;  // times this run was continued from a checkpoint
  if (checkpoint_step_) {
    summary["checkpoint"] = {{"file", kCheckpointName}, {"step", *checkpoint_step_}};
  }
  summary["state_hash"] = sim.state_hash();
  summary["state_hash_algorithm"] =
      "FNV-1a 64 over the IEEE-754 bytes of position, velocity, angular velocity (x,y,z each) "
      "in particle-id order";
  summary["final"] = {{"kinetic_energy", sim.kinetic_energy()},
                      {"unbalanced_force_ratio", finite_or_null(sim.unbalanced_force_ratio())},
                      {"contact_count", contacts.contact_count},
                      {"wall_contact_count", contacts.wall_contact_count},
                      {"mean_contact_force", contacts.mean_contact_force}};
  if (built_.sample.generated) summary["sample"] = sample_json(built_.sample);
  return summary;
}

std::optional<int> RunSession::write_results() {
  Simulation& sim = *sim_;
  try {
    if (error_.empty()) {
      if (sim.step_count() % scenario_.output.history_interval != 0) history_->record(sim);
      vtk_->snapshot(sim);
    }
    history_->flush();
    write_file_atomically(options_.out / "final_particles.txt",
                          particles_text(sim, "micpdem final state of scenario '" +
                                                  scenario_.name + "' (" +
                                                  options_.scenario.string() + ")"));
    json summary = summary_json();
    std::vector<std::string> warnings;
    for (const auto& c : components_) c->finish(sim, options_.out, summary, warnings);
    for (const std::string& w : warnings) fmt::print(stderr, "warning: {}\n", w);
    summary["parameters"] = resolved_parameters(scenario_, built_);
    write_file_atomically(options_.out / "summary.json", summary.dump(2) + "\n");
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: writing results to {}: {}\n", options_.out.string(), e.what());
    return 1;
  }
  if (scenario_.output.plots) plot_results_after_run(options_.out);  // docs/plots.md
  try {
    run_files_->write();
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: writing results to {}: {}\n", options_.out.string(), e.what());
    return 1;
  }
  return std::nullopt;
}

int RunSession::report_end() const {
  const Simulation& sim = *sim_;
  if (!error_.empty()) {
    fmt::print(stderr, "error: the run stopped at step {}: {}\n", sim.step_count(), error_);
    return 1;
  }
  if (interrupted_) {
    fmt::print(stderr,
               "{} at step {}: results written to {} (status \"interrupted\"; {} for --resume)\n",
               stop_reason_, sim.step_count(), options_.out.string(), kCheckpointName);
    return 128 + g_stop_signal;
  }
  fmt::print("  stopped by {} after {} steps, t = {:.6g} s; {:.3g} particle-steps/s\n",
             stop_reason_, steps_, sim.time(),
             stepping_seconds_ > 0
                 ? static_cast<double>(sim.particles().size() * steps_) / stepping_seconds_
                 : 0.0);
  fmt::print("results: {} (summary.json, history.csv, final_particles.txt{})\n",
             options_.out.string(),
             vtk_->count() ? ", particles.pvd, contacts.pvd for ParaView" : "");
  return 0;
}

}  // namespace

int run_command(const RunOptions& options) { return RunSession(options).run(); }

}  // namespace micpdem
