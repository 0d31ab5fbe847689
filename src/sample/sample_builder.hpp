#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "core/types.hpp"
#include "particles/particle_store.hpp"
#include "sample/packing.hpp"
#include "sample/sample_config.hpp"
#include "walls/wall.hpp"

namespace micpdem {

// What a generated [sample] turned out as (summary.json "sample", packing.txt, grading.csv).
struct SampleReport {
  bool generated = false;
  std::string distribution;          // describe() of the target (real sizes)
  std::string scaling;               // "none", "grain_size", "sample_size"
  double grain_scale_factor = 1;     // diameters / real diameters
  double geometry_scale_factor = 1;  // container / requested container (sample_size)
  Container container;               // as generated
  std::size_t grains = 0;
  double target_porosity = 0;
  PackedSample packing;
  double d50 = 0;                    // m, of the generated grains (by mass)
  double sample_to_grain_ratio = 0;  // smallest container dimension / d50
  double max_grading_deviation = 0;  // fraction passing, generated vs target (scaled)
  std::string grading_csv;
  std::size_t spheres = 0;  // grains + extra members of template clumps
  std::size_t template_clumps = 0;
  std::size_t clumps = 0;  // random clumps
  std::size_t grains_in_clumps = 0;
  double clump_fraction_requested = 0, clump_fraction_achieved = 0;
  int clump_size = 0;
  std::string packing_text;  // the saved packing file ("" if not saved)
  std::string save_name;
};

// Where a sample's grains come from in the scenario: the material they are made of, the seed of
// the sizes, packing and clumps, and "FILE: [sample]" for error messages.
struct SampleSource {
  MaterialIndex material = 0;
  double density = 0;  // kg/m^3, of that material
  std::uint64_t seed = 1;
  std::string where;
};

// Generates the [sample] packing (sizes, scaling, packing, clumping) and appends its grains to
// `particles`, its container walls to `walls` and its clumps (particle ids) to `clump_groups`.
// `packed`, when given, is this sample's packing as generated before (a resume's checkpoint
// carries it): it is used instead of packing again, the rest is done as always. Throws InputError.
void generate_sample(const SampleConfig& config, const SampleSource& source,
                     ParticleStore& particles, std::vector<Wall>& walls,
                     std::vector<std::vector<ParticleId>>& clump_groups, SampleReport& report,
                     const PackedSample* packed = nullptr);

}  // namespace micpdem
