#pragma once
#include <fmt/format.h>

#include <filesystem>
#include <optional>

#include "core/error.hpp"
#include "core/process.hpp"

namespace micpdem {

// For the commands that run micpdem children (sweep, calibrate): --jobs checked and
// --threads-per-job resolved (throws InputError: exit code 2).
inline int checked_threads_per_job(int jobs, int threads_per_job) {
  if (jobs < 1) throw InputError(fmt::format("--jobs {}: must be an integer >= 1", jobs));
  return choose_threads_per_job(jobs, threads_per_job);
}

// This program's path for the children, and the --out folder made. nullopt when both are there,
// else the exit code after a one-line error (1: no path to this program, 2: --out not creatable).
inline std::optional<int> prepare_child_runs(const std::filesystem::path& out,
                                             std::filesystem::path& self) {
  try {
    self = own_executable();
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 1;
  }
  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  if (ec) {
    fmt::print(stderr, "error: --out {}: cannot create the folder: {}\n", out.string(),
               ec.message());
    return 2;
  }
  return std::nullopt;
}

}  // namespace micpdem
