#include "sample/sample_builder.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstddef>

#include "core/error.hpp"
#include "sample/clumping.hpp"
#include "sample/size_distribution.hpp"

namespace micpdem {

namespace {

SizeDistribution target_distribution(const SampleConfig& c) {
  if (c.distribution_type == "mono") return SizeDistribution::mono(c.diameter);
  if (c.distribution_type == "uniform") {
    return SizeDistribution::uniform(c.min_diameter, c.max_diameter);
  }
  if (c.distribution_type == "mixture") {
    return SizeDistribution::mixture(c.diameters, c.mass_fractions);
  }
  return SizeDistribution::read_sieve_csv(c.sieve_file);
}

std::string packing_file_text(const SampleReport& r, const std::vector<std::uint64_t>& clump_of) {
  std::string out =
      "# micpdem packing: x y z r [m] clump (0: free grain, k > 0: member of clump k)\n";
  out += fmt::format("# container: {}\n", r.container.describe());
  out +=
      fmt::format("# grains: {}, porosity: {:.6f} (target {:.6f}), coordination: {:.4f}\n",
                  r.grains, r.packing.porosity, r.target_porosity, r.packing.coordination_number);
  out += fmt::format("# distribution: {}; scaling: {}, grain scale factor {:.6g}\n", r.distribution,
                     r.scaling, r.grain_scale_factor);
  out += fmt::format(
      "# spheres: {}; template clumps: {}; random clumps: {} of {} spheres ({:.4f} "
      "of the spheres)\n",
      r.spheres, r.template_clumps, r.clumps, r.clump_size, r.clump_fraction_achieved);
  for (std::size_t i = 0; i < r.packing.centers.size(); ++i) {
    const Vec3& x = r.packing.centers[i];
    out += fmt::format("{:.17g} {:.17g} {:.17g} {:.17g} {}\n", x.x(), x.y(), x.z(),
                       r.packing.radii[i], clump_of[i]);
  }
  return out;
}

}  // namespace

void generate_sample(const SampleConfig& c, const SampleSource& source, ParticleStore& particles,
                     std::vector<Wall>& walls, std::vector<std::vector<ParticleId>>& clump_groups,
                     SampleReport& report, const PackedSample* packed) {
  const std::string& where = source.where;
  const MaterialIndex material = source.material;
  const SizeDistribution real = target_distribution(c);
  Container container = c.container;
  const double solid = (1.0 - c.porosity) * container.volume();
  double grain_scale = 1.0;
  std::size_t count = 0;
  switch (c.scaling) {
    case SampleConfig::Scaling::kNone:
      report.scaling = "none";
      count = static_cast<std::size_t>(std::llround(solid / real.mean_grain_volume()));
      break;
    case SampleConfig::Scaling::kGrainSize:
      report.scaling = "grain_size";
      if (c.grains > 0) {
        count = c.grains;
        grain_scale = std::cbrt(solid / (static_cast<double>(count) * real.mean_grain_volume()));
      } else {
        grain_scale = c.grain_scale_factor;
        count = static_cast<std::size_t>(std::llround(
            solid / (real.mean_grain_volume() * grain_scale * grain_scale * grain_scale)));
      }
      break;
    case SampleConfig::Scaling::kSampleSize: {
      report.scaling = "sample_size";
      count = c.grains;
      const double shrink =
          std::cbrt(static_cast<double>(count) * real.mean_grain_volume() / solid);
      container.diameter *= shrink;
      container.height *= shrink;
      container.size *= shrink;
      report.geometry_scale_factor = shrink;
      break;
    }
  }
  constexpr std::size_t kMaxGrains = 2'000'000;
  if (count == 0 || count > kMaxGrains) {
    throw InputError(fmt::format(
        "{} the {} at porosity {:g} holds {} grains of {}: must be 1 to {}; use scaling = "
        "\"grain_size\" or \"sample_size\" with grains = N",
        where, container.describe(), c.porosity, count, real.describe(), kMaxGrains));
  }
  // A separate random stream for the sizes, the packing and the clumps.
  const std::vector<double> diameters =
      real.scaled(grain_scale).sample_diameters(count, source.seed ^ 0x5eed5a3b1e5ULL);
  PackingSettings settings = c.packing;
  if (c.template_fraction > 0) {
    settings.template_fraction = c.template_fraction;
    settings.clump_template = c.template_shape == "triangle"
                                  ? ClumpTemplate::triangle()
                                  : ClumpTemplate::row(c.template_spheres);
  }
  settings.density = source.density;
  double fit = 1.0;
  if (packed) {
    if (packed->grain_diameters.size() != count) {
      throw InputError(fmt::format("{} the stored packing holds {} grains, the scenario {}", where,
                                   packed->grain_diameters.size(), count));
    }
    report.packing = *packed;
    fit = packed->scale_factor;
  } else {
    try {
      report.packing = generate_packing(container, diameters, settings, &fit);
    } catch (const InputError& e) {
      throw InputError(fmt::format("{} {}", where, e.what()));
    }
  }
  grain_scale *= fit;  // the packing fills the container exactly: a factor within ~1/N of 1
  report.generated = true;
  report.distribution = real.describe();
  report.grain_scale_factor = grain_scale;
  report.container = container;
  report.grains = count;
  report.target_porosity = c.porosity;
  const std::vector<double>& final_diameters = report.packing.grain_diameters;
  const std::size_t spheres = report.packing.radii.size();
  report.spheres = spheres;
  report.template_clumps = report.packing.template_clumps;
  const SizeDistribution target = real.scaled(grain_scale);
  report.max_grading_deviation = max_grading_deviation(target, final_diameters);
  report.grading_csv = grading_csv(target, final_diameters);
  report.d50 = mass_median_diameter(final_diameters);
  report.sample_to_grain_ratio = container.smallest_dimension() / report.d50;

  // Template clumps keep their numbers; random clumps of free spheres follow them.
  std::vector<std::uint64_t> clump_of(report.packing.clump.begin(), report.packing.clump.end());
  report.clump_size = c.clump_size;
  report.clump_fraction_requested = c.clump_fraction;
  const ParticleId first = static_cast<ParticleId>(particles.size());
  {
    std::vector<std::vector<ParticleId>> templates(report.packing.template_clumps);
    for (std::size_t i = 0; i < spheres; ++i) {
      if (clump_of[i] > 0) templates[clump_of[i] - 1].push_back(first + static_cast<ParticleId>(i));
    }
    for (auto& members : templates) clump_groups.push_back(std::move(members));
  }
  if (c.clump_fraction > 0) {
    ClumpingRequest request;
    request.fraction = c.clump_fraction;
    request.size = c.clump_size;
    request.touching_gap = c.touching_gap;
    request.seed = source.seed ^ 0xc1a3b5ULL;
    const ClumpingResult clumps =
        choose_clumps(report.packing.centers, report.packing.radii, request, &report.packing.clump);
    for (std::size_t k = 0; k < clumps.groups.size(); ++k) {
      std::vector<ParticleId> ids;
      for (std::uint32_t i : clumps.groups[k]) {
        clump_of[i] = report.packing.template_clumps + k + 1;
        ids.push_back(first + i);
      }
      clump_groups.push_back(std::move(ids));
    }
    report.clumps = clumps.groups.size();
    report.grains_in_clumps = clumps.grains_in_clumps;
    report.clump_fraction_achieved = clumps.achieved_fraction;
  }
  const double density = source.density;
  for (std::size_t i = 0; i < spheres; ++i) {
    particles.add(report.packing.centers[i], report.packing.radii[i], density, material);
  }
  if (c.container_walls) {
    for (const Wall& w : container.walls(material)) walls.push_back(w);
  }
  report.save_name = c.save;
  if (!c.save.empty()) report.packing_text = packing_file_text(report, clump_of);
}

}  // namespace micpdem
