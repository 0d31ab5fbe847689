#pragma once
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace micpdem {

struct RunOptions {
  std::filesystem::path scenario;
  std::filesystem::path out;
  int threads = 1;
  std::optional<std::uint64_t> max_steps;  // overrides [stop] max_steps
  bool quiet = false;
  bool oversubscribe = false;  // allow more threads than hardware threads
  bool fixed_threads = false;  // every step on `threads` (no fallback to one on a busy machine)
  bool overwrite = false;      // delete a previous run's results in `out` first
  std::vector<std::string> set;  // --set KEY=VALUE scenario overrides, in order
  bool resume = false;           // continue from out/checkpoint.bin
};

// `micpdem run`: returns the process exit code (0 ok, 1 failed during the run, 2 bad input).
int run_command(const RunOptions& options);

}  // namespace micpdem
