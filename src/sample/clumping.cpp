#include "sample/clumping.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>

#include "sample/sphere_grid.hpp"

namespace micpdem {

ClumpingResult choose_clumps(const std::vector<Vec3>& centers, const std::vector<double>& radii,
                             const ClumpingRequest& request,
                             const std::vector<std::uint32_t>* taken) {
  ClumpingResult result;
  result.requested_fraction = request.fraction;
  const std::size_t n = centers.size();
  if (n == 0 || request.fraction <= 0.0) return result;
  const std::size_t size = static_cast<std::size_t>(request.size);
  const double target = request.fraction * static_cast<double>(n);

  // Touching neighbours of every grain.
  Vec3 lo = centers[0], hi = centers[0];
  double r_max = 0;
  for (std::size_t i = 0; i < n; ++i) {
    lo = lo.cwiseMin(centers[i]);
    hi = hi.cwiseMax(centers[i]);
    r_max = std::max(r_max, radii[i]);
  }
  SphereGrid grid(lo, hi, 2.0 * r_max * (1.0 + request.touching_gap));
  for (std::uint32_t i = 0; i < n; ++i) grid.insert(i, centers[i]);
  auto gap = [&](std::uint32_t i, std::uint32_t j) {
    return (centers[j] - centers[i]).norm() - radii[i] - radii[j];
  };
  auto touching = [&](std::uint32_t i, std::uint32_t j) {
    return gap(i, j) < request.touching_gap * std::min(radii[i], radii[j]);
  };

  // Random visiting order: Fisher-Yates with an unbiased bounded draw (platform independent).
  std::vector<std::uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  std::mt19937_64 rng(request.seed);
  for (std::size_t k = n - 1; k > 0; --k) {
    const std::uint64_t bound = k + 1;
    const std::uint64_t limit = std::numeric_limits<std::uint64_t>::max() -
                                std::numeric_limits<std::uint64_t>::max() % bound;
    std::uint64_t v;
    do {
      v = rng();
    } while (v >= limit);
    std::swap(order[k], order[v % bound]);
  }

  std::vector<std::uint8_t> used(n, 0);
  if (taken) {
    for (std::size_t i = 0; i < n; ++i) used[i] = (*taken)[i] != 0;
  }
  for (const std::uint32_t seed_grain : order) {
    const double clumped = static_cast<double>(result.grains_in_clumps);
    // Add a clump only if that brings the count closer to the target.
    if (std::abs(clumped + static_cast<double>(size) - target) >= std::abs(clumped - target)) break;
    if (used[seed_grain]) continue;
    std::vector<std::uint32_t> group{seed_grain};
    while (group.size() < size) {
      // The nearest free grain touching any member (ties: smaller index).
      std::uint32_t best = 0;
      double best_gap = std::numeric_limits<double>::infinity();
      for (const std::uint32_t m : group) {
        grid.for_each_near(centers[m], [&](std::uint32_t j) {
          if (used[j] || std::find(group.begin(), group.end(), j) != group.end()) return;
          if (!touching(m, j)) return;
          const double g = gap(m, j);
          if (g < best_gap || (g == best_gap && j < best)) {
            best_gap = g;
            best = j;
          }
        });
      }
      if (!std::isfinite(best_gap)) break;
      group.push_back(best);
    }
    if (group.size() < size) continue;  // not enough free neighbours: try the next grain
    for (const std::uint32_t m : group) used[m] = 1;
    result.grains_in_clumps += size;
    result.groups.push_back(std::move(group));
  }
  result.achieved_fraction = static_cast<double>(result.grains_in_clumps) / static_cast<double>(n);
  return result;
}

}  // namespace micpdem
