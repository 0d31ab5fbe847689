#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "app/calibrate_command.hpp"
#include "app/check_command.hpp"
#include "app/mohr_coulomb_command.hpp"
#include "app/plot_command.hpp"
#include "app/report_command.hpp"
#include "app/run_command.hpp"
#include "app/sweep_command.hpp"
#include "app/unitcell_command.hpp"
#include "app/process_settings.hpp"
#include "core/process.hpp"
#include "micpdem/version.hpp"

namespace {

// One subcommand: its CLI11 entry and what runs it once parsed (options held by the closure).
struct Command {
  CLI::App* app;
  std::function<int()> run;
};

std::optional<std::uint64_t> steps_option(std::int64_t value, const char* command) {
  if (value >= 1) return static_cast<std::uint64_t>(value);
  fmt::print(stderr, "error: micpdem {}: --max-steps {}: must be an integer >= 1\n", command,
             value);
  return std::nullopt;
}

Command add_run(CLI::App& app) {
  auto run = std::make_shared<micpdem::RunOptions>();
  auto max_steps = std::make_shared<std::int64_t>(0);
  CLI::App* cmd = app.add_subcommand(
      "run",
      "Run a scenario. Writes to --out: summary.json (parameters, timings, state hash), "
      "history.csv (energy, unbalanced force, contacts, wall forces vs time) and ParaView files "
      "(particles.pvd, contacts.pvd with .vtu snapshots). A bad scenario gives a one-line error "
      "and exit code 2 before anything is written.");
  cmd->add_option("scenario", run->scenario, "Scenario file (.toml)")->required();
  cmd->add_option("--out,-o", run->out,
                  "Folder for the results (created if missing; refused if it holds another "
                  "run's results)")
      ->required();
  cmd->add_flag("--overwrite", run->overwrite,
                "Delete the previous run's result files in --out (those listed in its "
                "run_files.txt, nothing else) before running");
  cmd->add_flag("--resume", run->resume,
                "Continue the run in --out from its checkpoint.bin (same scenario file, same "
                "micpdem build), bit for bit as if it had not stopped; files written after "
                "the checkpoint are replaced");
  cmd->add_option("--threads,-j", run->threads,
                  "OpenMP threads (results are bit-identical for any count)")
      ->default_val(1);
  cmd->add_flag("--fixed-threads", run->fixed_threads,
                "Run every step on --threads (by default a multi-threaded run falls back to "
                "one thread while that is faster, on a busy machine)");
  cmd->add_option("--set", run->set,
                  "Set a scenario key before loading, KEY=VALUE with a key path as in [sweep] "
                  "(cementation.level=50, triaxial.confining_pressure=3e5); repeatable");
  cmd->add_option("--max-steps", *max_steps, "Override [stop] max_steps (an integer >= 1)");
  cmd->add_flag("--quiet,-q", run->quiet, "No progress line");
  cmd->add_flag("--oversubscribe", run->oversubscribe,
                "Allow more --threads than this machine has hardware threads");
  cmd->footer(
      "Scenario tables: [simulation] (time step, gravity, damping, skin, seed), [stop] "
      "(max_steps, "
      "max_time, kinetic_energy_below, unbalanced_force_below), [output] (intervals, ParaView "
      "files), [[material]] (density, contact_modulus, stiffness_ratio, friction_angle_deg, "
      "rolling/twist coefficients, normal_restitution), [[particles]] (file / sphere / lattice), "
      "[[wall]] (plane / plate / cylinder, velocity, removal_time). Every key with units and "
      "defaults: docs/scenario-format.md. Example: examples/01_pour/pour.toml.");
  return {cmd, [cmd, run, max_steps] {
            if (cmd->count("--max-steps")) {
              run->max_steps = steps_option(*max_steps, "run");
              if (!run->max_steps) return 2;
            }
            return micpdem::run_command(*run);
          }};
}

Command add_check(CLI::App& app) {
  auto check = std::make_shared<micpdem::CheckOptions>();
  CLI::App* cmd = app.add_subcommand(
      "check",
      "Validate a scenario as 'micpdem run' would (keys, files, particles, walls, the time step "
      "against the critical one, the lab tests' walls; not a [sample] packing) and print the "
      "resolved parameters, the time step and an estimate of the steps. Writes nothing; exit "
      "code 0 when valid, 2 with a one-line error otherwise.");
  cmd->add_option("scenario", check->scenario, "Scenario file (.toml)")->required();
  cmd->add_option("--set", check->set,
                  "Set a scenario key before loading, KEY=VALUE (as for run); repeatable");
  return {cmd, [check] { return micpdem::check_command(*check); }};
}

Command add_plot(CLI::App& app) {
  auto plot = std::make_shared<micpdem::PlotCommandOptions>();
  auto no_svg = std::make_shared<bool>(false);
  CLI::App* cmd = app.add_subcommand(
      "plot",
      "Plot a result folder with gnuplot: stress-strain curves (compression.csv, triaxial.csv), "
      "the bulging profile, heap and slump profiles with the fitted cubic, the grading, the run "
      "history; on a sweep or calibration folder the seed bands of its runs that differ only by "
      "their seed. Writes STEM.gp (edit and re-run with gnuplot), STEM.png and STEM.svg next to "
      "the data (docs/plots.md).");
  cmd->add_option("folder", plot->folder,
                  "Result folder (the --out of micpdem run), or a sweep or calibration "
                  "folder for its seed bands")
      ->required();
  cmd->add_option("--experiment,-e", plot->experiments,
                  "Experimental CSV to overlay on the stress-strain plots (repeatable): "
                  "rows of axial strain [-], stress [Pa] (a '# cementation_percent = L' "
                  "comment keeps it to results at level L), or a table with the columns "
                  "peak_stress_kpa, strain_at_peak_percent (peak markers; only the rows at "
                  "the result's cementation_percent and confining_kpa)");
  cmd->add_option("--width", plot->width, "PNG width in pixels")->default_val(1000);
  cmd->add_option("--height", plot->height, "PNG height in pixels")->default_val(700);
  cmd->add_flag("--no-svg", *no_svg, "PNG only");
  return {cmd, [plot, no_svg] {
            plot->svg = !*no_svg;
            return micpdem::plot_command(*plot);
          }};
}

Command add_sweep(CLI::App& app) {
  auto sweep = std::make_shared<micpdem::SweepOptions>();
  auto max_steps = std::make_shared<std::int64_t>(0);
  CLI::App* cmd = app.add_subcommand(
      "sweep",
      "Run every combination of the values in a scenario's [sweep] table (\"table.key\" = "
      "[values]) as its own case (--out/case_NNN/ with scenario.toml and the results), several at "
      "once, and collect the headline numbers in sweep.csv, sweep.json and sweep.png "
      "(docs/sweep.md). A bad sweep gives a one-line error and exit code 2 before anything is "
      "written; a failed case is recorded and gives exit code 1.");
  cmd->add_option("scenario", sweep->scenario, "Scenario file with a [sweep] table")->required();
  cmd->add_option("--out,-o", sweep->out, "Folder for the cases and the tables")->required();
  cmd->add_option("--jobs,-J", sweep->jobs, "Cases run at once")->default_val(1);
  cmd->add_option("--threads-per-job", sweep->threads_per_job,
                  "OpenMP threads per case (default: hardware threads / jobs, at least 1)");
  cmd->add_option("--max-steps", *max_steps, "Override [stop] max_steps in every case");
  cmd->add_flag("--resume", sweep->resume,
                "Keep the cases in --out that completed with this micpdem build from the same case "
                "scenario (an earlier run of this sweep); run only the others");
  return {cmd, [cmd, sweep, max_steps] {
            if (sweep->resume && cmd->count("--max-steps")) {
              fmt::print(stderr,
                         "error: sweep --resume with --max-steps: the kept cases ran to their own "
                         "stop; resume without --max-steps, or run the sweep anew\n");
              return 2;
            }
            if (cmd->count("--max-steps")) {
              sweep->max_steps = steps_option(*max_steps, "sweep");
              if (!sweep->max_steps) return 2;
            }
            return micpdem::sweep_command(*sweep);
          }};
}

Command add_calibrate(CLI::App& app) {
  auto calibrate = std::make_shared<micpdem::CalibrateOptions>();
  CLI::App* cmd = app.add_subcommand(
      "calibrate",
      "Fit free scenario parameters to measured features and curves (docs/calibration.md): a "
      "Latin hypercube then NLopt BOBYQA or Sbplx, every evaluation a set of child micpdem runs "
      "(experiments x seeds). Writes to --out: evaluations.csv (one row per point, appended as it "
      "ends; running the same command again continues from it), evaluations/, best/ (the "
      "scenarios at the best values, run), calibration.json (best values with standard errors, "
      "misfits, sensitivities), convergence and fit plots. A bad calibration file gives a "
      "one-line error and exit code 2 before anything is written.");
  cmd->add_option("calibration", calibrate->calibration, "Calibration file (.toml)")->required();
  cmd->add_option("--out,-o", calibrate->out, "Folder for the evaluations and results")->required();
  cmd->add_option("--jobs,-J", calibrate->jobs, "Runs at once")->default_val(1);
  cmd->add_option("--threads-per-job", calibrate->threads_per_job,
                  "OpenMP threads per run (default: hardware threads / jobs, at least 1)");
  cmd->add_flag("--quiet,-q", calibrate->quiet, "No progress lines");
  return {cmd, [calibrate] { return micpdem::calibrate_command(*calibrate); }};
}

Command add_report(CLI::App& app) {
  auto report = std::make_shared<micpdem::ReportOptions>();
  CLI::App* cmd = app.add_subcommand(
      "report",
      "One self-contained HTML page (inline SVG plots, no network) for result, sweep and "
      "calibration folders: curves and profiles with the laboratory data on top, model vs "
      "experiment with relative errors, the parameters used, the run manifest "
      "(docs/calibration.md).");
  cmd->add_option("folders", report->folders, "Result, sweep or calibration folders")->required();
  cmd->add_option("--experiment,-e", report->experiments,
                  "Laboratory data (repeatable): a curve CSV (x, y in the result's "
                  "units), a table with peak_stress_kpa and strain_at_peak_percent, or "
                  "one with exp_theta_deg and exp_eta");
  cmd->add_option("--out,-o", report->out, "HTML file")->default_val("report.html");
  return {cmd, [report] { return micpdem::report_command(*report); }};
}

Command add_mohr_coulomb(CLI::App& app) {
  auto mohr = std::make_shared<micpdem::MohrCoulombOptions>();
  CLI::App* cmd = app.add_subcommand(
      "mohr-coulomb",
      "Cohesion and friction angle from triaxial tests at several confining pressures: reads "
      "each folder's summary.json (triaxial: confining_pressure, peak_deviator), fits sigma_1 = "
      "a + b sigma_3, prints a table and writes --out (JSON) and a Mohr-circle plot next to it "
      "(docs/mohr-coulomb.md).");
  cmd->add_option("folders", mohr->folders, "Result folders of triaxial runs (two or more)")
      ->required();
  cmd->add_option("--out,-o", mohr->out, "JSON file for the fit")->default_val("mohr_coulomb.json");
  return {cmd, [mohr] { return micpdem::mohr_coulomb_command(*mohr); }};
}

Command add_unitcell(CLI::App& app) {
  auto unitcell = std::make_shared<micpdem::UnitCellOptions>();
  CLI::App* cmd = app.add_subcommand(
      "unitcell",
      "Bond parameters from the finite-element unit cell (two grains and their calcite bridge, "
      "docs/unitcell.md). Writes to --out: bond_params.csv (a level table for [bonds] table), "
      "curves.csv and curves_*.png, fe_results.csv, summary.json.");
  cmd->add_option("config", unitcell->config, "Unit-cell file (.toml)")->required();
  cmd->add_option("--out,-o", unitcell->out, "Folder for the results")->required();
  cmd->add_option("--threads,-j", unitcell->threads, "OpenMP threads for the assembly")
      ->default_val(1);
  cmd->add_flag("--quiet,-q", unitcell->quiet, "No progress lines");
  return {cmd, [unitcell] { return micpdem::unitcell_command(*unitcell); }};
}

}  // namespace

int main(int argc, char** argv) {
  micpdem::use_short_openmp_spin(argv);  // before anything else: it may re-execute the program
  CLI::App app{
      "micpdem: discrete element simulation of sand cemented by microbially induced calcite "
      "precipitation.\nScenario files are TOML (see docs/scenario-format.md); all quantities SI."};
  app.set_version_flag("--version",
                       fmt::format("micpdem {} ({})", micpdem::kVersion, micpdem::kGitRevision));
  app.require_subcommand(1);
  app.footer(
      "Run 'micpdem run --help' for the scenario run; docs/ holds the scenario format, the "
      "time step, the verification results and the benchmark.");

  // In the order of --help.
  const std::vector<Command> commands = {add_run(app),          add_check(app),     add_plot(app),
                                         add_sweep(app),        add_calibrate(app), add_report(app),
                                         add_mohr_coulomb(app), add_unitcell(app)};
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    // Every usage error: one line, exit code 2 (CLI11's own codes and layout are not ours).
    std::string message = e.what();
    for (char& c : message) {
      if (c == '\n') c = ' ';
    }
    fmt::print(stderr, "error: {} (micpdem --help lists the commands and options)\n", message);
    return 2;
  }
  for (const Command& c : commands) {
    if (c.app->parsed()) return c.run();
  }
  return 0;
}
