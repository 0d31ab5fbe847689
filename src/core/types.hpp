#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products
#include <cstdint>

namespace micpdem {

using Vec3 = Eigen::Vector3d;

// Stable particle identifier: survives re-sorting of the particle store.
using ParticleId = std::uint32_t;

}  // namespace micpdem
