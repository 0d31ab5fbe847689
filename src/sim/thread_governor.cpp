#include "sim/thread_governor.hpp"

#include <algorithm>

namespace micpdem {

namespace {

constexpr int kFirstRunWindows = 8;
constexpr int kMaxRunWindows = 64;
// A run window slower than this fraction of the window before it (or of the probe, for the first)
// means the load changed: probe again.
constexpr double kSlowdownToProbe = 0.7;

}  // namespace

ThreadGovernor::ThreadGovernor(int max_threads, double window_seconds)
    : max_threads_(std::max(1, max_threads)),
      window_seconds_(window_seconds),
      threads_(max_threads_) {}

void ThreadGovernor::enter(Phase phase) {
  phase_ = phase;
  threads_ = phase == Phase::kProbeOne ? 1 : phase == Phase::kProbeMany ? max_threads_ : chosen_;
  window_time_ = 0;
  window_steps_ = 0;
}

void ThreadGovernor::record_step(double seconds) {
  ++steps_;
  if (threads_ == 1) ++steps_on_one_thread_;
  if (max_threads_ == 1) return;
  window_time_ += std::max(seconds, 0.0);
  ++window_steps_;
  if (window_time_ < window_seconds_) return;
  end_window(static_cast<double>(window_steps_) / std::max(window_time_, 1e-12));
}

void ThreadGovernor::end_window(double rate) {
  switch (phase_) {
    case Phase::kProbeOne:
    case Phase::kProbeMany: {
      (phase_ == Phase::kProbeOne ? rate_one_ : rate_many_) = rate;
      const bool second = (phase_ == Phase::kProbeOne) != one_first_;
      if (!second) {
        enter(phase_ == Phase::kProbeOne ? Phase::kProbeMany : Phase::kProbeOne);
        return;
      }
      one_first_ = !one_first_;  // the next pair of probes comes in the other order
      const int choice = rate_many_ >= rate_one_ ? max_threads_ : 1;
      const int current = chosen_ == 0 ? max_threads_ : chosen_;
      if (choice != current && !confirming_) {
        // A change needs a second pair of probes (in the other order) that agrees: one noisy
        // window (a stall, a burst of neighbour builds) then costs two probes, not a whole run
        // phase on the slower count.
        confirming_ = true;
        enter(one_first_ ? Phase::kProbeOne : Phase::kProbeMany);
        return;
      }
      // Here the probes agree with the current choice, or a second pair has confirmed a change.
      confirming_ = false;
      run_windows_ =
          choice == chosen_ ? std::min(2 * run_windows_, kMaxRunWindows) : kFirstRunWindows;
      chosen_ = choice;
      windows_left_ = run_windows_;
      reference_rate_ = chosen_ == 1 ? rate_one_ : rate_many_;
      enter(Phase::kRun);
      return;
    }
    case Phase::kRun: {
      // A load change shows as a drop from one window to the next; the slow drift of the work
      // per step (contacts forming while grains settle) does not probe again.
      if (--windows_left_ <= 0 || rate < kSlowdownToProbe * reference_rate_) {
        enter(one_first_ ? Phase::kProbeOne : Phase::kProbeMany);
      } else {
        reference_rate_ = rate;
        enter(Phase::kRun);
      }
      return;
    }
  }
}

}  // namespace micpdem
