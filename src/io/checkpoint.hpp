#pragma once
#include <cstdint>
#include <filesystem>
#include <string>

#include "sim/simulation.hpp"

namespace micpdem {

// checkpoint.bin in a result folder: everything a run needs to continue bit for bit
// (`micpdem run SCENARIO --out DIR --resume`, docs/reliability.md). One file, written atomically:
//   "MICPDCKP", format (u32), then the header fields below, then the payload: the state of the
//   Simulation, the lab tests, the damage tracker, the writers and the run loop, each listed by
//   its class's checkpoint(StateArchive&) (definitions in io/checkpoint.cpp).
inline constexpr const char* kCheckpointName = "checkpoint.bin";
inline constexpr std::uint32_t kCheckpointFormat = 4;

struct CheckpointHeader {
  std::string version;        // micpdem version and git revision that wrote it
  std::string git_revision;
  std::uint64_t scenario_hash = 0;  // FNV-1a 64 of the scenario file's bytes
  // The built state before the first step (initial_state_hash): a resume builds the scenario
  // again ([sample] packings included) and must arrive at the same grains.
  std::uint64_t initial_hash = 0;
  // The [sample] packing as generated (PackedSample::checkpoint bytes; empty without [sample]):
  // the resume builds from it instead of packing again.
  std::string packed_sample;
  std::uint64_t step = 0;
  double time = 0;
};

// FNV-1a 64 of a file's bytes; throws InputError when it cannot be read.
std::uint64_t file_content_hash(const std::filesystem::path& file);
// Positions, radii, masses, velocities and flags of the particles in id order and the walls'
// geometry: what build_simulation made.
std::uint64_t initial_state_hash(const Simulation& sim);

// Writes header + payload to folder/checkpoint.bin atomically.
void write_checkpoint(const std::filesystem::path& folder, const CheckpointHeader& header,
                      const std::string& payload);

// Reads folder/checkpoint.bin and checks it against `expected` (version, revision, scenario):
// returns the payload. Throws InputError (one line naming the file and what is wrong) for a
// missing, damaged, foreign or mismatching checkpoint; `header` receives what the file says.
std::string read_checkpoint(const std::filesystem::path& folder, const CheckpointHeader& expected,
                            CheckpointHeader& header);

}  // namespace micpdem
