#pragma once
#include <cstdint>
#include <vector>

#include "core/types.hpp"

namespace micpdem {

// Random clumping of a packing (model-spec section 3): chosen grains are glued to their touching
// neighbours into rigid dyads or triads, no grain in two clumps.
struct ClumpingRequest {
  double fraction = 0;  // of all grains, to end up in clumps (0..1)
  int size = 3;         // 2: dyads, 3: triads
  // Two grains touch when their gap is below this fraction of the smaller radius.
  double touching_gap = 0.05;
  std::uint64_t seed = 1;
};

struct ClumpingResult {
  std::vector<std::vector<std::uint32_t>> groups;  // indices into the packing, each of `size`
  std::size_t grains_in_clumps = 0;
  double achieved_fraction = 0;
  double requested_fraction = 0;
};

// Visits the grains in a random order (seeded, platform independent); each unclumped grain with
// enough unclumped touching neighbours becomes a clump with the nearest of them (a triad: the
// grain, its nearest free neighbour, then the nearest free grain touching either). Stops when one
// more clump would move the clumped count further from fraction * N than it is: the result is
// within half a clump of the request unless the packing runs out of free touching grains (then
// achieved_fraction says how far it got).
// `taken` (optional, per grain): grains already in a clump (e.g. template clumps), never chosen.
ClumpingResult choose_clumps(const std::vector<Vec3>& centers, const std::vector<double>& radii,
                             const ClumpingRequest& request,
                             const std::vector<std::uint32_t>* taken = nullptr);

}  // namespace micpdem
