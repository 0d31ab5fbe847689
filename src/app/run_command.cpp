#include "app/run_command.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <sstream>
#include <thread>
#include <nlohmann/json.hpp>
#include <toml++/toml.h>

#include "app/plot_command.hpp"
#include "app/progress.hpp"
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

}  // namespace

int run_command(const RunOptions& options) {
  Scenario scenario;
  BuiltScenario built;
  CheckpointHeader checkpoint_header;  // this run's: what a checkpoint it writes says
  CheckpointHeader resumed_header;     // --resume: what the checkpoint read says
  std::string resume_payload;
  try {
    scenario = load_scenario_with_overrides(options.scenario, parse_key_overrides(options.set));
    if (options.resume && options.overwrite) {
      throw InputError(
          "--resume and --overwrite exclude each other: --resume continues the run in --out, "
          "--overwrite deletes it");
    }
    if (!options.resume) check_result_folder(options.out, options.overwrite);
    if (options.max_steps) scenario.stop.max_steps = *options.max_steps;
    const int hardware = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    if (options.threads < 1 || (options.threads > hardware && !options.oversubscribe)) {
      fmt::print(stderr,
                 "error: --threads {}: must be an integer from 1 to {} (this machine's hardware "
                 "threads; --oversubscribe allows more)\n",
                 options.threads, hardware);
      return 2;
    }
    checkpoint_header.version = kVersion;
    checkpoint_header.git_revision = kGitRevision;
    checkpoint_header.scenario_hash = scenario_inputs_hash(scenario, options.scenario, options.set);
    if (options.resume) {
      resume_payload = read_checkpoint(options.out, checkpoint_header, resumed_header);
    }
    // Before the build: a [sample] packing is generated there, with these threads.
    omp_set_num_threads(options.threads);
    built = build_simulation(scenario);
    checkpoint_header.initial_hash = initial_state_hash(*built.simulation);
    if (options.resume && resumed_header.initial_hash != checkpoint_header.initial_hash) {
      throw InputError(fmt::format(
          "--resume: {}: the scenario builds other grains than the run that wrote the checkpoint",
          (options.out / kCheckpointName).string()));
    }
  } catch (const InputError& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 2;
  }
  Simulation& sim = *built.simulation;
  for (const std::string& w : built.warnings) fmt::print(stderr, "warning: {}\n", w);

  fmt::print("micpdem {} ({}): scenario '{}'\n", kVersion, kGitRevision, scenario.name);
  fmt::print("  {} particles, {} walls, {} materials, {} thread(s)\n", sim.particles().size(),
             sim.walls().size(), sim.materials().size(), options.threads);
  fmt::print("  critical time step {:.4g} s (normal {:.4g} s, tangential {:.4g} s)\n",
             built.critical.value, built.critical.normal, built.critical.tangential);
  fmt::print("  time step {:.4g} s ({}; {:.3f} x critical)\n", sim.time_step(),
             built.time_step_from_user ? "from the scenario" : "safety x critical",
             sim.time_step() / built.critical.value);
  if (sim.time_step() > built.critical.value) {
    fmt::print(stderr,
               "warning: time step {:.4g} s is above the critical {:.4g} s (allowed by "
               "allow_time_step_above_critical)\n",
               sim.time_step(), built.critical.value);
  }

  // The run's components (run/components.hpp: bond creation, lab tests, damage) resolve their
  // walls before anything is written.
  RunContext context{scenario, built, sim, options.scenario};
  std::vector<std::unique_ptr<RunComponent>> components;
  try {
    components = make_run_components(context);
  } catch (const InputError& e) {
    fmt::print(stderr, "error: {}: {}\n", options.scenario.string(), e.what());
    return 2;
  }

  if (options.overwrite) remove_previous_results(options.out);
  std::error_code ec;
  if (!options.resume) std::filesystem::create_directories(options.out, ec);
  if (ec) {
    fmt::print(stderr, "error: --out {}: cannot create the folder: {}\n", options.out.string(),
               ec.message());
    return 2;
  }
  // From here on the folder holds this run's results: run_files.txt lists them (--overwrite).
  // A resumed run restores the list of the user's files from the checkpoint and writes it then.
  RunFileList run_files(options.out);
  if (!options.resume) {
    try {
      run_files.write();
    } catch (const std::exception& e) {
      fmt::print(stderr, "error: --out {}: {}\n", options.out.string(), e.what());
      return 1;
    }
  }

  const SampleReport& sample = built.sample;
  if (sample.generated && !options.resume) {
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
      write_file_atomically(options.out / "grading.csv", sample.grading_csv);
      if (!sample.packing_text.empty()) {
        write_file_atomically(options.out / sample.save_name, sample.packing_text);
      }
    } catch (const std::exception& e) {
      fmt::print(stderr, "error: writing the sample to {}: {}\n", options.out.string(), e.what());
      return 1;
    }
  }

  for (const auto& c : components) c->print_setup();

  const StopConfig& stop = scenario.stop;
  const OutputConfig& out = scenario.output;
  HistoryWriter history(sim, options.out / "history.csv", built.tracked_particles);
  VtkWriter vtk(options.out, out.particles_vtk, out.contacts_vtk);
  Progress progress(!options.quiet, stop.max_steps, stop.max_time);
  for (const auto& c : components) c->attach_outputs(vtk);
  std::string stop_reason;
  std::string error;
  std::string health_failure;  // the health check that stopped the run, if one did
  double output_seconds = 0;
  const auto clock = std::chrono::steady_clock::now;
  auto timed = [&](auto&& work) {
    const auto t0 = clock();
    work();
    output_seconds += std::chrono::duration<double>(clock() - t0).count();
  };
  // With more than one thread, fall back to one while that is faster (a busy machine).
  std::optional<ThreadGovernor> governor;
  if (options.threads > 1 && !options.fixed_threads) governor.emplace(options.threads);
  int governed_threads = options.threads;
  const std::uint64_t first_step = sim.step_count();
  const auto loop_start = clock();
  const StopSignals stop_signals;
  std::vector<std::string> health_warned;  // checks that have warned once already
  EnergyMonitor energy_monitor;
  auto check_health_now = [&](bool energy_only = false) {
    // A check that only warns is skipped from then on; the others are still made this time.
    for (;;) {
      std::vector<std::string> skip = health_warned;
      if (energy_only) skip.insert(skip.end(), {"non_finite", "speed", "overlap"});
      const std::optional<HealthProblem> problem =
          check_health(sim, HealthLimits{}, skip, &energy_monitor);
      if (!problem) return;
      const auto& warn_only = scenario.health_warn_only;
      if (std::find(warn_only.begin(), warn_only.end(), problem->check) == warn_only.end()) {
        health_failure = problem->check;
        throw std::runtime_error("health check '" + problem->check + "': " + problem->message);
      }
      fmt::print(stderr, "warning: health check '{}': {} (warned once; [simulation] "
                 "health_warn_only)\n", problem->check, problem->message);
      health_warned.push_back(problem->check);
    }
  };

  // Checkpoints (io/checkpoint.hpp): the state at the end of a loop iteration, so that a resumed
  // run enters the loop exactly where this one would have gone on.
  std::uint64_t resumes = 0;
  double seconds_before = 0, output_seconds_before = 0;  // of the runs before a resume
  std::uint64_t one_thread_steps_before = 0;
  std::set<std::string> files_at_checkpoint;
  std::optional<std::uint64_t> checkpoint_step;  // step of the checkpoint.bin in the folder
  auto state_fields = [&](StateArchive& a) {
    a(sim);
    std::vector<std::string> names;
    for (const auto& c : components) names.push_back(c->name());
    const std::vector<std::string> expected = names;
    a(names);
    if (names != expected) throw CheckpointError("the checkpoint was written for other lab tests");
    for (const auto& c : components) c->checkpoint(a);
    a(history, vtk, run_files, energy_monitor, health_warned);
    a(resumes, seconds_before, output_seconds_before, one_thread_steps_before,
      files_at_checkpoint);
  };
  auto last_checkpoint_clock = clock();
  auto write_checkpoint_now = [&] {
    history.flush();
    run_files.write();
    files_at_checkpoint = folder_files(options.out);
    files_at_checkpoint.insert(kCheckpointName);
    // The totals so far, as the resumed run will count on from them.
    const double seconds = std::chrono::duration<double>(clock() - loop_start).count();
    const double saved_seconds = seconds_before, saved_output = output_seconds_before;
    const std::uint64_t saved_one_thread = one_thread_steps_before;
    seconds_before += seconds;
    output_seconds_before += output_seconds;
    one_thread_steps_before += governor ? governor->steps_on_one_thread() : 0;
    StateArchive archive = StateArchive::writer();
    state_fields(archive);
    seconds_before = saved_seconds;
    output_seconds_before = saved_output;
    one_thread_steps_before = saved_one_thread;
    CheckpointHeader header = checkpoint_header;
    header.step = sim.step_count();
    header.time = sim.time();
    write_checkpoint(options.out, header, archive.bytes());
    run_files.write();
    checkpoint_step = sim.step_count();
    last_checkpoint_clock = clock();
  };
  const bool checkpoints = out.checkpoint_interval > 0 || out.checkpoint_wall_minutes > 0;
  const auto checkpoint_wall =
      std::chrono::duration<double>(60.0 * out.checkpoint_wall_minutes);

  if (options.resume) {
    const std::string where = (options.out / kCheckpointName).string();
    try {
      StateArchive archive = StateArchive::reader(resume_payload);
      state_fields(archive);
      if (!archive.at_end()) throw CheckpointError("the checkpoint is inconsistent (bytes left)");
      history.truncate_to_written();
      remove_files_written_after(options.out, files_at_checkpoint);
      ++resumes;
      run_files.write();
    } catch (const CheckpointError& e) {
      fmt::print(stderr, "error: --resume: {}: {}\n", where, e.what());
      return 2;
    } catch (const std::exception& e) {
      fmt::print(stderr, "error: --resume: {}: {}\n", where, e.what());
      return 1;
    }
    resume_payload.clear();
    resume_payload.shrink_to_fit();
    checkpoint_step = sim.step_count();  // the checkpoint in the folder until the next one
    fmt::print("  resumed from {} at step {}, t = {:.6g} s\n", kCheckpointName, sim.step_count(),
               sim.time());
  }

  bool interrupted = false;
  try {
    if (!options.resume) {
      for (const auto& c : components) c->before_step(sim);
      timed([&] {
        history.record(sim);
        vtk.snapshot(sim);
      });
    }
    while (stop_reason.empty()) {
      for (const auto& c : components) c->before_step(sim);
      if (governor && governor->threads() != governed_threads) {
        governed_threads = governor->threads();
        omp_set_num_threads(governed_threads);
      }
      const auto step_start = clock();
      sim.step();
      if (governor) {
        governor->record_step(std::chrono::duration<double>(clock() - step_start).count());
      }
      const std::uint64_t step = sim.step_count();
      if (step % out.history_interval == 0) timed([&] { history.record(sim); });
      if (out.snapshot_interval > 0 && step % out.snapshot_interval == 0) {
        timed([&] {
          vtk.snapshot(sim);
          history.flush();
          for (const auto& c : components) c->snapshot(sim, options.out);
          run_files.write();
        });
      }
      for (const auto& c : components) {
        if (std::optional<std::string> done = c->after_step(sim)) stop_reason = *done;
      }
      if (stop.max_steps > 0 && step >= stop.max_steps) stop_reason = "max_steps";
      if (sim.time() >= stop.max_time * (1 - 1e-12)) stop_reason = "max_time";
      // The energy balance also at steps 1, 2, 4, ... of the first check interval: its baseline
      // after the first force evaluation (initial overlaps counted), and a time step far above
      // the critical one, whose energy multiplies every step, is stopped before it overflows.
      if (step < stop.check_interval && (step & (step - 1)) == 0) check_health_now(true);
      if (step % stop.check_interval == 0) {
        check_health_now();
        progress.set_component(component_progress(components));
        progress.update(step, sim.time());
        if (stop_reason.empty() && step >= stop.min_steps) {
          if (stop.kinetic_energy_below > 0 && sim.kinetic_energy() < stop.kinetic_energy_below) {
            stop_reason = "kinetic_energy_below";
          }
          const double ratio = sim.unbalanced_force_ratio();
          if (stop.unbalanced_force_below > 0 && ratio == ratio &&
              ratio < stop.unbalanced_force_below) {
            stop_reason = "unbalanced_force_below";
          }
        }
      }
      if (!stop_reason.empty()) break;
      // A signal stops the run here, after this step's checks, with a checkpoint of this state.
      if (g_stop_signal != 0) {
        interrupted = true;
        stop_reason = g_stop_signal == SIGINT ? "interrupted by SIGINT" : "interrupted by SIGTERM";
        write_checkpoint_now();
        break;
      }
      if (checkpoints && ((out.checkpoint_interval > 0 && step % out.checkpoint_interval == 0) ||
                          (out.checkpoint_wall_minutes > 0 &&
                           clock() - last_checkpoint_clock >= checkpoint_wall))) {
        timed(write_checkpoint_now);
      }
    }
    check_health_now();  // the last steps since the last check interval
  } catch (const std::exception& e) {
    error = e.what();
    stop_reason = "error";
  }
  const double loop_seconds =
      seconds_before + std::chrono::duration<double>(clock() - loop_start).count();
  output_seconds += output_seconds_before;
  progress.finish(sim.step_count(), sim.time());
  const std::uint64_t steps = sim.step_count() - first_step;
  const double stepping_seconds = loop_seconds - output_seconds;

  try {
    if (error.empty()) {
      if (sim.step_count() % out.history_interval != 0) history.record(sim);
      vtk.snapshot(sim);
    }
    history.flush();
    write_file_atomically(options.out / "final_particles.txt",
                          particles_text(sim, "micpdem final state of scenario '" + scenario.name +
                                                  "' (" + options.scenario.string() + ")"));
    const ContactStatistics contacts = sim.contact_statistics();
    json summary;
    summary["program"] = "micpdem";
    summary["version"] = kVersion;
    summary["git_revision"] = kGitRevision;
    summary["scenario"] = options.scenario.string();
    if (!options.set.empty()) summary["overrides"] = options.set;  // --set KEY=VALUE, in order
    summary["name"] = scenario.name;
    summary["status"] = !error.empty() ? "failed" : (interrupted ? "interrupted" : "completed");
    if (!error.empty()) summary["error"] = error;
    if (!health_failure.empty()) summary["failed_health_check"] = health_failure;
    summary["stop_reason"] = stop_reason;
    summary["seed"] = scenario.seed;
    summary["scenario_without_seed_hash"] =
        scenario_without_seed_hash(options.scenario, options.set);
    summary["cementation"] = cementation_json(scenario);
    summary["threads"] = options.threads;
    summary["steps_on_one_thread"] =
        one_thread_steps_before + (governor ? governor->steps_on_one_thread() : 0);
    summary["steps"] = steps;
    summary["simulated_time"] = sim.time();
    summary["particles"] = sim.particles().size();
    summary["clumps"] = sim.clumps().size();
    summary["wall_seconds"] = loop_seconds;
    summary["stepping_seconds"] = stepping_seconds;
    summary["output_seconds"] = output_seconds;
    summary["particle_steps_per_second"] =
        stepping_seconds > 0
            ? static_cast<double>(sim.particles().size() * steps) / stepping_seconds
            : 0.0;
    summary["neighbor_list_builds"] = sim.neighbors().build_count();
    summary["resumes"] = resumes;  // times this run was continued from a checkpoint
    if (checkpoint_step) {
      summary["checkpoint"] = {{"file", kCheckpointName}, {"step", *checkpoint_step}};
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
    if (sample.generated) {
      summary["sample"] = {
          {"container", sample.container.describe()},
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
    std::vector<std::string> warnings;
    for (const auto& c : components) c->finish(sim, options.out, summary, warnings);
    for (const std::string& w : warnings) fmt::print(stderr, "warning: {}\n", w);
    summary["parameters"] = resolved_parameters(scenario, built);
    write_file_atomically(options.out / "summary.json", summary.dump(2) + "\n");
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: writing results to {}: {}\n", options.out.string(), e.what());
    return 1;
  }
  if (scenario.output.plots) plot_results_after_run(options.out);  // docs/plots.md
  try {
    run_files.write();
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: writing results to {}: {}\n", options.out.string(), e.what());
    return 1;
  }
  if (!error.empty()) {
    fmt::print(stderr, "error: the run stopped at step {}: {}\n", sim.step_count(), error);
    return 1;
  }
  if (interrupted) {
    fmt::print(stderr,
               "{} at step {}: results written to {} (status \"interrupted\"; {} for --resume)\n",
               stop_reason, sim.step_count(), options.out.string(), kCheckpointName);
    return 128 + g_stop_signal;
  }
  fmt::print("  stopped by {} after {} steps, t = {:.6g} s; {:.3g} particle-steps/s\n", stop_reason,
             steps, sim.time(),
             stepping_seconds > 0
                 ? static_cast<double>(sim.particles().size() * steps) / stepping_seconds
                 : 0.0);
  fmt::print("results: {} (summary.json, history.csv, final_particles.txt{})\n",
             options.out.string(), vtk.count() ? ", particles.pvd, contacts.pvd for ParaView" : "");
  return 0;
}

}  // namespace micpdem
