#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <utility>
#include <vector>

#include "core/types.hpp"

namespace micpdem {

using Mat3 = Eigen::Matrix3d;

// Neighbours of every grain (compressed rows, grain indices), fixed in the reference state.
struct Neighbourhood {
  std::vector<std::uint32_t> start;  // size grains + 1
  std::vector<std::uint32_t> list;
  std::size_t grains() const { return start.empty() ? 0 : start.size() - 1; }
};

// Every pair (i < j) whose centre distance is at most factor * (r_i + r_j): a cell grid, so linear
// in the number of grains. Positions and radii are indexed alike (e.g. by particle id).
std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs_within(const std::vector<Vec3>& position,
                                                                  const std::vector<double>& radius,
                                                                  double factor);

Neighbourhood make_neighbourhood(std::size_t grains,
                                 const std::vector<std::pair<std::uint32_t, std::uint32_t>>& pairs);

// Strain of one grain from the best-fit local deformation gradient F of its neighbourhood:
// F minimises sum_j |dx_j - F dX_j|^2 over the neighbours j (dX, dx: branch vectors to the
// neighbour in the reference and the current state), F = (sum dx dX^T)(sum dX dX^T)^-1 (Falk &
// Langer 1998, Phys. Rev. E 57, 7192; the same least-squares fit as the granular strain of
// Cundall / Bagi's best-fit approach). Exact for any homogeneous deformation x = F X + c.
struct GrainStrain {
  bool valid = false;  // at least 3 neighbours spanning 3D (else F = I, strain 0)
  Mat3 deformation_gradient = Mat3::Identity();
  Mat3 green_lagrange = Mat3::Zero();  // E = (F^T F - I) / 2, in the reference frame
  // Non-affine residual of the fit, sum |dx - F dX|^2 / sum |dX|^2 (Falk & Langer's D2_min made
  // dimensionless): 0 for a homogeneous deformation, large where the neighbourhood tears.
  double nonaffine_residual = 0;
};

std::vector<GrainStrain> grain_strains(const std::vector<Vec3>& reference,
                                       const std::vector<Vec3>& current,
                                       const Neighbourhood& neighbours);

// Equivalent (von Mises) strain of E: sqrt(2/3 e:e) with e the deviatoric part.
double equivalent_strain(const Mat3& strain);

}  // namespace micpdem
