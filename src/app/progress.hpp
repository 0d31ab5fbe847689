#pragma once
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <optional>

#include "run/run_component.hpp"

namespace micpdem {

// A progress line on stderr: a live bar on a terminal, plain periodic lines otherwise (logs, CI).
class Progress {
 public:
  Progress(bool enabled, std::uint64_t max_steps, double max_time);
  void update(std::uint64_t step, double time, bool force = false);
  // What the lab test says: its phase is shown and its fraction done, when larger than the
  // steps' or the time's, gives the bar and the ETA.
  void set_component(std::optional<ComponentProgress> component) { component_ = std::move(component); }
  void finish(std::uint64_t step, double time);

 private:
  double fraction(std::uint64_t step, double time) const;
  bool enabled_;
  bool terminal_;
  std::uint64_t max_steps_;
  double max_time_;
  std::chrono::steady_clock::time_point start_, last_;
  double last_fraction_printed_ = -1;
  std::optional<ComponentProgress> component_;
};

}  // namespace micpdem
