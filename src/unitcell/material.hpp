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
  // Implicit gradient regularisation (Peerlings et al. 1996's Helmholtz equation, applied to the
  // softening variable as in Engelen et al. 2003, with Vermeer & Brinkgreve's over-nonlocal
  // weight): the tensile strength is taken at kappa_hat = w kappa_bar + (1 - w) kappa, where the
  // field kappa_bar solves kappa_bar - l^2 laplace(kappa_bar) = kappa over the cement with zero
  // normal gradient on its boundary (FeModel: extra nodal unknowns). l = this length (m); 0: off.
  // w > 1 is needed for plasticity (Jirasek & Rolshoven 2003: with w = 1 the plastic zone
  // shrinks); the crack band is not used with it.
  double nonlocal_length = 0;
  double nonlocal_weight = 2.0;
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

// Softening regularised by the implicit gradient (nonlocal_length > 0 on a softening J2-Rankine
// cement): its elements carry the kappa_bar field (FeModel).
bool uses_implicit_gradient(const MaterialParameters& material);

// Backward-Euler stress update from the committed state for the total strain; returns the stress
// and the consistent (algorithmic) tangent, writes the trial state. Without `need_tangent` the
// tangent is the elastic one (the J2-Rankine tangent is a forward difference of seven more
// updates: a residual alone costs an eighth of that).
Vector6 update_stress(const MaterialParameters& material, const Vector6& strain,
                      const PointState& committed, PointState& trial, Matrix6& tangent,
                      bool need_tangent = true);

// The stress update with the implicit gradient (nonlocal_length > 0) at the field value
// `nonlocal_kappa` of the point, with, where `tangent` is given, the derivatives the coupled
// system needs (forward differences of the same update).
struct GradientTangent {
  Matrix6 stress_by_strain;      // d sigma / d eps at fixed kappa_bar
  Vector6 stress_by_nonlocal;    // d sigma / d kappa_bar
  Vector6 kappa_by_strain;       // d kappa / d eps (engineering shear)
  double kappa_by_nonlocal = 0;  // d kappa / d kappa_bar
};
Vector6 update_stress_gradient(const MaterialParameters& material, const Vector6& strain,
                               double nonlocal_kappa, const PointState& committed,
                               PointState& trial, GradientTangent* tangent);

}  // namespace micpdem::unitcell
