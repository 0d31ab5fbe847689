#include <fmt/format.h>

#include <CLI/CLI.hpp>

#include "app/run_command.hpp"
#include "app/unitcell_command.hpp"
#include "micpdem/version.hpp"

int main(int argc, char** argv) {
  CLI::App app{
      "micpdem: discrete element simulation of sand cemented by microbially induced calcite "
      "precipitation.\nScenario files are TOML (see docs/scenario-format.md); all quantities SI."};
  app.set_version_flag("--version",
                       fmt::format("micpdem {} ({})", micpdem::kVersion, micpdem::kGitRevision));
  app.require_subcommand(1);
  app.footer(
      "Run 'micpdem run --help' for the scenario run; docs/ holds the scenario format, the "
      "time step, the verification results and the benchmark.");

  micpdem::RunOptions run;
  std::uint64_t max_steps = 0;
  CLI::App* run_cmd = app.add_subcommand(
      "run",
      "Run a scenario. Writes to --out: summary.json (parameters, timings, state hash), "
      "history.csv (energy, unbalanced force, contacts, wall forces vs time) and ParaView files "
      "(particles.pvd, contacts.pvd with .vtu snapshots). A bad scenario gives a one-line error "
      "and exit code 2 before anything is written.");
  run_cmd->add_option("scenario", run.scenario, "Scenario file (.toml)")->required();
  run_cmd->add_option("--out,-o", run.out, "Folder for the results (created if missing)")
      ->required();
  run_cmd
      ->add_option("--threads,-j", run.threads,
                   "OpenMP threads (results are bit-identical for any count)")
      ->default_val(1);
  run_cmd->add_option("--max-steps", max_steps, "Override [stop] max_steps");
  run_cmd->add_flag("--quiet,-q", run.quiet, "No progress line");
  run_cmd->footer(
      "Scenario tables: [simulation] (time step, gravity, damping, skin, seed), [stop] (max_steps, "
      "max_time, kinetic_energy_below, unbalanced_force_below), [output] (intervals, ParaView "
      "files), [[material]] (density, contact_modulus, stiffness_ratio, friction_angle_deg, "
      "rolling/twist coefficients, normal_restitution), [[particles]] (file / sphere / lattice), "
      "[[wall]] (plane / plate / cylinder, velocity, removal_time). Every key with units and "
      "defaults: docs/scenario-format.md. Example: examples/pour/pour.toml.");

  micpdem::UnitCellOptions unitcell;
  CLI::App* unitcell_cmd = app.add_subcommand(
      "unitcell",
      "Bond parameters from the finite-element unit cell (two grains and their calcite bridge, "
      "docs/unitcell.md). Writes to --out: bond_params.csv (a level table for [bonds] table), "
      "curves.csv and curves_*.png, fe_results.csv, summary.json.");
  unitcell_cmd->add_option("config", unitcell.config, "Unit-cell file (.toml)")->required();
  unitcell_cmd->add_option("--out,-o", unitcell.out, "Folder for the results")->required();
  unitcell_cmd->add_option("--threads,-j", unitcell.threads, "OpenMP threads for the assembly")
      ->default_val(1);
  unitcell_cmd->add_flag("--quiet,-q", unitcell.quiet, "No progress lines");

  CLI11_PARSE(app, argc, argv);
  if (unitcell_cmd->parsed()) return micpdem::unitcell_command(unitcell);
  if (run_cmd->parsed()) {
    if (run_cmd->count("--max-steps")) run.max_steps = max_steps;
    return micpdem::run_command(run);
  }
  return 0;
}
