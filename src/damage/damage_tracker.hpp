#pragma once
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/point_array.hpp"
#include "damage/damage_config.hpp"
#include "damage/failure_modes.hpp"
#include "damage/gnuplot.hpp"
#include "damage/grain_strain.hpp"
#include "damage/pair_distance.hpp"
#include "damage/surface_map.hpp"
#include "sim/simulation.hpp"

namespace micpdem {

class StateArchive;

// Drives the damage analysis from the run loop. The reference state is taken at the first row of
// the lab test (the start of loading; for a triaxial test the start of shearing): positions, the
// intact bonds, the strain neighbourhoods, the surface layouts. Afterwards the positions are kept
// (compactly) every snapshot_every_rows rows and at the highest load so far; the peak is known
// only at the end, so finish() picks the kept states nearest to the requested fractions of it and
// writes the maps, the per-pair CSVs, the images and the metrics.
class DamageTracker {
 public:
  explicit DamageTracker(DamageConfig config) : config_(std::move(config)) {}
  // After every step: `rows` rows recorded so far by the lab test, the last one's load (Pa: UCS
  // axial stress, triaxial deviator) and axial strain.
  void observe(const Simulation& sim, std::size_t rows, double load, double axial_strain);
  bool has_reference() const { return !reference_.empty(); }
  // What the load is, for the summary (e.g. "UCS axial stress [Pa]").
  void set_load_name(std::string name) { load_name_ = std::move(name); }
  // ParaView point data for the current state (id order): strain, residual, distance change.
  std::vector<PointArray> point_arrays(const Simulation& sim) const;
  // The reference pairs as lines: relative distance change, separated, bonded ("" before the
  // reference).
  std::string pairs_vtu(const Simulation& sim) const;
  // Writes the level outputs into `folder` and returns summary.json's "damage". Problems that
  // should not fail the run (gnuplot missing) are appended to `warnings`.
  nlohmann::json finish(const Simulation& sim, const std::filesystem::path& folder,
                        std::vector<std::string>& warnings) const;
  // The reference and the kept states (io/checkpoint.cpp); the config comes from the scenario.
  void checkpoint(StateArchive& archive);

 private:
  struct Snapshot {
    std::size_t row = 0;
    double time = 0, load = 0, axial_strain = 0;
    std::size_t cracks = 0;  // sim.cracks() so far (they are appended in time order)
    std::vector<Vec3> position;
    void checkpoint(StateArchive& archive);
  };
  Snapshot take(const Simulation& sim, std::size_t row, double load, double strain) const;
  FailureMetrics metrics(const Simulation& sim, const std::vector<Vec3>& position,
                         std::size_t cracks) const;
  // A requested fraction of the peak on one branch, with the kept state nearest to it (null: the
  // load never got there).
  struct LoadLevel {
    double fraction = 0;
    bool after = false;
    const Snapshot* state = nullptr;
    std::string tag;
  };
  // One surface quantity on one view, its grid at every reached level.
  struct SurfaceMapSeries {
    const SurfaceLayout* layout = nullptr;
    std::string quantity, label;
    std::vector<SurfaceGrid> grids;
  };
  // At one reached level: every reference pair's relative distance change and separation.
  struct PairChanges {
    std::vector<double> change;
    std::vector<std::uint8_t> separated;
  };
  using PlotGroups = std::vector<std::pair<const SurfaceLayout*, std::vector<MapPlot>>>;
  nlohmann::json analysis_header() const;
  std::vector<LoadLevel> load_levels() const;
  nlohmann::json level_result(const Simulation& sim, const LoadLevel& level,
                              const std::filesystem::path& folder,
                              std::vector<SurfaceMapSeries>& maps, PairChanges& pairs) const;
  nlohmann::json write_map_grids(const std::vector<SurfaceMapSeries>& maps,
                                 const std::vector<LoadLevel>& levels,
                                 const std::filesystem::path& folder, PlotGroups& plots) const;
  nlohmann::json write_networks(const std::vector<PairChanges>& changes,
                                const std::vector<LoadLevel>& levels,
                                const std::filesystem::path& folder, PlotGroups& plots) const;
  DamageConfig config_;
  std::string load_name_ = "load";
  std::vector<Vec3> reference_;
  std::vector<double> radius_;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> reference_bonds_;
  std::vector<ReferencePair> pairs_;
  double mean_distance_ = 0, threshold_ = 0;
  Neighbourhood neighbours_;
  ColumnGeometry column_;
  SurfaceLayout unrolled_, face_;
  std::vector<std::uint8_t> detached_at_reference_;
  double reference_time_ = 0;
  std::size_t reference_cracks_ = 0;
  std::size_t last_row_ = 0;
  std::vector<Snapshot> snapshots_;
  Snapshot peak_;
};

}  // namespace micpdem
