#include "unitcell/fe_model.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "unitcell/element.hpp"
#include "unitcell/linear_solver.hpp"

namespace micpdem::unitcell {

namespace {
using Matrix30 = Eigen::Matrix<double, 30, 30>;
using Vector30 = Eigen::Matrix<double, 30, 1>;

// Strain-displacement matrix (engineering shear) from the physical shape-function gradients.
Eigen::Matrix<double, 6, 30> b_matrix(const Eigen::Matrix<double, 10, 3>& g) {
  Eigen::Matrix<double, 6, 30> b = Eigen::Matrix<double, 6, 30>::Zero();
  for (int a = 0; a < 10; ++a) {
    const int c = 3 * a;
    b(0, c) = g(a, 0);
    b(1, c + 1) = g(a, 1);
    b(2, c + 2) = g(a, 2);
    b(3, c) = g(a, 1);
    b(3, c + 1) = g(a, 0);
    b(4, c + 1) = g(a, 2);
    b(4, c + 2) = g(a, 1);
    b(5, c) = g(a, 2);
    b(5, c + 2) = g(a, 0);
  }
  return b;
}
// Gradients of the four corner (linear) shape functions from those of the tet10 at a point:
// L_i = N_i + (1/2) sum of the N of the edges at i (exact on curved elements too).
Eigen::Matrix<double, 4, 3> linear_gradients(const Eigen::Matrix<double, 10, 3>& g) {
  constexpr int kEdges[6][2] = {{0, 1}, {1, 2}, {2, 0}, {3, 0}, {3, 2}, {3, 1}};
  Eigen::Matrix<double, 4, 3> l = g.topRows<4>();
  for (int e = 0; e < 6; ++e) {
    l.row(kEdges[e][0]) += 0.5 * g.row(4 + e);
    l.row(kEdges[e][1]) += 0.5 * g.row(4 + e);
  }
  return l;
}

}  // namespace

FeModel::FeModel(const Mesh& mesh, std::vector<MaterialParameters> region_materials)
    : mesh_(mesh), materials_(std::move(region_materials)), dofs_(mesh) {
  for (int r : mesh.region) {
    if (r < 0 || r >= static_cast<int>(materials_.size())) {
      throw std::invalid_argument("mesh region without a material");
    }
  }
}

FeModel::~FeModel() = default;

void FeModel::build() {
  std::vector<char> gradient_element(mesh_.elements.size(), 0);
  gradient_ = false;
  for (std::size_t e = 0; e < mesh_.elements.size(); ++e) {
    if (!uses_implicit_gradient(materials_[mesh_.region[e]])) continue;
    gradient_element[e] = 1;
    gradient_ = true;
  }
  dofs_.number(gradient_element);
  const std::size_t ne = mesh_.elements.size();
  gradients_.assign(ne, std::vector<Eigen::Matrix<double, 10, 3>>(kGaussPoints));
  det_j_.assign(ne, {});
  for (std::size_t e = 0; e < ne; ++e) {
    for (int q = 0; q < kGaussPoints; ++q) {
      const GaussGeometry g = gauss_geometry(mesh_, mesh_.elements[e], q);
      if (g.det_j <= 0) throw std::runtime_error("inverted element in the FE model");
      gradients_[e][q] = g.gradients;
      det_j_[e][q] = g.det_j;
    }
  }
  // The reduced stiffness matrices of elastic elements: fixed once the DOFs are numbered.
  element_k_.assign(ne, Eigen::MatrixXd());
  element_r_.assign(ne, Eigen::VectorXd());
  for (std::size_t e = 0; e < ne; ++e) {
    const MaterialParameters& mat = materials_[mesh_.region[e]];
    if (mat.model == MaterialModel::kElastic) {
      const Matrix6 c = elastic_matrix(mat.young_modulus, mat.poisson_ratio);
      Matrix30 ke = Matrix30::Zero();
      for (int q = 0; q < kGaussPoints; ++q) {
        const Eigen::Matrix<double, 6, 30> b = b_matrix(gradients_[e][q]);
        ke.noalias() += kGaussWeight * det_j_[e][q] * b.transpose() * c * b;
      }
      const Eigen::MatrixXd& tr = dofs_.element_map(e);
      element_k_[e] = tr.transpose() * ke * tr;
    }
  }
  // Crack-band size: the edge of the regular tetrahedron of the element's volume (a layer of
  // Kuhn-split cubes of side c has 1.12 c; docs/unitcell.md).
  element_size_.assign(ne, 0.0);
  for (std::size_t e = 0; e < ne; ++e) {
    double volume = 0;
    for (int q = 0; q < kGaussPoints; ++q) volume += kGaussWeight * det_j_[e][q];
    element_size_[e] = std::cbrt(6.0 * std::sqrt(2.0) * volume);
  }
  compliance_.clear();
  for (const auto& m : materials_) {
    compliance_.push_back(elastic_matrix(m.young_modulus, m.poisson_ratio).inverse());
  }
  element_dissipation_.assign(ne, 0.0);
  element_dissipation_gradient_.assign(ne, Eigen::VectorXd());
  tangent_.reset();
  committed_.assign(ne * kGaussPoints, PointState{});
  trial_ = committed_;
  q_ = Eigen::VectorXd::Zero(dofs_.dof_count());
  residual_ = Eigen::VectorXd::Zero(dofs_.dof_count());
  // Force scale for the convergence test: E L^2 with the largest modulus and the model size.
  double e_max = 0;
  for (const auto& m : materials_) e_max = std::max(e_max, m.young_modulus);
  Eigen::AlignedBox3d box;
  for (const Vec3& x : mesh_.nodes) box.extend(x);
  force_scale_ = e_max * box.sizes().squaredNorm();
  solver_ = std::make_unique<SparseSolver>();
  // The coupled tangent of the gradient model is not symmetric: LU.
  solver_->set_unsymmetric(gradient_);
  built_ = true;
}

void FeModel::assemble(const Eigen::VectorXd& q, bool with_matrix) {
  const auto start = std::chrono::steady_clock::now();
  struct Timer {
    std::chrono::steady_clock::time_point start;
    double& total;
    ~Timer() {
      total += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    }
  } timer{start, assembly_seconds_};
  const std::size_t ne = mesh_.elements.size();
  residual_.setZero(dofs_.dof_count());
  // Element contributions are computed in parallel into per-element slots and summed in element
  // order, so the result does not depend on the thread count.
  const int ne_int = static_cast<int>(ne);
  bool assembly_failed = false;
#pragma omp parallel for schedule(static) reduction(|| : assembly_failed)
  for (int e = 0; e < ne_int; ++e) {
    const MaterialParameters mat =
        crack_band_material(materials_[mesh_.region[e]], element_size_[e]);
    const Matrix6& compliance = compliance_[mesh_.region[e]];
    const std::vector<int>& dofs = dofs_.element_dofs(e);
    const Eigen::MatrixXd& tr = dofs_.element_map(e);
    const int m = static_cast<int>(dofs.size());
    Eigen::VectorXd qe(m);
    for (int j = 0; j < m; ++j) qe[j] = q[dofs[j]];
    if (mat.model == MaterialModel::kElastic) {
      // Linear elastic elements (the grains, most of the mesh): reduced stiffness made once.
      element_r_[e].noalias() = element_k_[e] * qe;
      element_dissipation_[e] = 0;
      continue;
    }
    if (uses_implicit_gradient(mat)) {
      assemble_gradient_element(e, mat, compliance, qe, with_matrix, assembly_failed);
      continue;
    }
    const Vector30 ue = tr * qe;
    Matrix30 ke = Matrix30::Zero();
    Vector30 fe = Vector30::Zero();
    Vector30 dissipation_gradient = Vector30::Zero();
    double dissipation = 0;
    for (int gp = 0; gp < kGaussPoints; ++gp) {
      const Eigen::Matrix<double, 6, 30> b = b_matrix(gradients_[e][gp]);
      const Vector6 strain = b * ue;
      Matrix6 tangent;
      const std::size_t p = static_cast<std::size_t>(e) * kGaussPoints + gp;
      Vector6 stress;
      try {
        stress = update_stress(mat, strain, committed_[p], trial_[p], tangent, with_matrix);
      } catch (const std::runtime_error&) {
        // A wildly diverging iterate: the increment is cut back by the caller.
        assembly_failed = true;
        stress.setZero();
        tangent = elastic_matrix(mat.young_modulus, mat.poisson_ratio);
      }
      const double w = kGaussWeight * det_j_[e][gp];
      fe.noalias() += w * b.transpose() * stress;
      if (with_matrix) ke.noalias() += w * b.transpose() * tangent * b;
      // Plastic work of the increment, sigma : d eps_p, and its gradient: with eps_p = eps -
      // C^-1 sigma, d/d eps = sigma + D^T (d eps_p - C^-1 sigma) (zero at an elastic point).
      if (trial_[p].plastic) {
        const Vector6 plastic_increment = trial_[p].plastic_strain - committed_[p].plastic_strain;
        dissipation += w * stress.dot(plastic_increment);
        if (with_matrix) {
          const Vector6 gradient =
              stress + tangent.transpose() * (plastic_increment - compliance * stress);
          dissipation_gradient.noalias() += w * b.transpose() * gradient;
        }
      }
    }
    element_dissipation_[e] = dissipation;
    if (with_matrix) {
      element_dissipation_gradient_[e].noalias() = tr.transpose() * dissipation_gradient;
    }
    element_r_[e].noalias() = tr.transpose() * fe;
    if (with_matrix) element_k_[e].noalias() = tr.transpose() * ke * tr;
  }
  assembly_failed_ = assembly_failed;
  // Summed in element order, so the result does not depend on the thread count.
  // (Without the matrix the dissipation gradient is that of the last full assembly.)
  step_dissipation_ = 0;
  if (with_matrix) dissipation_gradient_.setZero(dofs_.dof_count());
  for (std::size_t e = 0; e < ne; ++e) {
    const auto& dofs = dofs_.element_dofs(e);
    for (std::size_t i = 0; i < dofs.size(); ++i) residual_[dofs[i]] += element_r_[e][i];
    if (materials_[mesh_.region[e]].model == MaterialModel::kElastic) continue;
    step_dissipation_ += element_dissipation_[e];
    if (!with_matrix) continue;
    for (std::size_t i = 0; i < dofs.size(); ++i) {
      dissipation_gradient_[dofs[i]] += element_dissipation_gradient_[e][i];
    }
  }
  if (!with_matrix) return;
  tangent_.assemble(dofs_, element_k_);
}

// A cement element with the implicit gradient: unknowns (reduced displacements, kappa_bar at the
// four corners). Residuals: the internal forces, and s (N^T (kappa_bar - kappa) + l^2 G^T G
// kappa_bar) integrated, with s = E / l; tangent (not symmetric)
//   [ B^T D B            B^T dsigma/dkappa_bar N^T                        ]
//   [ -s N dkappa/deps B  s (N N^T (1 - dkappa/dkappa_bar) + l^2 G G^T)   ].
void FeModel::assemble_gradient_element(int e, const MaterialParameters& mat,
                                        const Matrix6& compliance, const Eigen::VectorXd& qe,
                                        bool with_matrix, bool& assembly_failed) {
  const int mu = dofs_.element_displacement_dofs(e);
  const int m = mu + 4;
  const Eigen::MatrixXd& tr = dofs_.element_map(e);
  const Vector30 ue = tr * qe.head(mu);
  const Eigen::Vector4d kbar = qe.tail<4>();
  const double l2 = mat.nonlocal_length * mat.nonlocal_length;
  const double s = mat.young_modulus / mat.nonlocal_length;
  Matrix30 kuu = Matrix30::Zero();
  Eigen::Matrix<double, 30, 4> kuk = Eigen::Matrix<double, 30, 4>::Zero();
  Eigen::Matrix<double, 4, 30> kku = Eigen::Matrix<double, 4, 30>::Zero();
  Eigen::Matrix4d kkk = Eigen::Matrix4d::Zero();
  Vector30 fe = Vector30::Zero();
  Eigen::Vector4d rk = Eigen::Vector4d::Zero();
  Vector30 dissipation_gradient = Vector30::Zero();
  Eigen::Vector4d dissipation_gradient_k = Eigen::Vector4d::Zero();
  double dissipation = 0;
  for (int gp = 0; gp < kGaussPoints; ++gp) {
    const std::array<double, 3> xi = gauss_point(gp);
    const Eigen::Vector4d n(1.0 - xi[0] - xi[1] - xi[2], xi[0], xi[1], xi[2]);
    const Eigen::Matrix<double, 4, 3> g = linear_gradients(gradients_[e][gp]);
    const Eigen::Matrix<double, 6, 30> b = b_matrix(gradients_[e][gp]);
    const Vector6 strain = b * ue;
    const double kbar_point = n.dot(kbar);
    const std::size_t p = static_cast<std::size_t>(e) * kGaussPoints + gp;
    GradientTangent t;
    Vector6 stress;
    try {
      stress = update_stress_gradient(mat, strain, kbar_point, committed_[p], trial_[p],
                                      with_matrix ? &t : nullptr);
    } catch (const std::runtime_error&) {
      assembly_failed = true;
      stress.setZero();
      t = GradientTangent{elastic_matrix(mat.young_modulus, mat.poisson_ratio), Vector6::Zero(),
                          Vector6::Zero(), 0.0};
      trial_[p] = committed_[p];
    }
    const double w = kGaussWeight * det_j_[e][gp];
    const double kappa = trial_[p].tensile_plastic_strain;
    fe.noalias() += w * b.transpose() * stress;
    rk.noalias() += w * s * (n * (kbar_point - kappa) + l2 * g * (g.transpose() * kbar));
    if (with_matrix) {
      kuu.noalias() += w * b.transpose() * t.stress_by_strain * b;
      kuk.noalias() += w * b.transpose() * t.stress_by_nonlocal * n.transpose();
      kku.noalias() -= w * s * n * (t.kappa_by_strain.transpose() * b);
      kkk.noalias() +=
          w * s * ((1.0 - t.kappa_by_nonlocal) * n * n.transpose() + l2 * g * g.transpose());
    }
    if (trial_[p].plastic) {
      const Vector6 plastic_increment = trial_[p].plastic_strain - committed_[p].plastic_strain;
      dissipation += w * stress.dot(plastic_increment);
      if (with_matrix) {
        const Vector6 elastic_part = plastic_increment - compliance * stress;
        dissipation_gradient.noalias() +=
            w * b.transpose() * (stress + t.stress_by_strain.transpose() * elastic_part);
        dissipation_gradient_k.noalias() += w * t.stress_by_nonlocal.dot(elastic_part) * n;
      }
    }
  }
  element_dissipation_[e] = dissipation;
  Eigen::VectorXd r(m);
  r.head(mu) = tr.transpose() * fe;
  r.tail<4>() = rk;
  element_r_[e] = r;
  if (!with_matrix) return;
  Eigen::VectorXd dg(m);
  dg.head(mu) = tr.transpose() * dissipation_gradient;
  dg.tail<4>() = dissipation_gradient_k;
  element_dissipation_gradient_[e] = dg;
  Eigen::MatrixXd k(m, m);
  k.topLeftCorner(mu, mu) = tr.transpose() * kuu * tr;
  k.topRightCorner(mu, 4) = tr.transpose() * kuk;
  k.bottomLeftCorner(4, mu) = kku * tr;
  k.bottomRightCorner<4, 4>() = kkk;
  element_k_[e] = k;
}

// Converged when the unbalanced force is negligible against the reactions, or the largest
// reaction so far (a cracked bridge carries almost nothing), or the model's force scale when
// nothing is loaded.
bool FeModel::converged(double unbalance, double reaction) const {
  const double reference = std::max(reaction, peak_reaction_);
  return unbalance <= tolerance_ * reference + 1e-15 * force_scale_;
}

double FeModel::unbalance_merit(double unbalance, double reaction) const {
  return unbalance / (tolerance_ * std::max(reaction, peak_reaction_) + 1e-15 * force_scale_);
}

void FeModel::commit(const Eigen::VectorXd& q, double reaction) {
  peak_reaction_ = std::max(reaction, peak_reaction_);
  last_increment_ = q - q_;
  q_ = q;
  committed_ = trial_;
  last_step_dissipation_ = step_dissipation_;
  dissipated_energy_ += step_dissipation_;
}

// With the consistent softening tangent (the retry of an increment the held-strength tangent
// failed, run_load_case) every iteration makes a new one: that retry is there for Newton's
// quadratic convergence, and on a uniformly softening layer a reused tangent lets the points of
// the layer part onto different branches (verification test of dissipation control).
double FeModel::refresh_ratio() const {
  for (const auto& m : materials_) {
    if (m.model == MaterialModel::kJ2Rankine && m.tension_softening && !m.explicit_softening &&
        m.consistent_softening_tangent) {
      return 0.0;
    }
  }
  return kRefreshRatio;
}

bool FeModel::factorize_tangent() {
  const auto start = std::chrono::steady_clock::now();
  const bool ok = solver_->factorize(tangent_.free_block());
  solve_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ++factorizations_;
  ++last_tangents_;
  return ok;
}

Eigen::VectorXd FeModel::solve_tangent(const Eigen::VectorXd& rhs) {
  const auto start = std::chrono::steady_clock::now();
  Eigen::VectorXd x = solver_->solve(rhs);
  solve_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return x;
}

// Newton iterations of both solvers reuse the factorised tangent while each iteration brings the
// unbalance down to kRefreshRatio of its previous value or below (modified Newton): such an
// iteration costs a residual (one stress update per Gauss point) and a back-substitution, against a
// tangent (a forward difference of seven more updates at every plastic point) and a factorisation.
// The tangent is remade at the current iterate when convergence slows (see docs/unitcell.md
// "Solver").
bool FeModel::solve(int max_iterations, int stagnation_tangents) {
  if (!built_) build();
  const int np = dofs_.dof_count() - dofs_.free_count();
  const Eigen::VectorXd target = dofs_.prescribed_targets();
  Eigen::VectorXd q = q_;
  // First iteration: tangent at the committed state, prescribed increment applied through K_FP.
  assemble(q, true);
  const Eigen::VectorXd dqp = target - q.tail(np);
  Eigen::VectorXd rhs = -residual_.head(dofs_.free_count());
  if (np > 0) rhs -= tangent_.coupling_block() * dqp;
  last_iterations_ = 0;
  last_tangents_ = 0;
  int tangents = 0;
  bool refresh = true;
  double previous_norm = 0, previous_unbalance = 0;
  // Stagnation, as in dissipation_newton: the unbalance in units of its tolerance, and the tangent
  // count when it last halved.
  double merit_mark = std::numeric_limits<double>::infinity();
  int mark_tangents = 0;
  for (int it = 0; it < kModifiedIterationsPerTangent * max_iterations; ++it) {
    ++last_iterations_;
    if (dofs_.free_count() > 0) {
      if (refresh) {
        if (++tangents > max_iterations || !factorize_tangent()) break;
        refresh = false;
      }
      const Eigen::VectorXd dq = solve_tangent(rhs);
      if (!dq.allFinite()) break;
      q.head(dofs_.free_count()) += dq;
      if (it == 0) q.tail(np) = target;
      assemble(q, false);
      // Backtracking line search on the norm of the unbalanced forces: where a crack opens, the
      // piecewise-smooth return (Rankine corners, a tensile strength that drops to zero) makes
      // the full Newton step overshoot and cycle. Halving the step up to four times while the
      // residual grows restores convergence; a step that reduces it is taken as it is, so smooth
      // problems see plain Newton.
      if (it > 0) {
        double alpha = 1.0;
        // (Written as "not below" so that a NaN residual also backtracks.)
        for (int k = 0;
             k < 4 && (assembly_failed_ || !(residual_.head(dofs_.free_count()).norm() <= previous_norm));
             ++k) {
          alpha *= 0.5;
          q.head(dofs_.free_count()) -= alpha * dq;
          assemble(q, false);
        }
      }
      previous_norm = residual_.head(dofs_.free_count()).norm();
    } else {
      if (it == 0) q.tail(np) = target;
      assemble(q, false);
    }
    if (assembly_failed_) break;
    const double reaction = np > 0 ? residual_.tail(np).cwiseAbs().maxCoeff() : 0.0;
    const double unbalance =
        dofs_.free_count() > 0 ? residual_.head(dofs_.free_count()).cwiseAbs().maxCoeff() : 0.0;
    if (converged(unbalance, reaction)) {
      commit(q, reaction);
      return true;
    }
    if (stagnation_tangents > 0) {
      const double merit = unbalance_merit(unbalance, reaction);
      if (merit <= 0.5 * merit_mark) {
        merit_mark = merit;
        mark_tangents = tangents;
      } else if (tangents - mark_tangents >= stagnation_tangents) {
        break;
      }
    }
    if (it > 0 && !(unbalance <= refresh_ratio() * previous_unbalance)) {
      assemble(q, true);
      refresh = true;
    }
    previous_unbalance = unbalance;
    rhs = -residual_.head(dofs_.free_count());
  }
  // Restore the committed residual so that reactions still describe the committed state.
  assemble(q_, false);
  return false;
}

bool FeModel::solve_dissipation_controlled(int body, int k, double dissipation_increment,
                                           double predictor_scale, int max_iterations) {
  if (!built_) build();
  if (!dofs_.rigid_dof_prescribed(body, k)) {
    throw std::logic_error("dissipation control of a free DOF");
  }
  last_iterations_ = 0;
  last_tangents_ = 0;
  bool breakdown = false;
  if (dissipation_newton(body, k, dissipation_increment, predictor_scale, max_iterations,
                         breakdown)) {
    return true;
  }
  if (!breakdown || refresh_ratio() == 0) return false;
  // The held-strength Newton broke down (a singular or overflowing step, a failed return
  // mapping): where a whole section softens uniformly it has no stiffness across it (the
  // verification bar). Once more from the predictor with the consistent tangent.
  set_consistent_softening_tangent(true);
  const bool solved = dissipation_newton(body, k, dissipation_increment, predictor_scale,
                                         max_iterations, breakdown);
  set_consistent_softening_tangent(false);
  return solved;
}

bool FeModel::dissipation_newton(int body, int k, double dissipation_increment,
                                 double predictor_scale, int max_iterations, bool& breakdown) {
  const int np = dofs_.dof_count() - dofs_.free_count();
  const int driven = dofs_.body_dof(body, k) - dofs_.free_count();  // among the prescribed DOFs
  // Predictor: the last increment of every DOF, scaled. Moving only the driven DOF would unload
  // the crack elastically after a snap-back (no plastic point: no dissipation to control).
  Eigen::VectorXd q = q_;
  if (last_increment_.size() == q.size()) q += predictor_scale * last_increment_;
  // The other prescribed DOFs stay at their targets; the driven one is the load factor.
  const double driven_predicted = q[dofs_.free_count() + driven];
  q.tail(np) = dofs_.prescribed_targets();
  q[dofs_.free_count() + driven] = driven_predicted;
  // On failure the committed residual is restored, so that reactions describe the committed state.
  auto fail = [&]() {
    assemble(q_, false);
    return false;
  };
  auto break_down = [&]() {
    breakdown = true;
    return fail();
  };
  const double scale = std::abs(dissipation_increment);
  bool refresh = true;
  int tangents = 0;
  double previous_merit = 0;
  // The held-strength tangent converges linearly where the softening points carry the response;
  // a new one each iteration then brings no gain (measured on the 60 % shear and twist curves:
  // tails of 15-25 factorisations at a rate of 0.85-0.9 each, ending in failure). After two fresh
  // tangents in a row that failed to reach refresh_ratio(), the remaining iterations use the
  // consistent tangent from the current iterate.
  const bool held_tangent = refresh_ratio() > 0;
  bool switched = false, fresh = false;
  int slow_fresh_tangents = 0;
  // Stagnation: an attempt whose merit has not halved within kStagnationTangents tangents fails at
  // once (the caller retries or halves the increment) instead of spending all max_iterations.
  // Divergence: so does one whose merit, after falling below its first value, rises above
  // kDivergenceRatio times the lowest it reached. Traced on 60 % twist with the gradient: the 17
  // failed attempts rose to 57-550 000 times their lowest merit, 20 of the 22 accepted ones never
  // above 40 times (one 465, one 110 000). With the rule the curve took 267 factorisations
  // instead of 319, to the same peak. Applied from the first iterate as well it took 226, but then
  // the uniformly softening bar, whose held-strength Newton rises from its first merit until it
  // breaks down, never reached the consistent-tangent retry (verification test); treating
  // divergence as a breakdown, with that retry, took 346.
  double merit_mark = std::numeric_limits<double>::infinity();
  double best_merit = std::numeric_limits<double>::infinity(), first_merit = 0;
  int mark_tangents = 0;
  auto finish = [&](bool ok) {
    if (switched) set_consistent_softening_tangent(false);
    return ok;
  };
  Eigen::VectorXd x2, a_free;
  double a_driven = 0;
  for (int it = 0; it < kModifiedIterationsPerTangent * max_iterations; ++it) {
    ++last_iterations_;
    assemble(q, refresh);
    if (assembly_failed_) return finish(break_down());
    const double reaction = residual_.tail(np).cwiseAbs().maxCoeff();
    const double unbalance = residual_.head(dofs_.free_count()).cwiseAbs().maxCoeff();
    const double constraint = step_dissipation_ - dissipation_increment;
    if (converged(unbalance, reaction) && std::abs(constraint) <= 1e-6 * scale) {
      commit(q, reaction);
      dofs_.set_rigid_dof_target(body, k, q[dofs_.free_count() + driven]);
      return finish(true);
    }
    // Both residuals in units of their tolerances: the tangent is remade when the larger one
    // falls to more than refresh_ratio() of its previous value in an iteration.
    const double merit =
        std::max(unbalance_merit(unbalance, reaction), std::abs(constraint) / (1e-6 * scale));
    if (merit <= 0.5 * merit_mark) {
      merit_mark = merit;
      mark_tangents = tangents;
    } else if (tangents - mark_tangents >= kStagnationTangents) {
      return finish(fail());
    }
    best_merit = std::min(best_merit, merit);
    if (it == 0) first_merit = merit;
    if (best_merit < first_merit && merit > kDivergenceRatio * best_merit) return finish(fail());
    if (!refresh && !(merit <= refresh_ratio() * previous_merit)) {
      slow_fresh_tangents = fresh && merit < previous_merit ? slow_fresh_tangents + 1 : 0;
      if (held_tangent && !switched && slow_fresh_tangents >= 2) {
        set_consistent_softening_tangent(true);
        switched = true;
      }
      assemble(q, true);
      refresh = true;
    }
    fresh = refresh;
    previous_merit = merit;
    // Bordered Newton step on [K_FF k_Fd; a_F^T a_d] [dq; dlambda] = -[r_F; g], solved with the
    // one factorisation of K_FF: dq = x1 - dlambda x2 (x2 and a from the last tangent).
    if (refresh) {
      if (++tangents > max_iterations) return finish(fail());
      if (!factorize_tangent()) return finish(break_down());
      x2 = solve_tangent(Eigen::VectorXd(tangent_.coupling_block().col(driven)));
      a_free = dissipation_gradient_.head(dofs_.free_count());
      a_driven = dissipation_gradient_[dofs_.free_count() + driven];
      refresh = false;
    }
    const Eigen::VectorXd x1 = solve_tangent(-residual_.head(dofs_.free_count()));
    if (!x1.allFinite() || !x2.allFinite()) return finish(break_down());
    const double denominator = a_driven - a_free.dot(x2);
    if (!(std::abs(denominator) > 0)) return finish(break_down());
    const double dlambda = (-constraint - a_free.dot(x1)) / denominator;
    q.head(dofs_.free_count()) += x1 - dlambda * x2;
    q[dofs_.free_count() + driven] += dlambda;
  }
  return finish(fail());
}

FeModel::Snapshot FeModel::snapshot() const {
  return {q_,
          last_increment_,
          committed_,
          dofs_.body_targets(),
          dissipated_energy_,
          last_step_dissipation_,
          peak_reaction_};
}

void FeModel::restore(const Snapshot& s) {
  q_ = s.q;
  last_increment_ = s.last_increment;
  committed_ = s.points;
  dofs_.set_body_targets(s.body_target);
  dissipated_energy_ = s.dissipated_energy;
  last_step_dissipation_ = s.last_step_dissipation;
  peak_reaction_ = s.peak_reaction;
  if (built_) assemble(q_, false);  // reactions of the restored state
}

Eigen::Matrix<double, 6, 1> FeModel::rigid_body_reaction(int body) const {
  Eigen::Matrix<double, 6, 1> r;
  for (int k = 0; k < 6; ++k) r[k] = built_ ? residual_[dofs_.body_dof(body, k)] : 0.0;
  return r;
}

Eigen::Matrix<double, 6, 1> FeModel::rigid_body_displacement(int body) const {
  Eigen::Matrix<double, 6, 1> u;
  for (int k = 0; k < 6; ++k) u[k] = built_ ? q_[dofs_.body_dof(body, k)] : 0.0;
  return u;
}

double FeModel::nodal_reaction_sum(const std::vector<int>& nodes, int component) const {
  double s = 0;
  for (int n : nodes) s += residual_[dofs_.node_dof(n, component)];
  return s;
}

Vec3 FeModel::node_displacement(int node) const {
  return dofs_.node_displacement(node, q_);
}

int FeModel::plastic_points() const {
  int n = 0;
  for (const auto& p : committed_) n += p.plastic ? 1 : 0;
  return n;
}

}  // namespace micpdem::unitcell
