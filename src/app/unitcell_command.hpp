#pragma once
#include <filesystem>

namespace micpdem {

struct UnitCellOptions {
  std::filesystem::path config;
  std::filesystem::path out;
  int threads = 1;
  bool quiet = false;
};

// `micpdem unitcell`: bond parameters from the finite-element unit cell. Returns the exit code
// (0 ok, 1 failed while computing, 2 bad input).
int unitcell_command(const UnitCellOptions& options);

}  // namespace micpdem
