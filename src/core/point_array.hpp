#pragma once
#include <string>
#include <vector>

namespace micpdem {

// Extra per-particle data for particles_NNNNNN.vtu (id order, `components` values per particle),
// e.g. the damage analysis's strain (io/output.hpp writes it).
struct PointArray {
  std::string name;
  int components = 1;
  std::vector<double> values;
};

}  // namespace micpdem
