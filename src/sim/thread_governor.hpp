#pragma once
#include <cstdint>

namespace micpdem {

// Chooses, step by step, between the requested thread count and one thread. A multi-threaded
// step waits at its barriers for the slowest thread; when other processes hold the cores, a
// thread is often descheduled in the middle of its share, and two threads can then be much
// slower than one. Results do not depend on the thread count, so the governor may switch freely:
// it times a window (about window_seconds) on one thread and one on `max_threads`, runs on the
// faster for a while (8 windows, doubling up to 64 while the choice stays the same), and probes
// again at once when a window is much slower than the window before it (a load change; the slow
// drift of the work per step does not count). A change of thread count needs two pairs of probes
// that agree, so that one noisy window does not send a run to the slower count for a run phase.
//
// Pure bookkeeping (no clock, no OpenMP): the caller sets threads() before each step and reports
// the step's wall time, which keeps it testable with made-up times.
class ThreadGovernor {
 public:
  explicit ThreadGovernor(int max_threads, double window_seconds = 0.2);

  int threads() const { return threads_; }  // for the next step
  void record_step(double seconds);

  std::uint64_t steps_on_one_thread() const { return steps_on_one_thread_; }
  std::uint64_t steps() const { return steps_; }

 private:
  enum class Phase { kProbeOne, kProbeMany, kRun };
  void end_window(double rate);
  void enter(Phase phase);

  int max_threads_;
  double window_seconds_;
  Phase phase_ = Phase::kProbeMany;
  bool one_first_ = false;  // which probe comes first this cycle (alternates)
  int threads_;
  double window_time_ = 0;
  std::uint64_t window_steps_ = 0;
  double rate_one_ = 0, rate_many_ = 0;  // steps per second in the latest probes
  double reference_rate_ = 0;            // the previous window's rate, in a run phase
  bool confirming_ = false;              // a second pair of probes checks a change of choice
  int chosen_ = 0;                       // thread count chosen by the latest probes
  int run_windows_ = 0;                  // length of the current run phase
  int windows_left_ = 0;
  std::uint64_t steps_ = 0, steps_on_one_thread_ = 0;
};

}  // namespace micpdem
