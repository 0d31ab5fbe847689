#pragma once
#include <toml++/toml.h>

#include <filesystem>
#include <numbers>
#include <set>
#include <string>
#include <vector>

#include "io/scenario.hpp"
#include "io/toml_reader.hpp"

// The scenario reader, one function per table (src/io/scenario/<table>.cpp): each reads its table
// into its config struct and rejects what is not valid with TableReader's one-line messages.
// load_scenario (src/io/scenario.cpp) calls them in a fixed order, so that of two errors the same
// one is always reported, and then checks what spans tables (wall names).
namespace micpdem::scenario_sections {

inline constexpr double kDegree = std::numbers::pi / 180.0;

// A wall that a lab test names, checked once all walls are known: table, key, name.
struct WallReference {
  std::string table, key, name;
};

void read_simulation(const toml::table& t, const std::filesystem::path& path, Scenario& s);
StopConfig read_stop(const toml::table& t, const std::string& file, bool lab_test_stops);
OutputConfig read_output(const toml::table& t, const std::string& file);

std::vector<Material> read_materials(const toml::table& root, const std::string& file);
std::set<std::string> material_names(const std::vector<Material>& materials);
// Fails on `key` unless `name` is one of `materials`, listing them.
void check_material(TableReader& r, const std::string& key, const std::string& name,
                    const std::set<std::string>& materials);

// A prescribed motion: `motion_time = [t0, t1, ...]` and one vector path per `value_keys`.
std::vector<VectorPath> read_motion(TableReader& r, const std::vector<std::string>& value_keys,
                                    const std::string& unit_of_values);
std::vector<ParticleSourceConfig> read_particle_sources(const toml::table& root,
                                                        const std::string& file,
                                                        const std::filesystem::path& folder,
                                                        const std::set<std::string>& materials,
                                                        bool has_sample);
std::vector<WallConfig> read_walls(const toml::table& root, const std::string& file,
                                   const std::set<std::string>& materials);

BondConfig read_bonds(const toml::table& t, const std::string& file,
                      const std::filesystem::path& folder);
CementationConfig read_cementation(const toml::table& t, const std::string& file,
                                   const std::filesystem::path& folder);
SampleConfig read_sample(const toml::table& t, const std::string& file,
                         const std::filesystem::path& folder, std::uint64_t seed,
                         const std::set<std::string>& materials);

CompressionConfig read_compression(const toml::table& t, const std::string& file,
                                   std::vector<WallReference>& references);
TriaxialConfig read_triaxial(const toml::table& t, const std::string& file,
                             std::vector<WallReference>& references);
DamageConfig read_damage(const toml::table& t, const std::string& file);
HeapConfig read_heap(const toml::table& t, const std::string& file, bool slump,
                     const std::set<std::string>& materials,
                     std::vector<WallReference>& references);

void check_wall_names(const Scenario& s, const std::vector<WallReference>& wall_references,
                      const std::string& file);

}  // namespace micpdem::scenario_sections
