// [compression] peak = "quasi_static": rows where the platen and the sample disagree (seating on
// the top grains, dynamic bursts) or the inertial number is high do not count for the peak.
#include <gtest/gtest.h>

#include "lab/compression.hpp"

namespace micpdem {
namespace {

CompressionRecord row(double stress, double love_weber, double inertial) {
  CompressionRecord r;
  r.axial_stress = stress;
  r.love_weber_zz = love_weber;
  r.inertial_number = inertial;
  return r;
}

TEST(QuasiStaticPeak, SeatingAndBurstsAreLeftOut) {
  EXPECT_TRUE(is_quasi_static_row(row(1e6, 1.1e6, 5e-4), 0.2, 1e-3));
  EXPECT_TRUE(is_quasi_static_row(row(1e6, 0.8e6, 1e-3), 0.2, 1e-3));  // on the bounds
  // Seating: the platen meets a few top grains, the sample as a whole carries nothing yet.
  EXPECT_FALSE(is_quasi_static_row(row(453.0, 10.0, 1e-4), 0.2, 1e-3));
  // A burst: the platen stress jumps while the sample's stress lags.
  EXPECT_FALSE(is_quasi_static_row(row(2e6, 1.2e6, 5e-4), 0.2, 1e-3));
  // Too fast, or no load at all.
  EXPECT_FALSE(is_quasi_static_row(row(1e6, 1e6, 2e-3), 0.2, 1e-3));
  EXPECT_FALSE(is_quasi_static_row(row(0.0, 0.0, 0.0), 0.2, 1e-3));
  EXPECT_FALSE(is_quasi_static_row(row(-1e3, -1e3, 0.0), 0.2, 1e-3));
}

}  // namespace
}  // namespace micpdem
