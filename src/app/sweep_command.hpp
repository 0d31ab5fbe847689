#pragma once
#include <cstdint>
#include <filesystem>
#include <optional>

namespace micpdem {

struct SweepOptions {
  std::filesystem::path scenario;  // a scenario with a [sweep] table
  std::filesystem::path out;       // receives case_NNN/ folders, sweep.csv, sweep.json, plot
  int jobs = 1;                    // cases run at once (child processes)
  int threads_per_job = 0;         // OpenMP threads of each case; 0: hardware / jobs
  std::optional<std::uint64_t> max_steps;  // passed to every case (micpdem run --max-steps)
  // Keep each case of an earlier run in --out that completed with this micpdem build from the
  // same case scenario; run only the others (a sweep cut short goes on where it stopped).
  bool resume = false;
};

// `micpdem sweep` (docs/sweep.md). Returns the exit code: 0 when every case completed, 1 when a
// case failed (the others still run and are collected), 2 on bad input (nothing written).
int sweep_command(const SweepOptions& options);

}  // namespace micpdem
