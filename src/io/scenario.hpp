#pragma once
#include <cstdint>
#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "bonds/bond_parameters.hpp"
#include "bonds/cementation.hpp"
#include "core/types.hpp"
#include "damage/damage_config.hpp"
#include "lab/compression_config.hpp"
#include "lab/heap_config.hpp"
#include "lab/triaxial_config.hpp"
#include "materials/material.hpp"
#include "sample/sample_config.hpp"
#include "walls/wall.hpp"

namespace micpdem {

// Plain configuration structs, filled from a scenario TOML file and validated there. The engine
// never sees TOML: build_simulation() turns these into engine objects. Keys are documented in
// docs/scenario-format.md.

struct ParticleSourceConfig {
  enum class Kind { kFile, kSphere, kLattice };
  Kind kind = Kind::kFile;
  std::string material;
  // kFile: "x y z r [clump]" per line, resolved against the scenario folder; spheres with the
  // same clump number > 0 form one rigid clump.
  std::filesystem::path file;
  // kFile: largest overlap of two spheres (not of one clump) relative to the smaller radius that
  // is accepted (with a warning above 0.01); more is an error.
  double max_overlap = 0.5;
  Vec3 center = Vec3::Zero();                       // kSphere
  double radius = 0;                                // kSphere, kLattice
  bool fixed = false;                               // kSphere
  Vec3 lower = Vec3::Zero(), upper = Vec3::Zero();  // kLattice: box of the centres
  double spacing = 0;                               // kLattice
  double jitter = 0;                                // kLattice: uniform +- jitter per axis, m
  Vec3 velocity = Vec3::Zero();
  Vec3 angular_velocity = Vec3::Zero();
  // kSphere with fixed = true: prescribed velocity / angular velocity against time (empty: none).
  VectorPath velocity_path, angular_velocity_path;
};

struct WallConfig {
  Wall wall;  // geometry, motion and removal
  std::string material;
};

struct StopConfig {
  std::uint64_t max_steps = 0;  // 0: no step limit
  double max_time = std::numeric_limits<double>::infinity();
  double kinetic_energy_below = -1;    // J; < 0: not used
  double unbalanced_force_below = -1;  // -; < 0: not used
  std::uint64_t check_interval = 100;
  std::uint64_t min_steps = 0;  // quiescence is not tested before this many steps
};

struct OutputConfig {
  std::uint64_t history_interval = 100;  // steps between history.csv rows
  std::uint64_t snapshot_interval = 0;   // steps between ParaView snapshots; 0: first and last
  bool particles_vtk = true;
  bool contacts_vtk = true;
  bool plots = true;  // PNG/SVG plots with gnuplot at the end of the run (docs/plots.md)
  // checkpoint.bin for --resume (docs/reliability.md): every this many steps (0: never) and/or
  // when this many wall-clock minutes have passed since the last one (0: never).
  std::uint64_t checkpoint_interval = 0;
  double checkpoint_wall_minutes = 0;
  // Particle ids whose contact + bond force and torque go into history.csv (fixed spheres of
  // [[particles]] type = "sphere" are always there).
  std::vector<std::uint64_t> track_particles;
};

// [bonds]: when and which pairs are bonded, and where their parameters come from; the keys that
// enter the bond law are BondLawOptions' (bonds/bond_parameters.hpp).
struct BondConfig : BondLawOptions {
  bool enabled = false;
  double create_at_time = 0.0;  // s
  double time_step = 0.0;       // s: the time step from bond creation on; 0 keeps [simulation]'s
  bool time_step_auto = false;  // "auto": time_step_safety x min(grains', bonds' critical step)
  double distance_factor = 1.0;
  // How a new bond's reference state is set (BondCreation::Reference, docs/bonds.md).
  enum class Reference { kKeepCompression, kStressFree, kYade };
  Reference reference = Reference::kKeepCompression;
  std::vector<std::string> walls;  // names of walls that grains are bonded to (default none)
  LevelRule level_rule = LevelRule::kMin;
  bool explicit_parameters = false;  // parameters = "explicit" instead of "table"
  std::filesystem::path table;       // parameters = "table"
  LevelInterpolation interpolation = LevelInterpolation::kLinear;
  bool bond_zero_level = false;      // bond pairs whose level is 0 (with the table's 0 % row)
  // [bonds.table_scale]: column name -> multiplier on every row (a calibrated set's multipliers).
  std::vector<std::pair<std::string, double>> table_scale;
  // [bonds.table_scale_exponent]: column name -> p; each row's value also times
  // (row level / 50 %)^p (BondTable::scaled).
  std::vector<std::pair<std::string, double>> table_scale_exponent;
  // How cohesions follow [sample] scaling = "grain_size" by s (docs/bonds.md "Bonds and gravity"):
  // "stress" keeps C (Pa): bond stresses, and so the confined and compressive response, are
  // unchanged; "bond_number" multiplies every cohesion by s, so that a bond holds the same number
  // of its grains' weights as at the real size (heaps, slumps, spalling under gravity).
  bool cohesion_scaling_bond_number = false;
  // parameters = "explicit" (one set for every bond):
  double normal_cohesion = 0, shear_cohesion = 0;  // Pa
  double contact_modulus = 0;                      // Pa
  double stiffness_ratio = 0;
  double friction_angle = 0;  // rad
  double rolling_friction_coefficient = std::numeric_limits<double>::infinity();
};

// [cementation]: how levels are spread over the grains.
struct CementationConfig {
  enum class Model { kHomogeneous, kBinary, kGraded };
  Model model = Model::kHomogeneous;
  double level = 100.0;                  // %: homogeneous, and the cemented grains of binary
  double cemented_fraction = 0.5;        // binary
  std::vector<CementationGroup> groups;  // graded (from a model table or given)
  std::string source;                    // what the groups came from, for the summary
};

struct Scenario {
  std::filesystem::path file;
  std::string name = "scenario";
  std::uint64_t seed = 1;
  std::optional<double> time_step;  // s; absent: time_step_safety * critical
  double time_step_safety = 0.3;
  bool allow_time_step_above_critical = false;
  // Health checks (sim/health.hpp) that print a warning instead of stopping the run.
  std::vector<std::string> health_warn_only;
  Vec3 gravity = Vec3(0, 0, -9.81);
  double local_damping = 0.0;
  double verlet_skin = 0.0;  // m; 0: 0.3 * mean radius
  int sort_interval = 20;
  std::vector<Material> materials;
  std::vector<ParticleSourceConfig> particles;
  std::vector<WallConfig> walls;
  StopConfig stop;
  OutputConfig output;
  BondConfig bonds;
  CementationConfig cementation;
  SampleConfig sample;
  HeapConfig heap;
  HeapConfig slump;  // [slump]: the heap procedure in a box (docs/slump.md)
  CompressionConfig compression;
  TriaxialConfig triaxial;
  DamageConfig damage;  // [damage]: crack and strain maps, failure mode (docs/damage.md)
};

// Reads and validates a scenario. Throws InputError with a one-line message naming the file, the
// key, the value and what would be valid.
Scenario load_scenario(const std::filesystem::path& file);
// The same for TOML text that was not read from a file (e.g. built in Python): `file` names it in
// the messages and its folder is the one that relative paths in the scenario resolve against.
Scenario load_scenario_text(const std::string& text, const std::filesystem::path& file);

}  // namespace micpdem
