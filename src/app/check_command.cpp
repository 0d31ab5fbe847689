#include "app/check_command.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <string>

#include "core/error.hpp"
#include "io/build.hpp"
#include "run/components.hpp"
#include "io/overrides.hpp"

namespace micpdem {

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// The simulated time at which the scenario ends at the latest, and what ends it; +inf when only
// a quiescence criterion (or nothing that has a time) ends it.
struct EndEstimate {
  double time = kInfinity;
  std::string reason;
};

EndEstimate estimate_end(const Scenario& s) {
  EndEstimate e;
  auto candidate = [&](double time, std::string reason) {
    if (time < e.time) {
      e.time = time;
      e.reason = std::move(reason);
    }
  };
  if (std::isfinite(s.stop.max_time)) candidate(s.stop.max_time, "[stop] max_time");
  if (s.compression.enabled) {
    const CompressionConfig& c = s.compression;
    candidate(c.start_time + c.max_axial_strain / c.strain_rate,
              "[compression] start_time + max_axial_strain / strain_rate");
  }
  if (s.triaxial.enabled) {
    const TriaxialConfig& c = s.triaxial;
    candidate(c.start_time + c.consolidation_max_time + c.max_axial_strain / c.strain_rate,
              "[triaxial] start_time + consolidation_max_time + max_axial_strain / strain_rate");
  }
  for (const HeapConfig* h : {&s.heap, &s.slump}) {
    if (!h->enabled || h->lift_speed > 0) continue;  // a lift takes as long as the mould is high
    const double after = h->profile_time_after_removal > 0 ? h->profile_time_after_removal
                                                           : h->max_time_after_removal;
    candidate(h->settle_max_time + after, h == &s.heap
                                              ? "[heap] settle_max_time + time after removal"
                                              : "[slump] settle_max_time + time after removal");
  }
  return e;
}

// Steps to reach `end` with time step dt, then dt_after from `switch_time` on (bonds).
double steps_to(double end, double dt, double switch_time, double dt_after) {
  if (dt_after <= 0 || switch_time >= end) return std::ceil(end / dt);
  return std::ceil(switch_time / dt) + std::ceil((end - switch_time) / dt_after);
}

void print_scenario(const Scenario& s) {
  fmt::print("  name '{}', seed {}, gravity [{}, {}, {}] m/s^2, local damping {}\n", s.name, s.seed,
             s.gravity.x(), s.gravity.y(), s.gravity.z(), s.local_damping);
  for (const Material& m : s.materials) {
    fmt::print(
        "  material '{}': density {} kg/m^3, contact_modulus {:g} Pa, stiffness_ratio {}, "
        "friction {:.4g} deg\n",
        m.name, m.density, m.contact_modulus, m.stiffness_ratio, m.friction_angle * 180.0 / M_PI);
  }
  for (const WallConfig& w : s.walls) {
    fmt::print("  wall '{}' ({})\n", w.wall.name, w.material);
  }
  if (s.sample.enabled) {
    fmt::print("  [sample]: {} in a {}, porosity {}, generated at the start of the run\n",
               s.sample.distribution_type, s.sample.container.describe(), s.sample.porosity);
  }
  const StopConfig& stop = s.stop;
  std::string criteria;
  auto add = [&](const std::string& c) { criteria += (criteria.empty() ? "" : ", ") + c; };
  if (stop.max_steps > 0) add(fmt::format("max_steps {}", stop.max_steps));
  if (std::isfinite(stop.max_time)) add(fmt::format("max_time {:g} s", stop.max_time));
  if (stop.kinetic_energy_below > 0) {
    add(fmt::format("kinetic_energy_below {:g} J", stop.kinetic_energy_below));
  }
  if (stop.unbalanced_force_below > 0) {
    add(fmt::format("unbalanced_force_below {:g}", stop.unbalanced_force_below));
  }
  if (s.heap.enabled) add("[heap] at rest");
  if (s.slump.enabled) add("[slump] at rest");
  if (s.compression.enabled) add("[compression] end");
  if (s.triaxial.enabled) add("[triaxial] end");
  fmt::print("  stop: {}\n", criteria);
  fmt::print("  output: history every {} steps, snapshots {}{}{}\n", s.output.history_interval,
             s.output.snapshot_interval > 0
                 ? fmt::format("every {} steps", s.output.snapshot_interval)
                 : std::string("first and last"),
             s.output.particles_vtk || s.output.contacts_vtk ? "" : " (no ParaView files)",
             s.output.plots ? ", plots" : "");
  if (s.bonds.enabled) {
    fmt::print("  bonds: made at t = {:g} s ({}){}\n", s.bonds.create_at_time,
               s.bonds.explicit_parameters ? std::string("explicit parameters")
                                           : "table " + s.bonds.table.filename().string(),
               s.bonds.time_step > 0 ? fmt::format(", time step then {:g} s", s.bonds.time_step)
                                     : std::string());
  }
}

}  // namespace

int check_command(const CheckOptions& options) {
  Scenario scenario;
  try {
    scenario = load_scenario_with_overrides(options.scenario, parse_key_overrides(options.set));
  } catch (const InputError& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 2;
  }
  fmt::print("{}: valid scenario\n", options.scenario.string());
  print_scenario(scenario);

  double dt = scenario.time_step.value_or(0.0);
  if (scenario.sample.enabled) {
    // The grains, and so the critical time step, exist only after the packing; the bond table
    // does not need them.
    if (scenario.bonds.enabled && !scenario.bonds.explicit_parameters) {
      try {
        scaled_bond_table(scenario.bonds);
      } catch (const InputError& e) {
        fmt::print(stderr, "error: {}\n", e.what());
        return 2;
      }
    }
    if (scenario.time_step) {
      fmt::print(
          "  time step {:.4g} s (from the scenario; the critical one is checked against "
          "the packed grains at the start of the run)\n",
          dt);
    } else {
      fmt::print(
          "  time step: {} x the critical time step of the packed grains (known at the "
          "start of the run)\n",
          scenario.time_step_safety);
    }
  } else {
    omp_set_num_threads(1);
    BuiltScenario built;
    try {
      built = build_simulation(scenario);
    } catch (const InputError& e) {
      fmt::print(stderr, "error: {}\n", e.what());
      return 2;
    }
    Simulation& sim = *built.simulation;
    for (const std::string& w : built.warnings) fmt::print(stderr, "warning: {}\n", w);
    try {
      // The run's components find and check their walls as in the run.
      RunLogLines log;  // a check runs no step: nothing is logged
      RunContext context{scenario, built, sim, options.scenario, log};
      make_run_components(context);
    } catch (const InputError& e) {
      fmt::print(stderr, "error: {}: {}\n", options.scenario.string(), e.what());
      return 2;
    }
    dt = built.time_step;
    fmt::print("  {} particles, {} walls, {} clumps\n", sim.particles().size(), sim.walls().size(),
               sim.clumps().size());
    fmt::print("  critical time step {:.4g} s (normal {:.4g} s, tangential {:.4g} s)\n",
               built.critical.value, built.critical.normal, built.critical.tangential);
    fmt::print("  time step {:.4g} s ({}; {:.3f} x critical)\n", dt,
               built.time_step_from_user ? "from the scenario" : "safety x critical",
               dt / built.critical.value);
  }

  const EndEstimate end = estimate_end(scenario);
  double steps = kInfinity;
  std::string why;
  if (dt > 0 && std::isfinite(end.time)) {
    steps = steps_to(end.time, dt, scenario.bonds.create_at_time,
                     scenario.bonds.enabled ? scenario.bonds.time_step : 0.0);
    why = fmt::format("{} = {:g} s", end.reason, end.time);
  }
  if (scenario.stop.max_steps > 0 && scenario.stop.max_steps < steps) {
    steps = static_cast<double>(scenario.stop.max_steps);
    why = "[stop] max_steps";
  }
  if (std::isfinite(steps)) {
    fmt::print("  steps: at most about {:.0f} ({})\n", steps, why);
  } else if (!std::isfinite(end.time) && scenario.stop.max_steps == 0) {
    fmt::print("  steps: not bounded in advance (the run ends on a quiescence criterion)\n");
  } else {
    fmt::print("  steps: known once the time step is (after the packing)\n");
  }
  return 0;
}

}  // namespace micpdem
