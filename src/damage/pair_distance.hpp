#pragma once
#include <cstdint>
#include <utility>
#include <vector>

#include "core/types.hpp"

namespace micpdem {

// A pair of grains (indices, e.g. particle ids) that was bonded or touching in the reference
// state, with its centre distance then.
struct ReferencePair {
  std::uint32_t grain_1 = 0, grain_2 = 0;
  double initial_distance = 0;  // m
  bool bonded = false;
};

// The bonded pairs plus every pair touching in the reference state (centre distance at most
// r_1 + r_2), sorted by (grain_1, grain_2), grain_1 < grain_2.
std::vector<ReferencePair> reference_pairs(
    const std::vector<Vec3>& reference, const std::vector<double>& radius,
    const std::vector<std::pair<std::uint32_t, std::uint32_t>>& bonded);

double mean_initial_distance(const std::vector<ReferencePair>& pairs);

// (d - d0) / d0 of every pair: the inter-grain distance relative to its initial value, minus 1.
std::vector<double> relative_distance_change(const std::vector<ReferencePair>& pairs,
                                             const std::vector<Vec3>& current);

// A pair is separated (a crack) once its centre distance has grown by more than `threshold` (m).
std::vector<std::uint8_t> separated_pairs(const std::vector<ReferencePair>& pairs,
                                          const std::vector<Vec3>& current, double threshold);

// Per grain, the largest relative distance change of its reference pairs (NaN for a grain without
// any, so that maps leave it out): where a crack passes next to a grain, its largest opening shows.
std::vector<double> grain_max_distance_change(std::size_t grains,
                                              const std::vector<ReferencePair>& pairs,
                                              const std::vector<double>& change);

}  // namespace micpdem
