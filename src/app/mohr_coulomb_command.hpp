#pragma once
#include <filesystem>
#include <vector>

namespace micpdem {

struct MohrCoulombOptions {
  std::vector<std::filesystem::path> folders;       // result folders of triaxial runs
  std::filesystem::path out = "mohr_coulomb.json";  // the Mohr-circle plot goes next to it
};

// `micpdem mohr-coulomb` (docs/mohr-coulomb.md): cohesion and friction angle from the peaks of
// several triaxial tests. Returns 0, or 2 on bad input (one line naming the folder and key).
int mohr_coulomb_command(const MohrCoulombOptions& options);

}  // namespace micpdem
