#pragma once
#include <cstddef>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace micpdem {

class RunLog;
class Simulation;
class StateArchive;
class VtkWriter;

// Where a component stands, for the progress line: a phase ("consolidating", "shearing") and the
// fraction of its target done (NaN while it has none, e.g. a heap settling to rest).
struct ComponentProgress {
  std::string phase;
  double fraction = std::numeric_limits<double>::quiet_NaN();
};

// Everything that acts during a run besides the engine's step: bond creation, a lab test, damage
// (the registry in run/components.hpp lists them). The run loop calls before_step() of every
// component, steps, then after_step() of every component in order; a component that is done
// returns the run's stop reason. finish() writes the result files and the summary block once,
// also after a failed run.
class RunComponent {
 public:
  virtual ~RunComponent() = default;
  virtual std::string name() const = 0;  // the scenario table it comes from
  // Once, when the run loop is set up: its set-up in one line, if any.
  virtual void log_setup(RunLog&) const {}
  // Once, after the ParaView writer exists: arrays and collections added to its snapshots.
  virtual void attach_outputs(VtkWriter&) {}
  virtual void before_step(Simulation&) {}
  virtual std::optional<std::string> after_step(Simulation&) { return std::nullopt; }
  // At every snapshot: files that grow during the run and are rewritten whole.
  virtual void snapshot(const Simulation&, const std::filesystem::path& /*folder*/) const {}
  virtual void finish(const Simulation& sim, const std::filesystem::path& folder,
                      nlohmann::json& summary, std::vector<std::string>& warnings) = 0;
  // Every member that changes during the run, for checkpoints (io/checkpoint.hpp).
  virtual void checkpoint(StateArchive& archive) = 0;
  virtual std::optional<ComponentProgress> progress() const { return std::nullopt; }
};

// The latest recorded point of a loading test, as damage maps read it.
struct LoadPoint {
  std::size_t rows = 0;  // records so far (a new one: a new point)
  double load = 0;       // Pa
  double strain = 0;     // axial
};

// A lab test that loads the sample (UCS, triaxial): damage maps follow its load.
class LoadingTest : public RunComponent {
 public:
  virtual std::string load_name() const = 0;  // the load's label with its unit
  virtual std::optional<LoadPoint> latest_load() const = 0;
};

}  // namespace micpdem
