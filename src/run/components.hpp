#pragma once
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "run/run_component.hpp"
#include "run/run_log.hpp"

namespace micpdem {

struct Scenario;
struct BuiltScenario;

// What a component's factory may read: the scenario as loaded, the simulation built from it.
struct RunContext {
  const Scenario& scenario;
  BuiltScenario& built;
  Simulation& sim;
  std::filesystem::path scenario_file;  // for messages
  RunLog& log;                          // where the components' lines go
};

// The registry: one row per scenario table that acts during a run, in the order the run loop
// calls them. To add a lab test: (1) its config in Scenario and its section reader in
// src/io/scenario/; (2) a RunComponent (a LoadingTest if it loads the sample, so that damage
// maps follow it) and one row in component_registry() in components.cpp.
struct ComponentEntry {
  const char* table;  // the scenario table, e.g. "triaxial"
  bool (*enabled)(const RunContext&);
  // Throws InputError (e.g. a lab test's wall names); `loading`: the loading tests made so far.
  std::unique_ptr<RunComponent> (*make)(RunContext&, const std::vector<LoadingTest*>& loading);
  std::vector<const char*> excludes;  // tables it cannot run with
};
const std::vector<ComponentEntry>& component_registry();

// The enabled components, in registry order. Throws InputError from a factory, or when two
// tables that exclude each other are both enabled.
std::vector<std::unique_ptr<RunComponent>> make_run_components(RunContext& context);

}  // namespace micpdem
