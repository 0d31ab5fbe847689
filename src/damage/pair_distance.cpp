#include "damage/pair_distance.hpp"

#include <algorithm>
#include <limits>

#include "damage/grain_strain.hpp"

namespace micpdem {

std::vector<ReferencePair> reference_pairs(
    const std::vector<Vec3>& reference, const std::vector<double>& radius,
    const std::vector<std::pair<std::uint32_t, std::uint32_t>>& bonded) {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> bonded_sorted;
  for (auto [a, b] : bonded) bonded_sorted.emplace_back(std::min(a, b), std::max(a, b));
  std::sort(bonded_sorted.begin(), bonded_sorted.end());
  bonded_sorted.erase(std::unique(bonded_sorted.begin(), bonded_sorted.end()), bonded_sorted.end());
  std::vector<std::pair<std::uint32_t, std::uint32_t>> all = pairs_within(reference, radius, 1.0);
  all.insert(all.end(), bonded_sorted.begin(), bonded_sorted.end());
  std::sort(all.begin(), all.end());
  all.erase(std::unique(all.begin(), all.end()), all.end());
  std::vector<ReferencePair> out;
  out.reserve(all.size());
  for (const auto& [a, b] : all) {
    ReferencePair p;
    p.grain_1 = a;
    p.grain_2 = b;
    p.initial_distance = (reference[b] - reference[a]).norm();
    p.bonded = std::binary_search(bonded_sorted.begin(), bonded_sorted.end(), std::pair{a, b});
    out.push_back(p);
  }
  return out;
}

double mean_initial_distance(const std::vector<ReferencePair>& pairs) {
  if (pairs.empty()) return 0;
  double sum = 0;
  for (const ReferencePair& p : pairs) sum += p.initial_distance;
  return sum / static_cast<double>(pairs.size());
}

std::vector<double> relative_distance_change(const std::vector<ReferencePair>& pairs,
                                             const std::vector<Vec3>& current) {
  std::vector<double> out(pairs.size());
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    const ReferencePair& p = pairs[k];
    const double d = (current[p.grain_2] - current[p.grain_1]).norm();
    out[k] = p.initial_distance > 0 ? d / p.initial_distance - 1.0 : 0.0;
  }
  return out;
}

std::vector<std::uint8_t> separated_pairs(const std::vector<ReferencePair>& pairs,
                                          const std::vector<Vec3>& current, double threshold) {
  std::vector<std::uint8_t> out(pairs.size());
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    const ReferencePair& p = pairs[k];
    const double d = (current[p.grain_2] - current[p.grain_1]).norm();
    out[k] = d - p.initial_distance > threshold ? 1 : 0;
  }
  return out;
}

std::vector<double> grain_max_distance_change(std::size_t grains,
                                              const std::vector<ReferencePair>& pairs,
                                              const std::vector<double>& change) {
  std::vector<double> out(grains, std::numeric_limits<double>::quiet_NaN());
  std::vector<std::uint8_t> seen(grains, 0);
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    for (const std::uint32_t g : {pairs[k].grain_1, pairs[k].grain_2}) {
      out[g] = seen[g] ? std::max(out[g], change[k]) : change[k];
      seen[g] = 1;
    }
  }
  return out;
}

}  // namespace micpdem
