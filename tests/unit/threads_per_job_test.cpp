#include <gtest/gtest.h>

#include "core/error.hpp"
#include "core/process.hpp"

namespace micpdem {
namespace {

TEST(ThreadsPerJob, DefaultSharesTheHardwareThreads) {
  const int hardware = available_hardware_threads();
  EXPECT_EQ(choose_threads_per_job(1, 0), hardware);
  EXPECT_EQ(choose_threads_per_job(hardware, 0), 1);
  EXPECT_EQ(choose_threads_per_job(hardware + 3, 0), 1);  // never below one
}

TEST(ThreadsPerJob, RefusesMultiThreadedJobsBeyondTheCores) {
  const int hardware = available_hardware_threads();
  EXPECT_THROW(choose_threads_per_job(1, hardware + 1), InputError);
  EXPECT_THROW(choose_threads_per_job(2, hardware), InputError);
  EXPECT_THROW(choose_threads_per_job(1, -1), InputError);
  // Single-threaded jobs beyond the cores take turns: allowed.
  EXPECT_EQ(choose_threads_per_job(hardware + 3, 1), 1);
  EXPECT_EQ(choose_threads_per_job(1, hardware), hardware);
}

}  // namespace
}  // namespace micpdem
