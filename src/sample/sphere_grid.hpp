#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "core/types.hpp"

namespace micpdem {

// A uniform hash grid over a box for incremental sphere insertion and pair queries in sample
// generation (the engine's NeighborList needs a ParticleStore and is rebuilt, not grown).
class SphereGrid {
 public:
  SphereGrid(const Vec3& lower, const Vec3& upper, double cell_size) : lower_(lower) {
    cell_ = std::max(cell_size, 1e-12);
    for (int c = 0; c < 3; ++c) {
      n_[c] = std::max(1, static_cast<int>(std::ceil((upper[c] - lower[c]) / cell_)));
    }
    cells_.resize(static_cast<std::size_t>(n_[0]) * n_[1] * n_[2]);
  }
  void insert(std::uint32_t index, const Vec3& x) { cells_[cell_of(x)].push_back(index); }
  // Calls f(index) for every stored sphere in the 27 cells around x (candidates within one cell
  // size of x's cell).
  template <typename F>
  void for_each_near(const Vec3& x, F&& f) const {
    int c[3];
    for (int d = 0; d < 3; ++d) c[d] = clamp_cell(x[d], d);
    for (int z = std::max(c[2] - 1, 0); z <= std::min(c[2] + 1, n_[2] - 1); ++z)
      for (int y = std::max(c[1] - 1, 0); y <= std::min(c[1] + 1, n_[1] - 1); ++y)
        for (int xx = std::max(c[0] - 1, 0); xx <= std::min(c[0] + 1, n_[0] - 1); ++xx)
          for (std::uint32_t k : cells_[(static_cast<std::size_t>(z) * n_[1] + y) * n_[0] + xx])
            f(k);
  }

 private:
  int clamp_cell(double v, int d) const {
    return std::clamp(static_cast<int>(std::floor((v - lower_[d]) / cell_)), 0, n_[d] - 1);
  }
  std::size_t cell_of(const Vec3& x) const {
    return (static_cast<std::size_t>(clamp_cell(x[2], 2)) * n_[1] + clamp_cell(x[1], 1)) * n_[0] +
           clamp_cell(x[0], 0);
  }
  Vec3 lower_;
  double cell_ = 1;
  int n_[3] = {1, 1, 1};
  std::vector<std::vector<std::uint32_t>> cells_;
};

// 53-bit uniform double in [0, 1) from the raw output of a 64-bit engine (the same on every
// standard library, unlike std::uniform_real_distribution).
template <typename Engine>
double uniform_01(Engine& rng) {
  return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

}  // namespace micpdem
