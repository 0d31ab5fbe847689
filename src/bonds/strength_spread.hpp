#pragma once
#include <cmath>
#include <cstdint>

#include "core/types.hpp"

namespace micpdem {

// Bond-to-bond spread of strength (docs/bonds.md "Spread of bond strengths"): calcite bridges
// differ in size, so cemented contacts at one level do not all fail at the same load. Each bond's
// strengths (a_n, a_s and the moment strengths) are the table's times a factor drawn from a
// Weibull distribution with modulus m and mean 1; stiffnesses are not spread, so weak bonds break
// first and the response turns non-linear before the peak.
//
// The factor depends on the seed and the unordered pair only, not on the order in which bonds
// are made, so it is the same at any thread count and after a restart.
inline std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

// Uniform in (0, 1) for the pair {a, b}: the same for (a, b) and (b, a).
inline double pair_uniform(std::uint64_t seed, ParticleId a, ParticleId b) {
  const std::uint64_t lo = a < b ? a : b;
  const std::uint64_t hi = a < b ? b : a;
  const std::uint64_t h = splitmix64(splitmix64(seed ^ 0xd1b54a32d192ed03ULL) ^ (lo << 32 | hi));
  return (static_cast<double>(h >> 11) + 0.5) * 0x1.0p-53;  // never 0 or 1
}

// Weibull(m) factor with mean 1: (-ln(1 - u))^(1/m) / Gamma(1 + 1/m).
inline double weibull_strength_factor(double uniform, double weibull_modulus) {
  return std::pow(-std::log1p(-uniform), 1.0 / weibull_modulus) /
         std::tgamma(1.0 + 1.0 / weibull_modulus);
}

inline double bond_strength_factor(std::uint64_t seed, ParticleId a, ParticleId b,
                                   double weibull_modulus) {
  return weibull_strength_factor(pair_uniform(seed, a, b), weibull_modulus);
}

}  // namespace micpdem
