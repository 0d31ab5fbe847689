#include "damage/grain_strain.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <unordered_map>

namespace micpdem {

std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs_within(const std::vector<Vec3>& position,
                                                                  const std::vector<double>& radius,
                                                                  double factor) {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
  const std::size_t n = position.size();
  if (n < 2) return pairs;
  double max_radius = 0;
  Vec3 low = position[0], high = position[0];
  for (std::size_t i = 0; i < n; ++i) {
    max_radius = std::max(max_radius, radius[i]);
    low = low.cwiseMin(position[i]);
    high = high.cwiseMax(position[i]);
  }
  // A cell no smaller than the longest reach, so that partners sit in the 27 cells around.
  double cell = std::max(2.0 * factor * max_radius, 1e-12);
  const Vec3 extent = high - low;
  // Escaped grains must not blow up the grid: grow the cell until at most ~8 cells per grain.
  while ((std::floor(extent.x() / cell) + 1) * (std::floor(extent.y() / cell) + 1) *
             (std::floor(extent.z() / cell) + 1) >
         8.0 * static_cast<double>(n) + 27.0) {
    cell *= 1.5;
  }
  auto key = [&](const Vec3& x) {
    const Vec3 c = ((x - low) / cell).array().floor();
    return std::array<std::int64_t, 3>{static_cast<std::int64_t>(c.x()),
                                       static_cast<std::int64_t>(c.y()),
                                       static_cast<std::int64_t>(c.z())};
  };
  auto pack = [](std::int64_t a, std::int64_t b, std::int64_t c) {
    return (a * 1000003 + b) * 1000033 + c;
  };
  std::unordered_map<std::int64_t, std::vector<std::uint32_t>> cells;
  for (std::size_t i = 0; i < n; ++i) {
    const auto k = key(position[i]);
    cells[pack(k[0], k[1], k[2])].push_back(static_cast<std::uint32_t>(i));
  }
  for (std::size_t i = 0; i < n; ++i) {
    const auto k = key(position[i]);
    for (std::int64_t a = -1; a <= 1; ++a) {
      for (std::int64_t b = -1; b <= 1; ++b) {
        for (std::int64_t c = -1; c <= 1; ++c) {
          const auto it = cells.find(pack(k[0] + a, k[1] + b, k[2] + c));
          if (it == cells.end()) continue;
          for (const std::uint32_t j : it->second) {
            if (j <= i) continue;
            const double reach = factor * (radius[i] + radius[j]);
            if ((position[j] - position[i]).squaredNorm() <= reach * reach) {
              pairs.emplace_back(static_cast<std::uint32_t>(i), j);
            }
          }
        }
      }
    }
  }
  std::sort(pairs.begin(), pairs.end());
  return pairs;
}

Neighbourhood make_neighbourhood(
    std::size_t grains, const std::vector<std::pair<std::uint32_t, std::uint32_t>>& pairs) {
  Neighbourhood h;
  h.start.assign(grains + 1, 0);
  for (const auto& [i, j] : pairs) {
    ++h.start[i + 1];
    ++h.start[j + 1];
  }
  for (std::size_t i = 0; i < grains; ++i) h.start[i + 1] += h.start[i];
  h.list.resize(h.start[grains]);
  std::vector<std::uint32_t> fill(h.start.begin(), h.start.end() - 1);
  for (const auto& [i, j] : pairs) {
    h.list[fill[i]++] = j;
    h.list[fill[j]++] = i;
  }
  return h;
}

std::vector<GrainStrain> grain_strains(const std::vector<Vec3>& reference,
                                       const std::vector<Vec3>& current,
                                       const Neighbourhood& neighbours) {
  const std::size_t n = neighbours.grains();
  std::vector<GrainStrain> out(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t begin = neighbours.start[i], end = neighbours.start[i + 1];
    if (end - begin < 3) continue;
    Mat3 reference_moment = Mat3::Zero();  // sum dX dX^T
    Mat3 mixed_moment = Mat3::Zero();      // sum dx dX^T
    double reference_length = 0;
    for (std::uint32_t e = begin; e < end; ++e) {
      const std::uint32_t j = neighbours.list[e];
      const Vec3 dX = reference[j] - reference[i];
      const Vec3 dx = current[j] - current[i];
      reference_moment += dX * dX.transpose();
      mixed_moment += dx * dX.transpose();
      reference_length += dX.squaredNorm();
    }
    // Neighbours in (nearly) one plane or line leave F undetermined along the missing direction.
    const Eigen::SelfAdjointEigenSolver<Mat3> spread(reference_moment, Eigen::EigenvaluesOnly);
    if (spread.eigenvalues()(0) <= 1e-6 * spread.eigenvalues()(2)) continue;
    GrainStrain& g = out[i];
    g.valid = true;
    g.deformation_gradient = mixed_moment * reference_moment.inverse();
    g.green_lagrange =
        0.5 * (g.deformation_gradient.transpose() * g.deformation_gradient - Mat3::Identity());
    double residual = 0;
    for (std::uint32_t e = begin; e < end; ++e) {
      const std::uint32_t j = neighbours.list[e];
      const Vec3 dX = reference[j] - reference[i];
      const Vec3 dx = current[j] - current[i];
      residual += (dx - g.deformation_gradient * dX).squaredNorm();
    }
    g.nonaffine_residual = residual / reference_length;
  }
  return out;
}

double equivalent_strain(const Mat3& strain) {
  const Mat3 deviator = strain - strain.trace() / 3.0 * Mat3::Identity();
  return std::sqrt(2.0 / 3.0 * (deviator.array() * deviator.array()).sum());
}

}  // namespace micpdem
