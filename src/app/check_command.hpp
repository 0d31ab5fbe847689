#pragma once
#include <filesystem>
#include <string>
#include <vector>

namespace micpdem {

struct CheckOptions {
  std::filesystem::path scenario;
  std::vector<std::string> set;  // --set KEY=VALUE scenario overrides, in order
};

// `micpdem check`: validates a scenario as `micpdem run` would (the scenario, its files, the
// particles and walls it builds, the time step against the critical one, the lab tests' walls;
// not the [sample] packing, which only the run generates) and prints the resolved parameters and
// an estimate of the steps. Writes nothing. Returns 0 (valid) or 2 (one-line error).
int check_command(const CheckOptions& options);

}  // namespace micpdem
