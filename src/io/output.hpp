#pragma once
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "core/point_array.hpp"
#include "sim/simulation.hpp"

namespace micpdem {

class StateArchive;

// history.csv: one row per record, the unit of every column in its header. Walls give their force
// and torque (about their origin); `tracked` particles (ids) the force and torque on them.
// Rows are streamed: flush() appends the rows recorded since the last flush to `file` (the first
// flush creates it, header included) and flushes it, so that the memory holds at most the rows
// of one snapshot interval (or 1 MiB of them, when the rows flush themselves).
class HistoryWriter {
 public:
  HistoryWriter(const Simulation& sim, std::filesystem::path file,
                std::vector<ParticleId> tracked = {});
  void record(const Simulation& sim);
  void flush();
  std::size_t rows() const { return rows_; }
  // Bytes in the file after the last flush (header included).
  std::uint64_t bytes_written() const { return bytes_written_; }
  // After a restore from a checkpoint: cuts the file back to the bytes written up to the
  // checkpoint, so that the rows continue as if the run had not stopped. Throws CheckpointError
  // when the file is shorter than that (not the file of this run).
  void truncate_to_written() const;
  void checkpoint(StateArchive& archive);  // flush() first: the pending rows must be empty

 private:
  std::filesystem::path file_;
  std::string pending_;  // text not yet in the file
  bool created_ = false;
  std::size_t rows_ = 0;
  std::uint64_t bytes_written_ = 0;
  std::vector<ParticleId> tracked_;
};

// ParaView output: particles_NNNNNN.vtu and contacts_NNNNNN.vtu snapshots plus .pvd collections.
class VtkWriter {
 public:
  VtkWriter(std::filesystem::path folder, bool particles, bool contacts);
  void snapshot(const Simulation& sim);
  std::size_t count() const { return times_.size(); }
  // The snapshots written so far (their collections); the sources are set up by the caller.
  void checkpoint(StateArchive& archive);
  // Arrays added to every particles snapshot from now on.
  void add_point_arrays(std::function<std::vector<PointArray>(const Simulation&)> source) {
    point_sources_.push_back(std::move(source));
  }
  // A further collection <prefix>.pvd of <prefix>_NNNNNN.vtu, written with the particles at each
  // snapshot where `make` returns a non-empty file.
  void add_collection(std::string prefix, std::function<std::string(const Simulation&)> make) {
    extra_.push_back({std::move(prefix), std::move(make), {}});
  }

 private:
  struct Extra {
    std::string prefix;
    std::function<std::string(const Simulation&)> make;
    std::vector<std::pair<double, std::string>> times;
  };
  std::vector<std::function<std::vector<PointArray>(const Simulation&)>> point_sources_;
  std::vector<Extra> extra_;
  void write_collection(const std::string& prefix,
                        const std::vector<std::pair<double, std::string>>& times) const;
  std::filesystem::path folder_;
  bool particles_, contacts_;
  std::vector<std::pair<double, std::string>> times_;       // time, file suffix
  std::vector<std::pair<double, std::string>> bond_times_;  // snapshots that had bonds
};

std::string particles_vtu(const Simulation& sim, const std::vector<PointArray>& extra = {});
// The final sphere positions as a particle file ("x y z r" per line, id order) that a scenario
// can read back with [[particles]] type = "file"; metadata in '#' comment lines.
std::string particles_text(const Simulation& sim, const std::string& comment);
std::string contacts_vtu(const Simulation& sim);
// Intact bonds as line cells (level, normal and shear force).
std::string bonds_vtu(const Simulation& sim);
// Every bond failure so far: CSV with units, and a ParaView point set.
std::string cracks_csv(const Simulation& sim);
std::string cracks_vtu(const Simulation& sim);

}  // namespace micpdem
