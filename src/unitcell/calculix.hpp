#pragma once
#include <filesystem>
#include <optional>
#include <vector>

#include "unitcell/material.hpp"
#include "unitcell/mesh.hpp"

namespace micpdem::unitcell {

// An independent reference: the same mesh and nodal boundary conditions as an Abaqus-style
// CalculiX deck (C3D10, *ELASTIC, *PLASTIC for J2), solved by `ccx`. Only nodal displacement
// control (no rigid bodies), which covers pure translations of the grains.
struct CalculixProblem {
  const Mesh* mesh = nullptr;
  std::vector<MaterialParameters> region_materials;  // kElastic or kJ2
  struct Fixed {
    int node;
    int component;  // 0, 1, 2
    double value;   // final value, ramped linearly over the step
  };
  std::vector<Fixed> constraints;
  std::vector<int> output_nodes;  // reaction totals are printed for this set
  int increments = 1;             // fixed increments (*STATIC, DIRECT)
};

// Writes the deck `job.inp` into `folder`.
void write_calculix_deck(const CalculixProblem& problem, const std::filesystem::path& folder);

// Runs `ccx job` in `folder` and returns the total reaction force on the output set at the end
// of each increment; nullopt if ccx is missing or failed.
std::optional<std::vector<Vec3>> run_calculix(const std::filesystem::path& folder);

}  // namespace micpdem::unitcell
