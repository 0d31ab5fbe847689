#include "unitcell/material.hpp"

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <vector>

namespace micpdem::unitcell {

namespace {

// At most 4 surfaces + 3 stresses: fixed-capacity storage, no heap allocation per Gauss point.
using SmallVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 7, 1>;
using SmallMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 7, 7>;

Eigen::Matrix3d to_tensor(const Vector6& v, double shear_factor) {
  Eigen::Matrix3d t;
  t << v[0], shear_factor * v[3], shear_factor * v[5], shear_factor * v[3], v[1],
      shear_factor * v[4], shear_factor * v[5], shear_factor * v[4], v[2];
  return t;
}

Vector6 to_voigt(const Eigen::Matrix3d& t, double shear_factor) {
  Vector6 v;
  v << t(0, 0), t(1, 1), t(2, 2), shear_factor * t(0, 1), shear_factor * t(1, 2),
      shear_factor * t(2, 0);
  return v;
}

// Von Mises radial return (perfect plasticity) with the consistent tangent of Simo & Taylor.
Vector6 j2_return(const MaterialParameters& m, const Vector6& strain, const PointState& committed,
                  PointState& trial, Matrix6& tangent) {
  const Matrix6 c = elastic_matrix(m.young_modulus, m.poisson_ratio);
  const double shear_modulus = m.young_modulus / (2.0 * (1.0 + m.poisson_ratio));
  Vector6 stress = c * (strain - committed.plastic_strain);
  trial = committed;
  trial.plastic = false;
  tangent = c;
  const double mean = (stress[0] + stress[1] + stress[2]) / 3.0;
  Vector6 dev = stress;
  for (int i = 0; i < 3; ++i) dev[i] -= mean;
  const double norm =
      std::sqrt(dev.head<3>().squaredNorm() + 2.0 * dev.tail<3>().squaredNorm());  // |s|
  const double q = std::sqrt(1.5) * norm;
  if (q <= m.compressive_yield_stress) return stress;
  const double dgamma = (q - m.compressive_yield_stress) / (3.0 * shear_modulus);
  const Vector6 n_stress = dev / norm;  // unit deviatoric direction (tensor components)
  Vector6 n_strain = n_stress;
  n_strain.tail<3>() *= 2.0;  // engineering shear
  const double scale = m.compressive_yield_stress / q;
  stress.head<3>() = dev.head<3>() * scale + Vector6::Constant(mean).head<3>();
  stress.tail<3>() = dev.tail<3>() * scale;
  trial.plastic_strain += std::sqrt(1.5) * dgamma * n_strain;
  trial.plastic = true;
  // Consistent tangent of the radial return (perfect plasticity, Simo & Hughes 1998, 3.3):
  // K 1(x)1 + 2G (sigma_y / q_trial) (I_dev - n(x)n).
  const double bulk = m.young_modulus / (3.0 * (1.0 - 2.0 * m.poisson_ratio));
  Matrix6 i_dev = Matrix6::Zero();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) i_dev(i, j) = (i == j ? 1.0 : 0.0) - 1.0 / 3.0;
    i_dev(3 + i, 3 + i) = 0.5;  // engineering shear strain -> tensor shear stress
  }
  Matrix6 one = Matrix6::Zero();
  one.topLeftCorner<3, 3>().setOnes();
  tangent = bulk * one + 2.0 * shear_modulus * scale * (i_dev - n_stress * n_stress.transpose());
  return stress;
}

// The local Newton system of the return below, of size 3 + active surfaces (4 to 7), solved at
// its fixed size: Eigen's dynamic-size LU was a fifth of a softening run's time.
template <int N>
SmallVector solve_fixed(const SmallMatrix& jac, const SmallVector& rhs) {
  const Eigen::Matrix<double, N, N> a = jac;
  const Eigen::Matrix<double, N, 1> b = rhs;
  return a.partialPivLu().solve(b);
}

SmallVector solve_small(const SmallMatrix& jac, const SmallVector& rhs) {
  switch (jac.rows()) {
    case 4:
      return solve_fixed<4>(jac, rhs);
    case 5:
      return solve_fixed<5>(jac, rhs);
    case 6:
      return solve_fixed<6>(jac, rhs);
    case 7:
      return solve_fixed<7>(jac, rhs);
    default:
      return jac.partialPivLu().solve(rhs);
  }
}

// Multi-surface closest-point return in principal stress space for von Mises (compression
// limit) + three Rankine planes (tension cut-off) sharing one softening variable. The principal
// directions of the trial stress are kept (isotropic elasticity and coaxial flow).
struct PrincipalReturn {
  Eigen::Vector3d stress;
  double tensile_plastic_strain;
  Eigen::Vector3d plastic_strain_increment;
  bool plastic;
};

double tensile_strength(const MaterialParameters& m, double kappa) {
  if (!m.tension_softening) return m.tensile_yield_stress;
  const double kappa_ultimate =
      m.tensile_ultimate_strain - m.tensile_yield_stress / m.young_modulus;
  if (kappa_ultimate <= 0.0) return m.tensile_yield_stress;
  return m.tensile_yield_stress * std::max(0.0, 1.0 - kappa / kappa_ultimate);
}

double softening_slope(const MaterialParameters& m, double kappa) {
  if (!m.tension_softening) return 0.0;
  const double kappa_ultimate =
      m.tensile_ultimate_strain - m.tensile_yield_stress / m.young_modulus;
  if (kappa_ultimate <= 0.0 || kappa >= kappa_ultimate) return 0.0;
  return -m.tensile_yield_stress / kappa_ultimate;
}

// The softening variable the strength is taken at: the local one, or with the implicit gradient
// (MaterialParameters::nonlocal_length > 0) the over-nonlocal combination
// kappa_hat = w kappa_bar + (1 - w) kappa of the field kappa_bar at the point. kappa_hat < 0 (a
// point that has yielded more than its neighbourhood) raises the strength above sigma_t along the
// same line: that local hardening is what spreads the plastic zone over a width set by l before
// the strength falls (Vermeer & Brinkgreve 1994). A floor at zero instead makes a point that
// yields alone perfectly plastic with no coupling to the field: the bar of the verification test
// then sat on a plateau at sigma_t with a singular tangent.
namespace {

// The J2-Rankine closest-point projection in principal stresses for one trial state: surface 0 is
// von Mises, 1..3 are Rankine on the principal stresses 0..2.
struct PrincipalProjection {
  PrincipalProjection(const MaterialParameters& material, const Eigen::Vector3d& trial_stress,
                      double committed, double nonlocal)
      : m(material), trial(trial_stress), kappa_committed(committed), nonlocal_kappa(nonlocal),
        gradient(uses_implicit_gradient(material)), w(material.nonlocal_weight),
        e(material.young_modulus) {
    const double nu = m.poisson_ratio;
    const double lambda = e * nu / ((1 + nu) * (1 - 2 * nu)), mu = e / (2 * (1 + nu));
    d.setConstant(lambda);
    d.diagonal().array() += 2 * mu;
    tol = 1e-10 * std::max(m.compressive_yield_stress, m.tensile_yield_stress);
  }

  double effective(double kappa) const {
    return gradient ? w * nonlocal_kappa + (1.0 - w) * kappa : kappa;
  }
  // d strength / d kappa (local) at kappa
  double local_slope(double kappa) const {
    if (!gradient) return softening_slope(m, kappa);
    return (1.0 - w) * softening_slope(m, w * nonlocal_kappa + (1.0 - w) * kappa);
  }
  static double von_mises(const Eigen::Vector3d& s) {
    const Eigen::Vector3d dev = s.array() - s.mean();
    return std::sqrt(1.5) * dev.norm();
  }
  double value(int k, const Eigen::Vector3d& s, double kappa) const {
    return k == 0
               ? von_mises(s) - m.compressive_yield_stress
               : s[k - 1] - (fully_softened
                                 ? 0.0
                                 : tensile_strength(m, effective(m.explicit_softening && !gradient
                                                                     ? kappa_committed
                                                                     : kappa)));
  }

  // Closest point on the surfaces of one active set; true if Newton converged.
  bool solve_set(const std::vector<int>& active, Eigen::Vector3d& s, SmallVector& dl,
                 double& kappa) const {
    const int na = static_cast<int>(active.size());
    s = trial;
    dl = SmallVector::Zero(na);
    bool converged = false;
    for (int it = 0; it < 60; ++it) {
      kappa = kappa_committed;
      for (int i = 0; i < na; ++i) {
        if (active[i] > 0) kappa += dl[i];
      }
      // Residual in stress units, multipliers scaled by E, so that every Jacobian entry is O(1)
      // (with the raw compliance the LU sees 20 orders of magnitude): s - trial + D sum dl_k a_k
      // = 0 and f_k = 0.
      SmallVector r(3 + na);
      SmallMatrix jac = SmallMatrix::Zero(3 + na, 3 + na);
      r.head<3>() = s - trial;
      jac.topLeftCorner<3, 3>().setIdentity();
      for (int i = 0; i < na; ++i) {
        const int k = active[i];
        Eigen::Vector3d a;
        Eigen::Matrix3d da = Eigen::Matrix3d::Zero();
        if (k == 0) {
          const Eigen::Vector3d dev = s.array() - s.mean();
          const double q = std::max(std::sqrt(1.5) * dev.norm(), 1e-30);
          a = 1.5 * dev / q;
          Eigen::Matrix3d p = Eigen::Matrix3d::Identity();
          p.array() -= 1.0 / 3.0;
          da = 1.5 / q * p - a * a.transpose() / q;
        } else {
          a = Eigen::Vector3d::Unit(k - 1);
        }
        r.head<3>() += dl[i] * (d * a);
        jac.topLeftCorner<3, 3>() += dl[i] * (d * da);
        jac.block(0, 3 + i, 3, 1) = d * a / e;
        r[3 + i] = value(k, s, kappa);
        jac.block(3 + i, 0, 1, 3) = a.transpose();
        if (k > 0) {
          const double h =
              fully_softened || (m.explicit_softening && !gradient) ? 0.0 : local_slope(kappa);
          for (int j = 0; j < na; ++j) {
            if (active[j] > 0) jac(3 + i, 3 + j) = -h / e;
          }
        }
      }
      // Relative to the trial stress too: far outside the surface 1e-13 of the yield stress is
      // below round-off.
      const double scale =
          std::max({m.compressive_yield_stress, m.tensile_yield_stress, trial.norm()});
      const double res = r.norm() / scale;
      if (res < 1e-13) {
        converged = true;
        break;
      }
      if (!std::isfinite(res)) break;  // a singular set (dependent gradients)
      const SmallVector step = solve_small(jac, -r);
      s += step.head<3>();
      dl += step.tail(na) / e;
    }
    kappa = kappa_committed;
    for (int i = 0; i < na; ++i) {
      if (active[i] > 0) kappa += dl[i];
    }
    return converged;
  }

  // Admissible: converged, no negative multiplier, no inactive surface violated.
  bool admissible(const std::vector<int>& active, const Eigen::Vector3d& s, const SmallVector& dl,
                  double kappa, int& drop, int& add) const {
    drop = add = -1;
    for (int i = 0; i < static_cast<int>(active.size()); ++i) {
      if (dl[i] < 0 && (drop < 0 || dl[i] < dl[drop])) drop = i;
    }
    for (int k = 0; k < 4; ++k) {
      if (std::find(active.begin(), active.end(), k) == active.end() && value(k, s, kappa) > tol) {
        add = k;
      }
    }
    return drop < 0 && add < 0;
  }

  const MaterialParameters& m;
  const Eigen::Vector3d trial;
  const double kappa_committed, nonlocal_kappa;
  const bool gradient;
  const double w, e;
  Eigen::Matrix3d d;  // principal elastic matrix
  double tol = 0;
  bool fully_softened = false;  // strength held at zero: the convex fallback
};

}  // namespace

PrincipalReturn principal_return(const MaterialParameters& m, const Eigen::Vector3d& trial,
                                 double kappa_committed, double nonlocal_kappa) {
  PrincipalProjection p(m, trial, kappa_committed, nonlocal_kappa);
  const Eigen::Matrix3d compliance = p.d.inverse();  // for the plastic strain increment
  std::vector<int> active;
  for (int k = 0; k < 4; ++k) {
    if (p.value(k, trial, kappa_committed) > p.tol) active.push_back(k);
  }
  PrincipalReturn out{trial, kappa_committed, Eigen::Vector3d::Zero(), false};
  if (active.empty()) return out;
  // Four gradients in a three-dimensional stress space are linearly dependent: with all three
  // Rankine planes violated, start from them (their return is hydrostatic, inside von Mises).
  if (active.size() == 4) active.erase(active.begin());
  auto accept = [&](const Eigen::Vector3d& s, double kappa) {
    out.stress = s;
    out.tensile_plastic_strain = kappa;
    out.plastic_strain_increment = compliance * (trial - s);
    out.plastic = true;
    return out;
  };
  Eigen::Vector3d s;
  SmallVector dl;
  double kappa = 0;
  // Active-set iteration from the surfaces violated at the trial state...
  for (int attempt = 0; attempt < 8 && !active.empty(); ++attempt) {
    if (!p.solve_set(active, s, dl, kappa)) break;
    int drop, add;
    if (p.admissible(active, s, dl, kappa, drop, add)) return accept(s, kappa);
    if (drop >= 0) {
      active.erase(active.begin() + drop);
    } else {
      active.push_back(add);
      std::sort(active.begin(), active.end());
    }
  }
  // ... and if that cycles or fails, every set of up to three surfaces (four gradients in a
  // three-dimensional stress space are linearly dependent). Softening makes the projection
  // non-unique far outside the surfaces (trial states of early Newton iterations, strains of
  // per cent): if no set is admissible, the point is taken as fully cracked (tensile strength
  // zero, a convex problem with a unique projection).
  for (int pass = 0; pass < 2; ++pass) {
    p.fully_softened = pass == 1 && m.tension_softening;
    for (int mask = 1; mask < 15; ++mask) {
      std::vector<int> set;
      for (int k = 0; k < 4; ++k) {
        if (mask & (1 << k)) set.push_back(k);
      }
      int drop, add;
      if (p.solve_set(set, s, dl, kappa) && p.admissible(set, s, dl, kappa, drop, add)) {
        if (p.fully_softened && !p.gradient) {
          kappa =
              std::max(kappa, m.tensile_ultimate_strain - m.tensile_yield_stress / m.young_modulus);
        }
        return accept(s, kappa);
      }
    }
  }
  char buffer[200];
  std::snprintf(buffer, sizeof buffer,
                "J2-Rankine return mapping did not converge (trial principal stresses %.17g %.17g "
                "%.17g Pa, kappa %.17g)",
                trial[0], trial[1], trial[2], kappa_committed);
  throw std::runtime_error(buffer);
}

Vector6 j2_rankine_stress(const MaterialParameters& m, const Vector6& strain,
                          const PointState& committed, PointState& trial,
                          double nonlocal_kappa = 0.0) {
  const Matrix6 c = elastic_matrix(m.young_modulus, m.poisson_ratio);
  const Vector6 trial_stress = c * (strain - committed.plastic_strain);
  trial = committed;
  trial.plastic = false;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(to_tensor(trial_stress, 1.0));
  const Eigen::Vector3d principal = eig.eigenvalues();
  const PrincipalReturn r =
      principal_return(m, principal, committed.tensile_plastic_strain, nonlocal_kappa);
  if (!r.plastic) return trial_stress;
  const Eigen::Matrix3d& v = eig.eigenvectors();
  const Eigen::Matrix3d stress = v * r.stress.asDiagonal() * v.transpose();
  const Eigen::Matrix3d dep = v * r.plastic_strain_increment.asDiagonal() * v.transpose();
  trial.plastic_strain += to_voigt(dep, 2.0);
  trial.tensile_plastic_strain = r.tensile_plastic_strain;
  trial.plastic = true;
  return to_voigt(stress, 1.0);
}

}  // namespace

bool uses_implicit_gradient(const MaterialParameters& m) {
  return m.model == MaterialModel::kJ2Rankine && m.tension_softening && m.nonlocal_length > 0;
}

Matrix6 elastic_matrix(double young_modulus, double poisson_ratio) {
  const double e = young_modulus, nu = poisson_ratio;
  const double lambda = e * nu / ((1 + nu) * (1 - 2 * nu)), mu = e / (2 * (1 + nu));
  Matrix6 c = Matrix6::Zero();
  c.topLeftCorner<3, 3>().setConstant(lambda);
  for (int i = 0; i < 3; ++i) {
    c(i, i) += 2 * mu;
    c(3 + i, 3 + i) = mu;
  }
  return c;
}

MaterialParameters crack_band_material(const MaterialParameters& material, double element_size) {
  MaterialParameters m = material;
  if (m.model != MaterialModel::kJ2Rankine || !m.tension_softening ||
      m.softening_reference_length <= 0 || element_size <= 0) {
    return m;
  }
  const double yield_strain = m.tensile_yield_stress / m.young_modulus;
  const double softening_strain = m.tensile_ultimate_strain - yield_strain;
  if (softening_strain <= 0) return m;  // perfectly plastic cut-off: nothing to regularise
  m.tensile_ultimate_strain =
      yield_strain +
      std::max(softening_strain * m.softening_reference_length / element_size, yield_strain);
  return m;
}

Vector6 update_stress(const MaterialParameters& m, const Vector6& strain,
                      const PointState& committed, PointState& trial, Matrix6& tangent,
                      bool need_tangent) {
  switch (m.model) {
    case MaterialModel::kElastic:
      trial = committed;
      tangent = elastic_matrix(m.young_modulus, m.poisson_ratio);
      return tangent * strain;
    case MaterialModel::kJ2:
      return j2_return(m, strain, committed, trial, tangent);
    case MaterialModel::kJ2Rankine: {
      const Vector6 stress = j2_rankine_stress(m, strain, committed, trial);
      tangent = elastic_matrix(m.young_modulus, m.poisson_ratio);
      if (!trial.plastic || !need_tangent) return stress;
      // The multi-surface tangent in principal space plus the spin of the principal axes is
      // long to write and easy to get wrong: a forward difference of the same update is exact to
      // ~1e-7 and keeps Newton's convergence practically quadratic.
      //
      // With implicit softening the difference is taken at the strength of this update held
      // fixed (the perfectly plastic return from the same trial state, which gives the same
      // stress): the softening slope is left out of the tangent, which stays positive
      // semi-definite, so the global system keeps the supernodal Cholesky factorisation (an
      // indefinite one needs LDL^T or LU: 1.4 s against 0.16 s per Newton iteration on the 60 %
      // shear curve). The stress update, and hence the solution, is still the backward-Euler one;
      // Newton converges linearly instead of quadratically where points soften.
      const MaterialParameters* difference_material = &m;
      const PointState* difference_state = &committed;
      MaterialParameters frozen_material;
      PointState frozen_state;
      Vector6 base = stress;
      if (m.tension_softening && !m.explicit_softening && m.consistent_softening_tangent == false) {
        frozen_material = m;
        frozen_material.explicit_softening = true;
        frozen_state = committed;
        frozen_state.tensile_plastic_strain = trial.tensile_plastic_strain;
        difference_material = &frozen_material;
        difference_state = &frozen_state;
        PointState scratch;
        base = j2_rankine_stress(frozen_material, strain, frozen_state, scratch);
      }
      const double h =
          1e-7 * std::max(strain.cwiseAbs().maxCoeff(), m.tensile_yield_stress / m.young_modulus);
      for (int j = 0; j < 6; ++j) {
        Vector6 perturbed = strain;
        perturbed[j] += h;
        PointState scratch;
        tangent.col(j) =
            (j2_rankine_stress(*difference_material, perturbed, *difference_state, scratch) -
             base) /
            h;
      }
      return stress;
    }
  }
  return Vector6::Zero();
}

Vector6 update_stress_gradient(const MaterialParameters& m, const Vector6& strain,
                               double nonlocal_kappa, const PointState& committed,
                               PointState& trial, GradientTangent* tangent) {
  const Vector6 stress = j2_rankine_stress(m, strain, committed, trial, nonlocal_kappa);
  if (tangent == nullptr) return stress;
  GradientTangent& t = *tangent;
  t.stress_by_strain = elastic_matrix(m.young_modulus, m.poisson_ratio);
  t.stress_by_nonlocal.setZero();
  t.kappa_by_strain.setZero();
  t.kappa_by_nonlocal = 0;
  if (!trial.plastic) return stress;
  // Forward differences of the same update, as in update_stress: six in the strain and one in the
  // field. The local softening variable enters with the weight 1 - w < 0 (w > 1), i.e. locally the
  // point hardens, so the stress-strain part is the consistent tangent of a hardening return
  // and the softening is carried by the coupling to the field.
  const double h =
      1e-7 * std::max(strain.cwiseAbs().maxCoeff(), m.tensile_yield_stress / m.young_modulus);
  const double kappa = trial.tensile_plastic_strain;
  for (int j = 0; j < 6; ++j) {
    Vector6 perturbed = strain;
    perturbed[j] += h;
    PointState scratch;
    t.stress_by_strain.col(j) =
        (j2_rankine_stress(m, perturbed, committed, scratch, nonlocal_kappa) - stress) / h;
    t.kappa_by_strain[j] = (scratch.tensile_plastic_strain - kappa) / h;
  }
  const double kappa_ultimate =
      m.tensile_ultimate_strain - m.tensile_yield_stress / m.young_modulus;
  const double hk = 1e-7 * std::max(std::abs(nonlocal_kappa), std::max(kappa_ultimate, 1e-12));
  PointState scratch;
  t.stress_by_nonlocal =
      (j2_rankine_stress(m, strain, committed, scratch, nonlocal_kappa + hk) - stress) / hk;
  t.kappa_by_nonlocal = (scratch.tensile_plastic_strain - kappa) / hk;
  return stress;
}

}  // namespace micpdem::unitcell
