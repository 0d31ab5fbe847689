#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "unitcell/geometry.hpp"
#include "unitcell/load_cases.hpp"
#include "unitcell/material.hpp"
#include "unitcell/mesh.hpp"

namespace micpdem::unitcell {

// Crack-band width of the tensile softening law in units of R (docs/unitcell.md, material
// model): the ultimate strain holds over a band as wide as the grain radius, so the fracture energy
// scales with R and the cell stays geometrically similar at any grain size.
inline constexpr double kDefaultSofteningBandRatio = 1.0;
// Gradient length / R of softening_regularisation = "gradient" (docs/unitcell.md).
inline constexpr double kDefaultGradientLengthRatio = 0.05;

// Everything `micpdem unitcell CONFIG.toml` needs (docs/unitcell.md lists the keys).
struct UnitCellConfig {
  std::filesystem::path file;
  double grain_radius = 2.125e-4;  // m: D50 = 0.425 mm of the study's sand
  double gap_ratio = 0.02;         // g/R, the same at every level
  // coupled cap starts this x R beyond each grain's centre
  double coupling_offset_ratio = kDefaultCouplingOffsetRatio;
  std::vector<double> levels = {20, 40, 60, 80, 100};  // %
  LevelMappingConfig mapping;
  MaterialParameters grain{MaterialModel::kElastic, 70e9, 0.3};
  MaterialParameters cement{MaterialModel::kJ2Rankine, 60e9, 0.3, 40e6, 4e6, 0.35e-3, false};
  MeshSizes mesh{0.4, 0.004, 2.0, 0.1, 1.0, 0.2};
  std::vector<LoadCase> cases = {LoadCase::kTension, LoadCase::kCompression, LoadCase::kShear,
                                 LoadCase::kBending, LoadCase::kTwist};
  LoadCaseOptions load;
  // Table whose friction and rolling-resistance columns (not given by the FE model) are copied,
  // interpolated at each level, into the output table.
  std::filesystem::path friction_table;
};

// Reads and validates; throws InputError with file, key, value and what is valid.
UnitCellConfig load_unit_cell_config(const std::filesystem::path& file);

}  // namespace micpdem::unitcell
