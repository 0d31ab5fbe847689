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
  // Implicit softening: the consistent tangent (indefinite once points soften: LDL^T / LU) or,
  // false, the tangent at the updated strength held fixed (positive semi-definite: Cholesky;
  // the same solution, linear convergence). material.cpp, update_stress.
  bool consistent_softening_tangent = false;
  // Crack band (Bazant & Oh 1983): the softening law above is taken to hold in a band this wide
  // (m); an element of size h softens over (ultimate - yield) * length / h of plastic strain, so
  // that the energy dissipated per unit crack area, G_f = sigma_t (ultimate - yield) length / 2,
  // does not depend on the mesh. 0: the strain law as given in every element (unregularised).
  double softening_reference_length = 0;
};

// The material of an element of characteristic size h (m) under the crack band: the tensile
// ultimate strain rescaled so that the element dissipates the fracture energy of the reference
// band; the softening strain never below the yield strain (the backward-Euler Rankine return
// needs more than sigma_t / (lambda + 2 mu), about 0.74 of it at nu = 0.3, or a Gauss point snaps
// back on its own). Unchanged without softening or without a reference length.
MaterialParameters crack_band_material(const MaterialParameters& material, double element_size);

// History at one Gauss point.
struct PointState {
  Vector6 plastic_strain = Vector6::Zero();  // engineering shear
  double tensile_plastic_strain = 0;         // accumulated Rankine multiplier (softening variable)
  bool plastic = false;                      // yielded in the last update
};

Matrix6 elastic_matrix(double young_modulus, double poisson_ratio);

// Backward-Euler stress update from the committed state for the total strain; returns the stress
// and the consistent (algorithmic) tangent, writes the trial state. Without `need_tangent` the
// tangent is the elastic one (the J2-Rankine tangent is a forward difference of seven more
// updates: a residual alone costs an eighth of that).
Vector6 update_stress(const MaterialParameters& material, const Vector6& strain,
                      const PointState& committed, PointState& trial, Matrix6& tangent,
                      bool need_tangent = true);

}  // namespace micpdem::unitcell
