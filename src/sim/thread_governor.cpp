#include "sim/thread_governor.hpp"

#include <algorithm>

namespace micpdem {

namespace {

constexpr int kFirstRunWindows = 8;
constexpr int kMaxRunWindows = 64;
// A run window slower than this fraction of its probe means the load changed: probe again.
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
      const int choice = rate_many_ >= rate_one_ ? max_threads_ : 1;
      run_windows_ =
          choice == chosen_ ? std::min(2 * run_windows_, kMaxRunWindows) : kFirstRunWindows;
      chosen_ = choice;
      windows_left_ = run_windows_;
      one_first_ = !one_first_;
      enter(Phase::kRun);
      return;
    }
    case Phase::kRun: {
      const double probe_rate = chosen_ == 1 ? rate_one_ : rate_many_;
      if (--windows_left_ <= 0 || rate < kSlowdownToProbe * probe_rate) {
        enter(one_first_ ? Phase::kProbeOne : Phase::kProbeMany);
      } else {
        enter(Phase::kRun);
      }
      return;
    }
  }
}

}  // namespace micpdem
