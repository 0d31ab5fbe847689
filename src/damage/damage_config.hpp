#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace micpdem {

// [damage]: crack and strain maps at load levels, failure-mode metrics (docs/damage.md).
struct DamageConfig {
  bool enabled = false;
  std::vector<double> levels = {0.10, 0.20, 0.50, 0.75, 1.00};  // fractions of the peak load
  enum class Branch { kBefore, kAfter, kBoth };
  Branch branch = Branch::kBefore;  // rising branch, post-peak branch, or both
  // A reference pair is separated (a crack) once its centre distance has grown by more than this
  // fraction of the mean initial inter-grain distance.
  double separation_fraction = 0.05;
  // Strain neighbourhood: grains whose reference centre distance is at most this factor times
  // the sum of the radii.
  double strain_neighbour_factor = 1.5;
  double map_cell_size = 0;  // m, cell of the surface maps; 0: 1.5 mean grain diameters
  std::uint64_t snapshot_every_rows = 1;  // positions kept every this many rows of the lab test
  bool images = true;                     // PNGs via gnuplot (skipped with a warning without it)
};

}  // namespace micpdem
