#include "sim/thread_governor.hpp"

#include <gtest/gtest.h>

namespace micpdem {
namespace {

// Feeds `steps` steps that take `seconds_on_one` on one thread and `seconds_on_many` otherwise.
void run(ThreadGovernor& g, int steps, double seconds_on_one, double seconds_on_many) {
  for (int s = 0; s < steps; ++s)
    g.record_step(g.threads() == 1 ? seconds_on_one : seconds_on_many);
}

TEST(ThreadGovernor, OneThreadNeverProbes) {
  ThreadGovernor g(1, 0.1);
  run(g, 1000, 0.01, 0.01);
  EXPECT_EQ(g.threads(), 1);
}

TEST(ThreadGovernor, KeepsManyThreadsWhenFaster) {
  ThreadGovernor g(2, 0.1);
  EXPECT_EQ(g.threads(), 2);
  run(g, 100000, 0.002, 0.001);  // 100 s of steps
  EXPECT_EQ(g.threads(), 2);
  // Only the probes ran on one thread: a small share once the run phases have grown.
  EXPECT_GT(g.steps_on_one_thread(), 0u);
  EXPECT_LT(static_cast<double>(g.steps_on_one_thread()) / static_cast<double>(g.steps()), 0.05);
}

TEST(ThreadGovernor, FallsBackToOneThreadWhenFaster) {
  ThreadGovernor g(2, 0.1);
  run(g, 20000, 0.001, 0.005);  // a busy machine: two threads five times slower
  EXPECT_EQ(g.threads(), 1);
  EXPECT_GT(static_cast<double>(g.steps_on_one_thread()) / static_cast<double>(g.steps()), 0.8);
}

TEST(ThreadGovernor, ProbesAgainWhenTheLoadChanges) {
  ThreadGovernor g(2, 0.1);
  run(g, 50000, 0.002, 0.001);
  ASSERT_EQ(g.threads(), 2);
  // Another process takes a core: the slow run window triggers a probe at once, and within a
  // couple of windows the governor is on one thread.
  run(g, 300, 0.002, 0.02);
  EXPECT_EQ(g.threads(), 1);
}

TEST(ThreadGovernor, OneNoisyProbeDoesNotSwitch) {
  ThreadGovernor g(2, 0.1);
  // Two threads 1.3x faster, but the first probe (on two threads) has a 50 ms stall, so it looks
  // slower than the one-thread probe. A second pair of probes must agree before a switch: the
  // run stays on two threads, and only probes of 77 steps ran on one thread (4 in these 3 s:
  // the first pair, its check, two scheduled ones), not a run phase of 8 windows (847 steps).
  ASSERT_EQ(g.threads(), 2);
  g.record_step(0.001 + 0.05);
  run(g, 3000, 0.0013, 0.001);
  EXPECT_EQ(g.threads(), 2);
  EXPECT_LT(g.steps_on_one_thread(), 400u);
}

TEST(ThreadGovernor, SlowDriftOfTheWorkDoesNotProbeAgain) {
  ThreadGovernor g(2, 0.1);
  // The work per step grows by 4 % per window of 0.1 s for 6 s, 10x (contacts forming as grains
  // settle): no window is 30 % slower than the one before it, so only the scheduled probes run
  // on one thread (comparing each window with the probe instead probed 8 times in these 20 s).
  int probes = 0, threads = g.threads();
  double seconds = 0.0005, elapsed = 0;
  while (elapsed < 20) {
    if (g.threads() != threads && g.threads() == 1) ++probes;
    threads = g.threads();
    const double step = g.threads() == 1 ? 2 * seconds : seconds;
    g.record_step(step);
    elapsed += step;
    if (elapsed < 6) seconds *= 1.0 + 0.04 * step / 0.1;
  }
  EXPECT_EQ(g.threads(), 2);
  EXPECT_LE(probes, 5);  // run phases of 8, 16, 32, 64, 64 windows
}

}  // namespace
}  // namespace micpdem
