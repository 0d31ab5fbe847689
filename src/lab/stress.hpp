#pragma once
#include <Eigen/Core>

#include "sim/simulation.hpp"

namespace micpdem {

// Love-Weber average stress of the grains in `volume` (m^3), compression positive:
// sigma = (1/V) sum over contacts of (branch vector) (x) (force on body 2), symmetrised:
// grain-grain contacts and bonds with the centre-to-centre branch, grain-wall contacts and bonds
// with the branch from the contact point to the grain centre. With the wall terms the static sum
// equals the boundary tractions (for a column between platens: sigma_zz = platen force / area).
// Clump members are treated as separate spheres (their rigid links carry no listed force).
Eigen::Matrix3d love_weber_stress(const Simulation& sim, double volume);

}  // namespace micpdem
