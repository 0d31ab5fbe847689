#pragma once
#include <algorithm>
#include <cstddef>
#include <vector>

#include "core/types.hpp"

namespace micpdem {

class StateArchive;

// A vector quantity given at increasing times, linear in between and held at the end values
// outside [first time, last time]: a prescribed velocity or angular velocity.
class VectorPath {
 public:
  VectorPath() = default;
  // `times` strictly increasing and as many as `values` (checked by the scenario reader).
  VectorPath(std::vector<double> times, std::vector<Vec3> values)
      : times_(std::move(times)), values_(std::move(values)) {}
  bool empty() const { return times_.empty(); }
  const std::vector<double>& times() const { return times_; }
  const std::vector<Vec3>& values() const { return values_; }
  void checkpoint(StateArchive& archive);  // io/checkpoint.cpp

  Vec3 at(double t) const {
    if (t <= times_.front()) return values_.front();
    if (t >= times_.back()) return values_.back();
    const auto upper = std::upper_bound(times_.begin(), times_.end(), t);
    const std::size_t k = static_cast<std::size_t>(upper - times_.begin());
    const double s = (t - times_[k - 1]) / (times_[k] - times_[k - 1]);
    return values_[k - 1] + s * (values_[k] - values_[k - 1]);
  }

 private:
  std::vector<double> times_;
  std::vector<Vec3> values_;
};

}  // namespace micpdem
