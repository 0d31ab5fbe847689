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

}  // namespace
}  // namespace micpdem
