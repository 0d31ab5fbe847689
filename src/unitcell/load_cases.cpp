#include "unitcell/load_cases.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

namespace micpdem::unitcell {

UnitCell make_unit_cell(const CellGeometry& geometry, const MeshSizes& sizes,
                        double coupling_offset_ratio) {
  const auto start = std::chrono::steady_clock::now();
  UnitCell cell;
  cell.geometry = geometry;
  cell.mesh = mesh_unit_cell(geometry, sizes);
  const double r = geometry.grain_radius, zc = geometry.centre_z();
  for (std::size_t i = 0; i < cell.mesh.nodes.size(); ++i) {
    const Vec3& x = cell.mesh.nodes[i];
    for (int g = 0; g < 2; ++g) {
      const double sign = g == 0 ? -1.0 : 1.0;
      const Vec3 centre(0, 0, sign * zc);
      const bool on_surface = std::abs((x - centre).norm() - r) < 1e-6 * r;
      if (on_surface && sign * (x.z() - centre.z()) >= coupling_offset_ratio * r) {
        cell.coupled_nodes[g].push_back(static_cast<int>(i));
      }
    }
  }
  cell.mesh_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return cell;
}

std::string to_string(LoadCase c) {
  switch (c) {
    case LoadCase::kTension:
      return "tension";
    case LoadCase::kCompression:
      return "compression";
    case LoadCase::kShear:
      return "shear";
    case LoadCase::kBending:
      return "bending";
    case LoadCase::kTwist:
      return "twist";
  }
  return "?";
}

double strength_estimate(LoadCase load_case, const CellGeometry& g,
                         const MaterialParameters& cement) {
  const double a = g.bridge_radius_ratio * g.grain_radius;
  const double st = cement.tensile_yield_stress > 0 ? cement.tensile_yield_stress
                                                    : 0.1 * cement.compressive_yield_stress;
  switch (load_case) {
    case LoadCase::kTension:
    case LoadCase::kShear:
      return st * M_PI * a * a;
    case LoadCase::kCompression:
      return cement.compressive_yield_stress * M_PI * a * a;
    case LoadCase::kBending:
      return 2.59 * st * a * a * a;
    case LoadCase::kTwist:
      return st * 2.0 / 3.0 * M_PI * a * a * a;
  }
  return 0;
}

namespace {

// The driven rigid-body DOF of grain 2 for a load case (0-2 translations, 3-5 rotations) and the
// sign that makes the load positive; frees the DOFs the case leaves unloaded.
struct DrivenDof {
  int index = 2;
  double sign = 1.0;
};
DrivenDof constrain_load_case(FeModel& model, int body, LoadCase load_case) {
  int driven = 2;
  double sign = 1.0;
  switch (load_case) {
    case LoadCase::kTension:
    case LoadCase::kCompression:
      model.set_rigid_dof_free(body, 0);
      model.set_rigid_dof_free(body, 1);
      driven = 2;
      sign = load_case == LoadCase::kTension ? 1.0 : -1.0;
      break;
    case LoadCase::kShear:
      model.set_rigid_dof_free(body, 2);
      driven = 0;
      break;
    case LoadCase::kBending:
      model.set_rigid_dof_free(body, 2);
      driven = 4;
      break;
    case LoadCase::kTwist:
      model.set_rigid_dof_free(body, 2);
      driven = 5;
      break;
  }
  return {driven, sign};
}

// The fracture energy of the bridge section: what dissipation control divides into increments.
double bridge_fracture_energy(const CellGeometry& g, const MaterialParameters& cement) {
  const double a = g.bridge_radius_ratio * g.grain_radius;
  const double band = cement.softening_reference_length > 0 ? cement.softening_reference_length
                                                            : 0.1 * g.grain_radius;
  return 0.5 * cement.tensile_yield_stress *
         std::max(cement.tensile_ultimate_strain - cement.tensile_yield_stress / cement.young_modulus,
                  0.0) *
         band * M_PI * a * a;
}

// End tangent, whether a peak was found, and the elastic limit, from the finished curve.
void set_curve_features(LoadCaseResult& result) {
  const std::size_t n = result.curve.size();
  if (n >= 3 && result.stiffness > 0) {
    const CurvePoint& a = result.curve[n - 2];
    const CurvePoint& b = result.curve[n - 1];
    // Per unit of |displacement change|, so that a snap-back (force and displacement falling
    // together) reads as falling too.
    const double du = std::abs(b.displacement - a.displacement);
    result.end_tangent_ratio = du > 0
                                   ? (std::abs(b.force) - std::abs(a.force)) / du / result.stiffness
                                   : std::numeric_limits<double>::quiet_NaN();
    // A force that fell after its maximum is a peak even if Newton then stopped on the falling
    // branch; a plateau counts only if the curve reached its end (else it may still rise).
    const bool fell = std::abs(b.force) < 0.99 * result.peak;
    result.peak_found =
        fell || (result.reached_end && result.end_tangent_ratio < kPlateauTangentRatio);
  }
  // Elastic limit: where the secant stiffness first drops 2 % below the initial stiffness
  // (interpolated linearly in the secant ratio between the bracketing points).
  for (std::size_t i = 2; i < result.curve.size(); ++i) {
    const CurvePoint& p0 = result.curve[i - 1];
    const CurvePoint& p1 = result.curve[i];
    const double s0 = p0.force / p0.displacement / result.stiffness;
    const double s1 = p1.force / p1.displacement / result.stiffness;
    if (s1 < 0.98) {
      const double t = (s0 - 0.98) / (s0 - s1);
      const double d = p0.displacement + t * (p1.displacement - p0.displacement);
      result.elastic_limit = 0.98 * result.stiffness * d;
      break;
    }
  }
}

enum class Increment { kAccepted, kRetry, kStop };

constexpr double kPredictorCap = 4.0;
constexpr int kTangentsBeforeSwitch = 8;
constexpr int kCutbacksToTheCrackOnset = 4;

// Path following of one load case after the elastic probe: displacement control on the rising
// branch, dissipation control past the crack onset (when the cement softens), the increments sized
// by the force change. Each increment returns whether it was accepted, is to be retried smaller,
// or ends the curve.
class PathFollower {
 public:
  PathFollower(const UnitCell& cell, LoadCase load_case, const LoadCaseOptions& options,
               const MaterialParameters& cement, FeModel& model, int body, DrivenDof dof,
               LoadCaseResult& result, double probe, std::chrono::steady_clock::time_point start)
      : cell_(cell), load_case_(load_case), options(options), model(model), body(body),
        driven(dof.index), sign(dof.sign), result(result), start_(start), u(probe),
        strength_estimate_(strength_estimate(load_case, cell.geometry, cement)) {
    // Softening (not in compression, where the cement is confined and cracks play no part): past
    // the first plastic work, dissipation control, sized by the fracture energy of the bridge
    // section.
    softening_cement = cement.model == MaterialModel::kJ2Rankine && cement.tension_softening;
    const bool follow_softening = softening_cement && load_case != LoadCase::kCompression;
    base_dissipation = bridge_fracture_energy(cell.geometry, cement) /
                       std::max(options.softening_steps, 1);
    dissipation_step = base_dissipation;
    can_switch = follow_softening && base_dissipation > 0;
  }

  // Once the probe has given the stiffness: the final displacement and the first increment.
  void start_increments() {
    final_displacement =
        options.final_multiple * strength_estimate_ / std::max(result.stiffness, 1e-300);
    base_step = (final_displacement - u) / options.steps;
    step = base_step;
  }

  void record(double at) {
    const auto reaction = model.rigid_body_reaction(body);
    const auto displacement = model.rigid_body_displacement(body);
    CurvePoint p;
    p.displacement = at;
    p.force = reaction[driven] * sign;
    p.normal_force = reaction[2];
    p.normal_displacement = displacement[2];
    p.iterations = model.last_iterations();
    p.plastic_points = model.plastic_points();
    result.curve.push_back(p);
    result.newton_iterations += p.iterations;
  }

  // With softening every curve but compression has a peak at zero normal force (a fully cracked
  // section carries nothing), so it is followed past the final displacement until the force has
  // fallen from its peak (or max_increments).
  bool past_peak() const {
    return result.peak > 0 && std::abs(result.curve.back().force) < 0.99 * result.peak;
  }
  bool at_end() const {
    return !(u < final_displacement * (1 - 1e-12) || (can_switch && !past_peak()));
  }
  bool out_of_increments() const {
    return can_switch && static_cast<int>(result.curve.size()) >= options.max_increments;
  }

  Increment dissipation_increment() {
    result.dissipation_controlled = true;
    // Predictor: the last increment scaled to the dissipation asked for, by at most
    // predictor_cap (halved after each failure: right after the switch the last increment
    // dissipated little, and a capped-but-large predictor overshoots whatever the dissipation
    // asked for, measured to cost eight failed halvings at 100 % tension).
    const double predictor = std::min(dissipation_step / last_dd, predictor_cap);
    const FeModel::Snapshot before = model.snapshot();
    // A held-strength Newton that stays slow switches to the consistent tangent by itself, and
    // one that breaks down starts again with it (FeModel::solve_dissipation_controlled). A
    // second try with the consistent tangent after every failure, the rule before, cost more
    // than it saved: the whole 20-100 % run took 823 s with it and 653 s without, the peaks
    // within 2 % but at 100 % bending (docs/decisions/0002-unitcell-tension-regularisation.md).
    const bool solved =
        model.solve_dissipation_controlled(body, driven, dissipation_step, predictor);
    if (!solved) {
      trace_rejected("dissipation control: Newton failed", dissipation_step);
      result.newton_iterations += model.last_iterations();
      // The curve ends where dissipation control cannot follow it: after 2 max_cutbacks
      // failures in a row, or once the increment would fall below 1/256 of the initial one (the
      // floor of the force-change rule below). Without the floor, failures between rare
      // successes took the 100 % shear increment down to 1/20 000 of it and spent the last 66 s
      // of a 380 s curve that way, far down the falling branch.
      if (++failures > 2 * options.max_cutbacks || dissipation_step < base_dissipation / 128) {
        return Increment::kStop;
      }
      dissipation_step *= 0.5;
      predictor_cap *= 0.5;
      return Increment::kRetry;
    }
    predictor_cap = std::min(2 * predictor_cap, kPredictorCap);
    // An increment that changes the force by more than twice the resolution asked for is taken
    // back and retried with half the dissipation (a snap-back can release much of the force for
    // little dissipation), down to 1/256 of the initial increment.
    const double force_before = result.curve.back().force;
    const double force_after = model.rigid_body_reaction(body)[driven] * sign;
    if (std::abs(force_after - force_before) > 2 * options.max_force_drop * result.peak &&
        dissipation_step > base_dissipation / 256) {
      trace_rejected("force changed too much", dissipation_step);
      result.newton_iterations += model.last_iterations();
      model.restore(before);
      dissipation_step *= 0.5;
      return Increment::kRetry;
    }
    failures = 0;
    const double next = sign * model.rigid_body_displacement(body)[driven];
    const double change = accept(next);
    // Increments sized so that the force changes by a few per cent of the peak per increment.
    if (change > options.max_force_drop * result.peak) {
      dissipation_step *= 0.5;
    } else if (change < 0.5 * options.max_force_drop * result.peak &&
               model.last_tangents() <= 12) {  // linear convergence: 8-12 is normal
      dissipation_step = std::min(2 * dissipation_step, 64 * base_dissipation);
    }
    return Increment::kAccepted;
  }

  Increment displacement_increment() {
    const double next =
        u < final_displacement * (1 - 1e-12) ? std::min(u + step, final_displacement) : u + step;
    model.set_rigid_dof_target(body, driven, sign * next);
    // Once the crack has started (energy dissipated), a failure hands over to dissipation
    // control, so there is no point in spending the full Newton budget first.
    const int max_tangents = can_switch && last_dd > 0 ? kTangentsBeforeSwitch : 25;
    // With softening, an increment whose unbalance has not halved within kStagnationTangents
    // tangents is given up at once, as in dissipation control. Measured on 80 and 100 %
    // compression with the gradient (softening not followed there): each failed increment
    // wandered between 1e4 and 1e7 times the tolerance for all 25 tangents; with the rule the
    // two curves took 84 and 59 factorisations instead of 157 and 149 (42 s and 41 s instead of
    // 82 s and 94 s in the whole run), every point the same.
    const int stagnation = softening_cement ? FeModel::kStagnationTangents : 0;
    if (!model.solve(max_tangents, stagnation)) {
      trace_rejected("displacement control: Newton failed", next);
      result.newton_iterations += model.last_iterations();
      if (can_switch && model.dissipated_energy() > 0 && last_dd > 0) {
        by_dissipation = true;
        return Increment::kRetry;
      }
      // Before the first dissipation the failure brackets the onset of cracking, and the first
      // converged point past it hands over to dissipation control: four more halvings (to 1/256
      // of the increment) are allowed for that. Measured on 100 % tension on the refined mesh
      // of docs/unitcell.md (Mesh convergence): the neck cracks at once there, the increments
      // to the onset failed five times and the curve stopped at its last elastic point.
      const int allowed_cutbacks =
          options.max_cutbacks +
          (can_switch && model.dissipated_energy() == 0 ? kCutbacksToTheCrackOnset : 0);
      if (++cutbacks > allowed_cutbacks) return Increment::kStop;
      step *= 0.5;
      return Increment::kRetry;
    }
    const double previous_force = result.curve.back().force;
    const double previous_u = u;
    accept(next);
    const double f = result.curve.back().force;
    const double tangent_ratio =
        (std::abs(f) - std::abs(previous_force)) / (next - previous_u) / result.stiffness;
    if (can_switch && last_dd > 0 && tangent_ratio < 0.25) by_dissipation = true;
    if (std::abs(f) < std::abs(previous_force) &&
        std::abs(previous_force) - std::abs(f) > options.max_force_drop * result.peak &&
        step > base_step / 32) {
      step *= 0.5;
    }
    return Increment::kAccepted;
  }

  bool by_dissipation = false;

 private:
  // Attempts that are not accepted, for LoadCaseOptions::trace.
  void trace_rejected(const char* why, double dissipation_or_step) const {
    if (!options.trace) return;
    options.trace(fmt::format(
        "unitcell trace: a/R {:.3f} {} rejected ({}) at {:.6e} newton {} tangents {} {:.1f} s",
        cell_.geometry.bridge_radius_ratio, to_string(load_case_), why, dissipation_or_step,
        model.last_iterations(), model.last_tangents(), elapsed_seconds()));
  }
  double elapsed_seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }
  double accept(double next) {
    const double previous_force = result.curve.back().force;
    last_dd = model.last_step_dissipation();
    u = next;
    record(u);
    const double f = result.curve.back().force;
    if (options.trace) {
      options.trace(fmt::format(
          "unitcell trace: a/R {:.3f} {} u {:.6e} force {:.6e} dissipated {:.6e} J newton {} "
          "tangents {} {} {:.1f} s plastic points {}",
          cell_.geometry.bridge_radius_ratio, to_string(load_case_), u, f,
          model.dissipated_energy(), model.last_iterations(), model.last_tangents(),
          by_dissipation ? "dissipation" : "displacement", elapsed_seconds(),
          model.plastic_points()));
    }
    if (std::abs(f) > result.peak) {
      result.peak = std::abs(f);
      result.peak_displacement = u;
    }
    return std::abs(std::abs(f) - std::abs(previous_force));
  }

  const UnitCell& cell_;
  LoadCase load_case_;
  const LoadCaseOptions& options;
  FeModel& model;
  int body, driven;
  double sign;
  LoadCaseResult& result;
  std::chrono::steady_clock::time_point start_;
  double u;
  double strength_estimate_;
  double final_displacement = 0, base_step = 0, step = 0;
  int cutbacks = 0;
  bool softening_cement = false, can_switch = false;
  double base_dissipation = 0, dissipation_step = 0;
  double last_dd = 0;  // dissipation of the last accepted increment
  double predictor_cap = kPredictorCap;
  int failures = 0;
};

}  // namespace

LoadCaseResult run_load_case(const UnitCell& cell, const std::vector<MaterialParameters>& materials,
                             LoadCase load_case, const LoadCaseOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  FeModel model(cell.mesh, materials);
  model.set_tolerance(options.tolerance);
  model.add_rigid_body(cell.coupled_nodes[0], Vec3::Zero());
  const int body = model.add_rigid_body(cell.coupled_nodes[1], Vec3::Zero());
  const DrivenDof dof = constrain_load_case(model, body, load_case);
  LoadCaseResult result;
  result.load_case = load_case;
  result.curve.push_back({});
  // A probe far inside the elastic range gives the stiffness and scales the increments.
  const MaterialParameters& cement =
      materials[std::min<std::size_t>(kCement, materials.size() - 1)];
  const bool rotation = dof.index >= 3;
  const double probe = (rotation ? 1e-6 : 1e-6 * cell.geometry.grain_radius) * 1e-2;
  model.set_rigid_dof_target(body, dof.index, dof.sign * probe);
  if (!model.solve()) return result;
  PathFollower path(cell, load_case, options, cement, model, body, dof, result, probe, start);
  path.record(probe);
  result.stiffness = result.curve.back().force / probe;
  result.free_dofs = model.free_dof_count();
  path.start_increments();
  // reached_end: the loop ended normally (final displacement, past the peak with softening, or
  // the force fell below stop_fraction), not on Newton failures or max_increments.
  while (true) {
    if (path.at_end()) {
      result.reached_end = true;
      break;
    }
    if (path.out_of_increments()) break;
    const Increment done =
        path.by_dissipation ? path.dissipation_increment() : path.displacement_increment();
    if (done == Increment::kStop) break;
    if (done == Increment::kRetry) continue;
    if (result.peak > 0 &&
        std::abs(result.curve.back().force) < options.stop_fraction * result.peak) {
      result.reached_end = true;
      break;
    }
  }
  result.dissipated_energy = model.dissipated_energy();
  set_curve_features(result);
  result.factorizations = model.factorizations();
  result.assembly_seconds = model.assembly_seconds();
  result.solve_seconds = model.solve_seconds();
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace micpdem::unitcell
