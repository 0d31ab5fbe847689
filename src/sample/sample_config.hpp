#pragma once
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "sample/packing.hpp"

namespace micpdem {

// [sample]: a packing generated at the start (docs/samples.md).
struct SampleConfig {
  bool enabled = false;
  std::string material;
  Container container;
  double porosity = 0.4;
  enum class Scaling { kNone, kGrainSize, kSampleSize };
  Scaling scaling = Scaling::kNone;
  std::size_t grains = 0;         // grain_size / sample_size: the number of grains
  double grain_scale_factor = 0;  // grain_size alternative to `grains`: explicit factor
  // [sample.distribution]
  std::string distribution_type = "mono";  // mono | uniform | mixture | sieve
  double diameter = 0, min_diameter = 0, max_diameter = 0;
  std::vector<double> diameters, mass_fractions;
  std::filesystem::path sieve_file;
  // [sample.clumps]
  double clump_fraction = 0;
  int clump_size = 3;
  double touching_gap = 0.05;
  // [sample.templates]: a fraction of the inserted grains as template clumps
  double template_fraction = 0;
  std::string template_shape;  // "row" or "triangle"
  int template_spheres = 3;    // row
  // [sample.packing]
  PackingSettings packing;
  bool container_walls = true;       // add the container's walls to the simulation
  std::string save = "packing.txt";  // written in the output folder ("" = not saved)
};

}  // namespace micpdem
