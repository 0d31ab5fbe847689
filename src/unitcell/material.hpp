#pragma once
#include <Eigen/Core>

namespace micpdem::unitcell {

// Voigt order xx, yy, zz, xy, yz, zx; strains with engineering shear (gamma = 2 eps).
using Vector6 = Eigen::Matrix<double, 6, 1>;
using Matrix6 = Eigen::Matrix<double, 6, 6>;

enum class MaterialModel {
  kElastic,
  kJ2,         // von Mises, perfectly plastic (radial return, consistent tangent)
  kJ2Rankine,  // von Mises in compression + Rankine tension cut-off with linear softening
};

struct MaterialParameters {
  MaterialModel model = MaterialModel::kElastic;
  double young_modulus = 0;             // Pa
  double poisson_ratio = 0;             // -
  double compressive_yield_stress = 0;  // von Mises yield stress, Pa
  double tensile_yield_stress = 0;      // Rankine cut-off (max principal stress), Pa
  // Tensile strength falls linearly to zero between the tensile yield strain and this total
  // strain (as tensile plastic strain: ultimate - yield); <= yield strain: perfectly plastic
  // cut-off.
  double tensile_ultimate_strain = 0;
  bool tension_softening = true;
  // Softening integrated explicitly in the softening variable: within a load increment the tensile
  // strength is held at its value of the committed state (the multipliers still accumulate into
  // it for the next increment). Each increment is then a perfectly plastic problem with a positive
  // semi-definite tangent, so Newton converges through the post-peak branch where the implicit
  // (backward-Euler) softening loses it at the first crack; the price is a first-order lag of the
  // strength, kept small by small increments (run_load_case halves them where the force changes
  // fast). This is the explicit half of Oliver et al.'s IMPL-EX scheme (CMAME 2008).
  bool explicit_softening = true;
};

// History at one Gauss point.
struct PointState {
  Vector6 plastic_strain = Vector6::Zero();  // engineering shear
  double tensile_plastic_strain = 0;         // accumulated Rankine multiplier (softening variable)
  bool plastic = false;                      // yielded in the last update
};

Matrix6 elastic_matrix(double young_modulus, double poisson_ratio);

// Backward-Euler stress update from the committed state for the total strain; returns the stress
// and the consistent (algorithmic) tangent, writes the trial state.
Vector6 update_stress(const MaterialParameters& material, const Vector6& strain,
                      const PointState& committed, PointState& trial, Matrix6& tangent);

}  // namespace micpdem::unitcell
