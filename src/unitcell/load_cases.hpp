#pragma once
#include <functional>
#include <string>
#include <limits>
#include <string>
#include <vector>

#include "unitcell/fe_model.hpp"
#include "unitcell/material.hpp"
#include "unitcell/mesh.hpp"

namespace micpdem::unitcell {

// The two grains and the bridge, meshed, with the grain surface nodes that are tied to each
// grain's rigid reference node (kinematic coupling).
struct UnitCell {
  CellGeometry geometry;
  Mesh mesh;
  std::vector<int> coupled_nodes[2];  // grain 1 (fixed), grain 2 (driven)
  double mesh_seconds = 0;
};

// Couples the surface nodes of each grain that lie beyond its centre plane by more than
// coupling_offset_ratio * R (the far cap): at a -> R the bridge reaches the equator, so the
// coupled cap must stay clear of it. The default 0.6 keeps the edge of the rigid patch far enough
// from the contact that the shear stiffness converges on refinement (docs/unitcell.md, mesh
// convergence); at 0.3 refining the mesh near that edge kept stiffening the grains in shear.
inline constexpr double kDefaultCouplingOffsetRatio = 0.6;
UnitCell make_unit_cell(const CellGeometry& geometry, const MeshSizes& sizes,
                        double coupling_offset_ratio);

enum class LoadCase { kTension, kCompression, kShear, kBending, kTwist };
std::string to_string(LoadCase c);

struct CurvePoint {
  double displacement = 0;         // driven DOF of grain 2: m (translation) or rad (rotation)
  double force = 0;                // conjugate reaction: N or N m (about the contact point)
  double normal_force = 0;         // F_z on grain 2 (held at zero in shear, bending, twist), N
  double normal_displacement = 0;  // U_z of grain 2 (dilatancy in shear), m
  int iterations = 0;
  int plastic_points = 0;
};

struct LoadCaseOptions {
  int steps = 20;              // increments to the final displacement (after a small first one)
  double final_multiple = 4;   // final displacement = this x (strength estimate / stiffness)
  double stop_fraction = 0.3;  // stop once the force has fallen below this fraction of the peak
  int max_cutbacks = 4;
  // On a falling branch, an increment whose force drop exceeds this fraction of the peak halves
  // the next increments (down to 1/32 of the initial one) so that the softening curve is resolved.
  double max_force_drop = 0.1;
  double tolerance = 1e-7;  // Newton: unbalanced force / reaction (1e-7 N per N is plenty)
  // With tension softening (not in compression): once an increment dissipates energy, the path is
  // followed by dissipation control (FeModel::solve_dissipation_controlled), aiming at this many
  // increments for the fracture energy of the bridge section, G_f pi a^2, and at most
  // max_increments in all.
  int softening_steps = 40;
  int max_increments = 400;
  // One line per accepted or rejected increment (Newton iterations, tangents, time), for
  // diagnosing a load case; empty: none. Called from the case's thread (cases run concurrently).
  std::function<void(const std::string&)> trace;
};

struct LoadCaseResult {
  LoadCase load_case = LoadCase::kTension;
  std::vector<CurvePoint> curve;  // starts at (0, 0)
  double stiffness = 0;           // initial slope, N/m or N m/rad
  double peak = 0;                // largest |force| on the curve
  double peak_displacement = 0;
  double elastic_limit = 0;  // compression: force where the secant stiffness is 2 % below k
  bool reached_end = false;  // final displacement or post-peak stop reached (else Newton failed)
  bool dissipation_controlled = false;  // the path past the first plastic work followed so
  double dissipated_energy = 0;         // plastic work at the end of the curve, J
  // Slope of the last increment / stiffness: ~0 on a plateau, negative after a peak; well above 0
  // means the force was still rising where the curve ended. NaN without two increments.
  double end_tangent_ratio = std::numeric_limits<double>::quiet_NaN();
  // The peak is a strength, not just the last point: the force fell after it, or the curve
  // reached its end on a plateau (end_tangent_ratio below kPlateauTangentRatio).
  bool peak_found = false;
  int newton_iterations = 0;
  int factorizations = 0;  // tangents made and factorised (iterations reuse them)
  int free_dofs = 0;
  double seconds = 0;
  double assembly_seconds = 0, solve_seconds = 0;  // of which assembly / factorise+solve
};

// An end slope below this fraction of the initial stiffness counts as a plateau (the perfectly
// plastic tension cut-off ends at about 0.002).
inline constexpr double kPlateauTangentRatio = 0.02;

// One load case on grain 2 (grain 1 fixed), mixed control: tension/compression drive U_z with
// U_x, U_y free; shear drives U_x with U_z free (F_z = 0); bending drives theta_y about the
// contact point and twist theta_z, with U_z free. All other DOFs are held at zero.
LoadCaseResult run_load_case(const UnitCell& cell, const std::vector<MaterialParameters>& materials,
                             LoadCase load_case, const LoadCaseOptions& options);

// Strength estimate used to size the increments: sigma_t pi a^2 (tension, shear), sigma_c pi a^2
// (compression), the plastic moment 2.59 sigma_t a^3 (bending), sigma_t 2/3 pi a^3 (twist).
double strength_estimate(LoadCase load_case, const CellGeometry& g,
                         const MaterialParameters& cement);

}  // namespace micpdem::unitcell
