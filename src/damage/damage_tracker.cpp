#include "damage/damage_tracker.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "core/atomic_file.hpp"
#include "damage/gnuplot.hpp"

namespace micpdem {

namespace {

using json = nlohmann::json;

std::vector<Vec3> positions_by_id(const Simulation& sim) {
  const ParticleStore& p = sim.particles();
  std::vector<Vec3> x(p.size());
  for (std::size_t pid = 0; pid < p.size(); ++pid) {
    x[pid] = p.position[p.index_of(static_cast<ParticleId>(pid))];
  }
  return x;
}

// The p-quantile (0..1) of the finite values.
double quantile(std::vector<double> v, double p) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }), v.end());
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const double at = p * static_cast<double>(v.size() - 1);
  const std::size_t k = static_cast<std::size_t>(at);
  if (k + 1 >= v.size()) return v.back();
  return v[k] + (at - static_cast<double>(k)) * (v[k + 1] - v[k]);
}

}  // namespace

DamageTracker::Snapshot DamageTracker::take(const Simulation& sim, std::size_t row, double load,
                                            double strain) const {
  Snapshot s;
  s.row = row;
  s.time = sim.time();
  s.load = load;
  s.axial_strain = strain;
  s.cracks = sim.cracks().size();
  s.position = positions_by_id(sim);
  return s;
}

void DamageTracker::observe(const Simulation& sim, std::size_t rows, double load,
                            double axial_strain) {
  if (rows == 0 || rows == last_row_) return;
  last_row_ = rows;
  if (reference_.empty()) {
    reference_ = positions_by_id(sim);
    reference_time_ = sim.time();
    reference_cracks_ = sim.cracks().size();
    const ParticleStore& p = sim.particles();
    radius_.resize(p.size());
    for (std::size_t pid = 0; pid < p.size(); ++pid) {
      radius_[pid] = p.radius[p.index_of(static_cast<ParticleId>(pid))];
    }
    const BondSlots& bonds = sim.bonds();
    for (std::size_t b = 0; b < bonds.size(); ++b) {
      if (bonds.intact[b]) reference_bonds_.emplace_back(bonds.id_1[b], bonds.id_2[b]);
    }
    pairs_ = reference_pairs(reference_, radius_, reference_bonds_);
    mean_distance_ = mean_initial_distance(pairs_);
    threshold_ = config_.separation_fraction * mean_distance_;
    neighbours_ = make_neighbourhood(
        reference_.size(), pairs_within(reference_, radius_, config_.strain_neighbour_factor));
    column_ = column_geometry(reference_, radius_);
    const double cell =
        config_.map_cell_size > 0 ? config_.map_cell_size : 1.5 * column_.mean_grain_diameter;
    unrolled_ = surface_layout(reference_, column_, SurfaceView::kUnrolled, cell);
    face_ = surface_layout(reference_, column_, SurfaceView::kFace, cell);
    detached_at_reference_ = detached_grains(reference_, radius_, reference_bonds_, 0.02);
  }
  const bool every = (rows - 1) % config_.snapshot_every_rows == 0;
  const bool peak = peak_.position.empty() || load > peak_.load;
  if (!every && !peak) return;
  Snapshot s = take(sim, rows, load, axial_strain);
  if (peak) peak_ = s;
  if (every) snapshots_.push_back(std::move(s));
}

std::vector<PointArray> DamageTracker::point_arrays(const Simulation& sim) const {
  const std::size_t n = sim.particles().size();
  std::vector<PointArray> out;
  PointArray strain{"green_lagrange_strain", 9, std::vector<double>(9 * n, 0.0)};
  PointArray equivalent{"equivalent_strain", 1, std::vector<double>(n, 0.0)};
  PointArray volumetric{"volumetric_strain", 1, std::vector<double>(n, 0.0)};
  PointArray residual{"nonaffine_residual", 1, std::vector<double>(n, 0.0)};
  PointArray distance{"max_pair_distance_change", 1, std::vector<double>(n, 0.0)};
  // Before the reference (loading not started) every array is 0, so that the series lines up.
  if (!reference_.empty() && n == reference_.size()) {
    const std::vector<Vec3> x = positions_by_id(sim);
    const std::vector<GrainStrain> g = grain_strains(reference_, x, neighbours_);
    for (std::size_t i = 0; i < n; ++i) {
      for (int a = 0; a < 3; ++a) {
        for (int b = 0; b < 3; ++b) strain.values[9 * i + 3 * a + b] = g[i].green_lagrange(a, b);
      }
      equivalent.values[i] = equivalent_strain(g[i].green_lagrange);
      volumetric.values[i] = g[i].green_lagrange.trace();
      residual.values[i] = g[i].nonaffine_residual;
    }
    distance.values = grain_max_distance_change(n, pairs_, relative_distance_change(pairs_, x));
    for (double& v : distance.values) v = std::isfinite(v) ? v : 0.0;  // no pair: 0 in ParaView
  }
  out.push_back(std::move(strain));
  out.push_back(std::move(equivalent));
  out.push_back(std::move(volumetric));
  out.push_back(std::move(residual));
  out.push_back(std::move(distance));
  return out;
}

std::string DamageTracker::pairs_vtu(const Simulation& sim) const {
  if (reference_.empty()) return "";
  const std::vector<Vec3> x = positions_by_id(sim);
  const std::vector<double> change = relative_distance_change(pairs_, x);
  const std::vector<std::uint8_t> separated = separated_pairs(pairs_, x, threshold_);
  std::string out = fmt::format(
      "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" "
      "byte_order=\"LittleEndian\" header_type=\"UInt64\">\n  <UnstructuredGrid>\n"
      "    <Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">\n      <CellData "
      "Scalars=\"relative_distance_change\">\n",
      2 * pairs_.size(), pairs_.size());
  out +=
      "        <DataArray type=\"Float64\" Name=\"relative_distance_change\" format=\"ascii\">\n";
  for (double c : change) out += fmt::format("{}\n", c);
  out +=
      "        </DataArray>\n        <DataArray type=\"UInt8\" Name=\"separated\" "
      "format=\"ascii\">\n";
  for (std::uint8_t s : separated) out += fmt::format("{}\n", s);
  out +=
      "        </DataArray>\n        <DataArray type=\"UInt8\" Name=\"initially_bonded\" "
      "format=\"ascii\">\n";
  for (const ReferencePair& p : pairs_) out += fmt::format("{}\n", p.bonded ? 1 : 0);
  out +=
      "        </DataArray>\n      </CellData>\n      <Points>\n        <DataArray "
      "type=\"Float64\" Name=\"position\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (const ReferencePair& p : pairs_) {
    const Vec3& a = x[p.grain_1];
    const Vec3& b = x[p.grain_2];
    out += fmt::format("{} {} {}\n{} {} {}\n", a.x(), a.y(), a.z(), b.x(), b.y(), b.z());
  }
  out +=
      "        </DataArray>\n      </Points>\n      <Cells>\n        <DataArray "
      "type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
  for (std::size_t c = 0; c < 2 * pairs_.size(); ++c) out += fmt::format("{}\n", c);
  out +=
      "        </DataArray>\n        <DataArray type=\"Int64\" Name=\"offsets\" "
      "format=\"ascii\">\n";
  for (std::size_t c = 1; c <= pairs_.size(); ++c) out += fmt::format("{}\n", 2 * c);
  out +=
      "        </DataArray>\n        <DataArray type=\"UInt8\" Name=\"types\" "
      "format=\"ascii\">\n";
  for (std::size_t c = 0; c < pairs_.size(); ++c) out += "3\n";
  out += "        </DataArray>\n      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n";
  return out;
}

FailureMetrics DamageTracker::metrics(const Simulation& sim, const std::vector<Vec3>& x,
                                      std::size_t cracks) const {
  FailureMetrics m;
  // Crack points: grain-grain bonds broken since the reference; without enough of them (little
  // cementation) the midpoints of the separated pairs.
  std::vector<Vec3> points;
  std::set<std::pair<ParticleId, ParticleId>> broken;
  for (std::size_t k = 0; k < cracks && k < sim.cracks().size(); ++k) {
    const CrackRecord& c = sim.cracks()[k];
    if (c.wall >= 0) continue;
    broken.emplace(c.id_1, c.id_2);
    if (k >= reference_cracks_) points.push_back(c.position);
  }
  m.crack_source = "broken_bonds";
  if (points.size() < FailureThresholds::kMinCrackPoints) {
    const std::vector<std::uint8_t> separated = separated_pairs(pairs_, x, threshold_);
    std::vector<Vec3> midpoints;
    for (std::size_t k = 0; k < pairs_.size(); ++k) {
      if (separated[k]) midpoints.push_back(0.5 * (x[pairs_[k].grain_1] + x[pairs_[k].grain_2]));
    }
    if (midpoints.size() > points.size()) {
      points = std::move(midpoints);
      m.crack_source = "separated_pairs";
    }
  }
  m.crack_plane = fit_plane(points);
  m.localisation = fraction_within_band(
      points, m.crack_plane, FailureThresholds::kBandHalfWidthOverDiameter * 2 * column_.radius);
  m.bulging = bulging(reference_, x, column_);
  std::vector<std::pair<std::uint32_t, std::uint32_t>> intact;
  for (const auto& b : reference_bonds_) {
    if (!broken.count({b.first, b.second})) intact.push_back(b);
  }
  const std::vector<std::uint8_t> detached = detached_grains(x, radius_, intact, 0.02);
  std::size_t spalled = 0;
  for (std::size_t i = 0; i < detached.size(); ++i) {
    spalled += detached[i] && !detached_at_reference_[i];
  }
  m.spalled_fraction =
      detached.empty() ? 0.0 : static_cast<double>(spalled) / static_cast<double>(detached.size());
  classify(m);
  return m;
}

namespace {

json metrics_json(const FailureMetrics& m) {
  const PlaneFit& p = m.crack_plane;
  json plane = {{"points", p.points}, {"source", m.crack_source}, {"valid", p.valid}};
  if (p.valid) {
    plane["dip_deg"] = p.dip_deg;
    plane["normal"] = json::array({p.normal.x(), p.normal.y(), p.normal.z()});
    plane["centroid"] = json::array({p.centroid.x(), p.centroid.y(), p.centroid.z()});
    plane["planarity"] = p.planarity;
  }
  return {{"crack_plane", plane},
          {"localisation", m.localisation},
          {"bulging_index", m.bulging.index},
          {"mid_height_radial_growth", m.bulging.mid_height_growth},
          {"end_radial_growth", m.bulging.end_growth},
          {"spalled_fraction", m.spalled_fraction},
          {"modes", m.modes},
          {"classification", m.classification}};
}

// damage_maps.gp and, with gnuplot, every PNG; false (and a warning) when no image was drawn.
using PlotGroups = std::vector<std::pair<const SurfaceLayout*, std::vector<MapPlot>>>;
bool draw_damage_images(const std::filesystem::path& folder, const PlotGroups& plots,
                        const PlotGroups& network_plots, std::vector<std::string>& warnings) {
  // damage_maps.gp names the final PNGs, so that a user can edit and rerun it in the folder
  // (it holds no paths). The run itself draws into "<name>.part" files and renames them, so
  // that a PNG only ever appears complete.
  std::string script, run_script;
  for (auto [layout, list] : plots) {
    script += map_gnuplot_script(*layout, list);
    for (MapPlot& p : list) p.png += ".part";
    run_script += map_gnuplot_script(*layout, list);
  }
  for (auto [layout, list] : network_plots) {
    script += network_gnuplot_script(*layout, list);
    for (MapPlot& p : list) p.png += ".part";
    run_script += network_gnuplot_script(*layout, list);
  }
  write_file_atomically(folder / "damage_maps.gp", script);
  write_file_atomically(folder / "damage_maps.gp.part", run_script);
  const std::string problem = run_gnuplot(folder, "damage_maps.gp.part");
  std::filesystem::remove(folder / "damage_maps.gp.part");
  if (!problem.empty()) {
    warnings.push_back("damage maps: no PNG images (" + problem + "); the CSV grids and " +
                       (folder / "damage_maps.gp").string() + " are written");
    return false;
  }
  for (const auto* group : {&plots, &network_plots}) {
    for (const auto& [layout, list] : *group) {
      for (const MapPlot& p : list) {
        std::filesystem::rename(folder / (p.png.string() + ".part"), folder / p.png);
      }
    }
  }
  return true;
}

}  // namespace

nlohmann::json DamageTracker::analysis_header() const {
  using T = FailureThresholds;
  json out;
  out["thresholds"] = {{"min_crack_points", T::kMinCrackPoints},
                       {"band_half_width_over_diameter", T::kBandHalfWidthOverDiameter},
                       {"min_localisation", T::kMinLocalisation},
                       {"min_planarity", T::kMinPlanarity},
                       {"min_split_dip_deg", T::kMinSplitDipDeg},
                       {"min_shear_dip_deg", T::kMinShearDipDeg},
                       {"min_bulging_index", T::kMinBulgingIndex},
                       {"min_spalled_fraction", T::kMinSpalledFraction}};
  out["status"] = "analysed";
  out["reference_time"] = reference_time_;
  out["reference_pairs"] = pairs_.size();
  out["reference_bonded_pairs"] = reference_bonds_.size();
  out["mean_initial_distance"] = mean_distance_;
  out["separation_threshold"] = threshold_;
  out["separation_rule"] =
      fmt::format("centre distance grown by more than {} x the mean initial inter-grain distance",
                  config_.separation_fraction);
  out["strain_measure"] =
      "Green-Lagrange strain of the best-fit deformation gradient of the neighbours within " +
      fmt::format("{} (R_i + R_j) (Falk & Langer 1998)", config_.strain_neighbour_factor);
  out["column"] = {{"radius", column_.radius},
                   {"height", column_.height()},
                   {"mean_grain_diameter", column_.mean_grain_diameter}};
  out["load"] = load_name_;
  out["peak_load"] = peak_.load;
  out["peak_time"] = peak_.time;
  out["peak_axial_strain"] = peak_.axial_strain;
  out["snapshots_kept"] = snapshots_.size();

  return out;
}

// The requested fractions of the peak on the branches asked for, each with its nearest kept
// state.
std::vector<DamageTracker::LoadLevel> DamageTracker::load_levels() const {
  // The kept states in time order, the peak among them.
  std::vector<const Snapshot*> states;
  for (const Snapshot& s : snapshots_) states.push_back(&s);
  if (std::none_of(states.begin(), states.end(), [&](auto* s) { return s->row == peak_.row; })) {
    states.push_back(&peak_);
  }
  std::sort(states.begin(), states.end(), [](auto* a, auto* b) { return a->row < b->row; });
  const std::size_t peak_at = static_cast<std::size_t>(
      std::find_if(states.begin(), states.end(), [&](auto* s) { return s->row == peak_.row; }) -
      states.begin());

  std::vector<LoadLevel> levels;
  auto pick = [&](double f, bool after) -> const Snapshot* {
    const double target = f * peak_.load;
    if (!after) {
      // First kept state on the rising branch reaching the target, or the one before it if that
      // is closer.
      for (std::size_t k = 0; k <= peak_at; ++k) {
        if (states[k]->load >= target) {
          if (k > 0 && target - states[k - 1]->load < states[k]->load - target)
            return states[k - 1];
          return states[k];
        }
      }
      return states[peak_at];
    }
    for (std::size_t k = peak_at; k < states.size(); ++k) {
      if (states[k]->load <= target) {
        if (k > peak_at && states[k - 1]->load - target < target - states[k]->load) {
          return states[k - 1];
        }
        return states[k];
      }
    }
    return nullptr;  // the load never fell that far
  };
  for (int pass = 0; pass < 2; ++pass) {
    const bool after = pass == 1;
    if (after && config_.branch == DamageConfig::Branch::kBefore) continue;
    if (!after && config_.branch == DamageConfig::Branch::kAfter) continue;
    for (double f : config_.levels) {
      const Snapshot* s = pick(f, after);
      const std::string tag = fmt::format("{}_{:03d}", after ? "after" : "before",
                                          static_cast<int>(std::lround(100 * f)));
      levels.push_back({f, after, s, tag});  // s null: not reached (reported as such)
    }
  }

  return levels;
}

// The pairs CSV and the summary block of one reached level; its map grids go to `maps`, its
// pair changes to `pairs`.
nlohmann::json DamageTracker::level_result(const Simulation& sim, const LoadLevel& level,
                                           const std::filesystem::path& folder,
                                           std::vector<SurfaceMapSeries>& maps,
                                           PairChanges& pairs) const {
  const std::vector<Vec3>& x = level.state->position;
  const std::vector<GrainStrain> strains = grain_strains(reference_, x, neighbours_);
  const std::vector<double> change = relative_distance_change(pairs_, x);
  const std::vector<std::uint8_t> separated = separated_pairs(pairs_, x, threshold_);
  const std::vector<double> grain_change = grain_max_distance_change(x.size(), pairs_, change);
  pairs.change = change;
  pairs.separated = separated;
  for (SurfaceMapSeries& m : maps) {
    m.grids.push_back(map_values(*m.layout, m.quantity == "horizontal_strain"
                                                ? horizontal_strain(*m.layout, strains)
                                                : grain_change));
  }
  std::string csv =
      "id_1,id_2,initially_bonded,initial_distance [m],distance [m],relative_change [-],"
      "separated,x [m],y [m],z [m]\n";
  std::size_t separated_count = 0;
  for (std::size_t k = 0; k < pairs_.size(); ++k) {
    const ReferencePair& p = pairs_[k];
    const Vec3 mid = 0.5 * (x[p.grain_1] + x[p.grain_2]);
    separated_count += separated[k];
    csv += fmt::format("{},{},{},{},{},{},{},{},{},{}\n", p.grain_1, p.grain_2, p.bonded ? 1 : 0,
                       p.initial_distance, (x[p.grain_2] - x[p.grain_1]).norm(), change[k],
                       separated[k], mid.x(), mid.y(), mid.z());
  }
  const std::string pairs_file = "damage_pairs_" + level.tag + ".csv";
  write_file_atomically(folder / pairs_file, csv);
  // Median, not mean: a grain that falls off the column has a huge strain of its own.
  std::vector<double> equivalent;
  for (const GrainStrain& g : strains) {
    if (g.valid) equivalent.push_back(equivalent_strain(g.green_lagrange));
  }
  json j = {{"fraction_of_peak", level.fraction},
            {"branch", level.after ? "after" : "before"},
            {"reached", true},
            {"tag", level.tag},
            {"time", level.state->time},
            {"load", level.state->load},
            {"load_over_peak", peak_.load != 0 ? level.state->load / peak_.load : 0.0},
            {"axial_strain", level.state->axial_strain},
            {"separated_pairs", separated_count},
            {"separated_pair_fraction",
             pairs_.empty() ? 0.0 : static_cast<double>(separated_count) / pairs_.size()},
            {"broken_bonds_since_reference", level.state->cracks - reference_cracks_},
            {"median_equivalent_strain", quantile(equivalent, 0.5)},
            {"pairs_csv", pairs_file}};
  j["metrics"] = metrics_json(metrics(sim, x, level.state->cracks));
  return j;
}

nlohmann::json DamageTracker::write_map_grids(const std::vector<SurfaceMapSeries>& maps,
                                              const std::vector<LoadLevel>& levels,
                                              const std::filesystem::path& folder,
                                              PlotGroups& plots) const {
  // CSV grids, then one gnuplot script for every image (colour range: 2-98 % of the sequence's
  // cell values, so that one outlier cell does not wash the maps out).
  json images = json::array();
  for (const SurfaceMapSeries& m : maps) {
    std::vector<double> pooled;
    for (const SurfaceGrid& g : m.grids)
      pooled.insert(pooled.end(), g.value.begin(), g.value.end());
    const double low = quantile(pooled, 0.02), high = quantile(pooled, 0.98);
    std::vector<MapPlot> view_plots;
    for (std::size_t k = 0; k < levels.size(); ++k) {
      const std::string stem =
          fmt::format("damage_map_{}_{}_{}", view_name(m.layout->view), m.quantity, levels[k].tag);
      write_file_atomically(folder / (stem + ".csv"),
                            surface_grid_csv(*m.layout, m.grids[k], m.quantity + " [-]"));
      MapPlot p;
      p.csv = stem + ".csv";
      p.png = stem + ".png";
      p.title =
          fmt::format("{} {}: {:.0f} % of peak ({} peak), axial strain {:.3g} %",
                      view_name(m.layout->view), m.quantity, 100 * levels[k].fraction,
                      levels[k].after ? "after" : "before", 100 * levels[k].state->axial_strain);
      p.colour_label = m.label;
      p.low = low;
      p.high = high;
      view_plots.push_back(p);
      const ImageSize size = map_image_size(*m.layout);
      images.push_back({{"csv", stem + ".csv"},
                        {"png", stem + ".png"},
                        {"width", size.width},
                        {"height", size.height},
                        {"colour_range", json::array({low, high})}});
    }
    plots.emplace_back(m.layout, std::move(view_plots));
  }
  return images;
}

nlohmann::json DamageTracker::write_networks(const std::vector<PairChanges>& changes,
                                             const std::vector<LoadLevel>& levels,
                                             const std::filesystem::path& folder,
                                             PlotGroups& plots) const {
  // The inter-grain network of the surface pairs on each view, per level (as the study's figures
  // draw it), on one colour range per view: 2-98 % of the sequence's values.
  json networks = json::array();
  for (const SurfaceLayout* layout : {&unrolled_, &face_}) {
    const std::vector<SurfaceSegment> segments =
        surface_pair_segments(*layout, column_, reference_, pairs_);
    std::vector<double> pooled;
    for (const PairChanges& level : changes) {
      for (const SurfaceSegment& s : segments) pooled.push_back(level.change[s.pair]);
    }
    const double low = quantile(pooled, 0.02), high = quantile(pooled, 0.98);
    std::vector<MapPlot> view_plots;
    for (std::size_t k = 0; k < levels.size(); ++k) {
      const std::string stem =
          fmt::format("damage_network_{}_{}", view_name(layout->view), levels[k].tag);
      write_file_atomically(folder / (stem + ".csv"),
                            surface_network_csv(*layout, segments, changes[k].change,
                                                changes[k].separated));
      MapPlot p;
      p.csv = stem + ".csv";
      p.png = stem + ".png";
      p.title = fmt::format("{} surface pairs: {:.0f} % of peak ({} peak), axial strain {:.3g} %",
                            view_name(layout->view), 100 * levels[k].fraction,
                            levels[k].after ? "after" : "before",
                            100 * levels[k].state->axial_strain);
      p.colour_label = "inter-grain distance change (d - d0)/d0 [-] (thick: separated)";
      p.low = low;
      p.high = high;
      view_plots.push_back(p);
      const ImageSize size = map_image_size(*layout);
      networks.push_back({{"csv", stem + ".csv"},
                          {"png", stem + ".png"},
                          {"width", size.width},
                          {"height", size.height},
                          {"segments", segments.size()},
                          {"colour_range", json::array({low, high})}});
    }
    plots.emplace_back(layout, std::move(view_plots));
  }
  return networks;
}

nlohmann::json DamageTracker::finish(const Simulation& sim, const std::filesystem::path& folder,
                                     std::vector<std::string>& warnings) const {
  if (reference_.empty() || reference_.size() != sim.particles().size()) {
    return {{"thresholds", analysis_header()["thresholds"]},
            {"status", "loading never started: no damage analysis"}};
  }
  json out = analysis_header();
  std::vector<LoadLevel> levels = load_levels();
  // Maps of every level first, so that each quantity gets one colour range over the sequence.
  std::vector<SurfaceMapSeries> maps = {
      {&unrolled_, "horizontal_strain", "horizontal strain E_tt (Green-Lagrange) [-]", {}},
      {&unrolled_, "distance_change", "largest inter-grain distance change (d - d0)/d0 [-]", {}},
      {&face_, "horizontal_strain", "horizontal strain E_xx (Green-Lagrange) [-]", {}},
      {&face_, "distance_change", "largest inter-grain distance change (d - d0)/d0 [-]", {}}};
  std::vector<PairChanges> changes;  // per reached level
  json level_json = json::array();
  for (const LoadLevel& level : levels) {
    if (!level.state) {
      level_json.push_back({{"fraction_of_peak", level.fraction},
                            {"branch", level.after ? "after" : "before"},
                            {"reached", false}});
      continue;
    }
    changes.emplace_back();
    level_json.push_back(level_result(sim, level, folder, maps, changes.back()));
  }
  out["levels"] = level_json;
  levels.erase(
      std::remove_if(levels.begin(), levels.end(), [](const LoadLevel& l) { return !l.state; }),
      levels.end());
  PlotGroups plots, network_plots;
  out["maps"] = write_map_grids(maps, levels, folder, plots);
  out["networks"] = write_networks(changes, levels, folder, network_plots);
  out["images_written"] = config_.images && !levels.empty() &&
                          draw_damage_images(folder, plots, network_plots, warnings);
  // The failure mode: from the final state (after the peak, when the test ran past it).
  const std::vector<Vec3> final_positions = positions_by_id(sim);
  const FailureMetrics final_metrics = metrics(sim, final_positions, sim.cracks().size());
  // The bulging profile behind the bulging index, for its plot (docs/plots.md).
  write_file_atomically(folder / "damage_radius_profile.csv",
                        radius_profile_csv(reference_, final_positions, radius_, column_));
  out["radius_profile_csv"] = "damage_radius_profile.csv";
  out["final"] = metrics_json(final_metrics);
  out["classification"] = final_metrics.classification;
  return out;
}

}  // namespace micpdem
