#include "io/checkpoint.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

#include "bonds/bond_weight_check.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/state_archive.hpp"
#include "core/state_hash.hpp"
#include "damage/damage_tracker.hpp"
#include "io/output.hpp"
#include "io/result_folder.hpp"
#include "lab/compression.hpp"
#include "lab/heap.hpp"
#include "lab/membrane.hpp"
#include "lab/triaxial.hpp"
#include "sim/health.hpp"

// Every piece of state that changes while a run steps is listed here, class by class, once for
// both directions (StateArchive). What is not listed is rebuilt from the scenario on resume:
// materials, prescribed motions, grain levels of the bond factory, the lab tests' and the damage
// tracker's configs. Scratch arrays of the force loop are sized, not stored.

namespace micpdem {

MICPDEM_CHECKPOINT_BYTES(SimulationSettings);
MICPDEM_CHECKPOINT_BYTES(ContactHistory);
MICPDEM_CHECKPOINT_BYTES(MomentHistory);
MICPDEM_CHECKPOINT_BYTES(NormalShearParameters);
MICPDEM_CHECKPOINT_BYTES(MomentParameters);
MICPDEM_CHECKPOINT_BYTES(ContactParameters);
MICPDEM_CHECKPOINT_BYTES(BondParameters);
MICPDEM_CHECKPOINT_BYTES(BondState);
MICPDEM_CHECKPOINT_BYTES(CrackRecord);
MICPDEM_CHECKPOINT_BYTES(Simulation::ExternalForce);
MICPDEM_CHECKPOINT_BYTES(CompressionRecord);
MICPDEM_CHECKPOINT_BYTES(TriaxialRecord);
MICPDEM_CHECKPOINT_BYTES(HeapFit);
MICPDEM_CHECKPOINT_BYTES(HeapMeasurement);
MICPDEM_CHECKPOINT_BYTES(SurfacePoint);
MICPDEM_CHECKPOINT_BYTES(ReferencePair);
MICPDEM_CHECKPOINT_BYTES(ColumnGeometry);
MICPDEM_CHECKPOINT_BYTES(BondWeightCheck);

void checkpoint_fields(StateArchive& a, ContactSlots& s) {
  a(s.history, s.parameters, s.moment_history, s.moment_parameters, s.active);
}
void checkpoint_fields(StateArchive& a, BondSlots& s) {
  a(s.id_1, s.id_2, s.parameters, s.state, s.intact, s.sliding);
}
void checkpoint_fields(StateArchive& a, WallBondSlots& s) {
  a(s.id, s.wall, s.parameters, s.state, s.intact, s.sliding);
}
void checkpoint_fields(StateArchive& a, ClumpStore& c) {
  a(c.position, c.orientation, c.velocity, c.angular_momentum, c.angular_velocity, c.mass,
    c.volume, c.principal_inertia, c.member_start, c.member_id, c.member_offset);
}
// All of a wall: the lab tests move, place, activate, remove and re-material walls.
void checkpoint_fields(StateArchive& a, Wall& w) {
  a(w.name, w.shape, w.material, w.origin, w.normal, w.axis_u, w.axis_v, w.half_extent_u,
    w.half_extent_v, w.radius, w.height, w.velocity, w.motion_start_time, w.velocity_path,
    w.activation_time, w.removal_time, w.active, w.force, w.torque, w.radial_force,
    w.displacement);
}
void checkpoint_fields(StateArchive& a, Neighbourhood& n) { a(n.start, n.list); }
void checkpoint_fields(StateArchive& a, SurfaceLayout& s) {
  a(s.view, s.columns, s.rows, s.u_min, s.u_max, s.z_min, s.z_max, s.cell_of_grain, s.horizontal);
}

void VectorPath::checkpoint(StateArchive& a) { a(times_, values_); }

void ParticleStore::checkpoint(StateArchive& a) {
  a(id, position, velocity, angular_velocity, force, torque, radius, mass, inertia, inverse_mass,
    inverse_inertia, material, fixed, clump, index_of_id_);
  if (a.loading()) {
    const std::size_t n = id.size();
    for (const std::size_t size :
         {position.size(), velocity.size(), angular_velocity.size(), force.size(), torque.size(),
          radius.size(), mass.size(), inertia.size(), inverse_mass.size(), inverse_inertia.size(),
          material.size(), fixed.size(), clump.size(), index_of_id_.size()}) {
      if (size != n) throw CheckpointError("the checkpoint is inconsistent (particle arrays)");
    }
  }
}

void NeighborList::checkpoint(StateArchive& a) {
  a(pair_start, pair_partner, pair_partner_id, incoming_start, incoming_pair, wall_start,
    wall_index, row_of_id, skin_, reference_position_, wall_reference_origin_,
    wall_reference_active_, build_count_);
}

void Simulation::checkpoint(StateArchive& a) {
  const std::size_t particles_before = particles_.size();
  const std::size_t walls_before = walls_.size();
  a(particles_, walls_, settings_, neighbors_, pair_contacts_, wall_contacts_);
  a(time_, step_count_, time_origin_, step_origin_, builds_since_sort_);
  a(bond_network_);
  a(external_forces_, clumps_, radius_growth_since_build_, moments_, boundary_work_,
    fixed_ids_);
  if (!a.loading()) return;
  // The rebuilt scene must be the one the checkpoint was taken from.
  if (particles_.size() != particles_before || walls_.size() != walls_before) {
    throw CheckpointError(fmt::format(
        "the checkpoint holds {} particles and {} walls, the scenario builds {} and {}",
        particles_.size(), walls_.size(), particles_before, walls_before));
  }
  // Scratch of the force loop: sized here, filled by every step.
  pair_results_.clear();
  wall_results_.clear();
  range_start_.clear();
  range_build_ = 0;
}

void BondNetwork::checkpoint(StateArchive& a) {
  a(bonds_, bond_index_1_, bond_index_2_, bond_entry_, pair_bonded_, bond_start_, bond_list_);
  a(sliding_parameters_, wall_sliding_parameters_);
  a(wall_bonds_, wall_bond_index_, wall_bond_entry_, wall_entry_bonded_, cracks_);
  // Scratch of the force loop: sized here, filled by every step.
  if (a.loading()) results_.assign(bonds_.size(), BondResult{});
}

void CompressionTest::checkpoint(StateArchive& a) {
  a(top_, bottom_, started_, done_, released_, h0_, area_, d50_, density_, start_step_, stop_,
    end_reason_, records_, warned_);
}

void PressureMembrane::checkpoint(StateArchive& a) {
  // Bins as columns, so that the private Bin needs no archive of its own.
  std::vector<int> slice;
  std::vector<double> tau;
  std::vector<std::vector<ParticleId>> grains;
  for (const Bin& b : bins_) {
    slice.push_back(b.slice);
    tau.push_back(b.tau);
    grains.push_back(b.grains);
  }
  a(slices_, sectors_, slice, tau, grains, filled_, axis_, slice_radius_, volume_,
    total_radial_force_, love_weber_term_);
  if (!a.loading()) return;
  if (tau.size() != slice.size() || grains.size() != slice.size()) {
    throw CheckpointError("the checkpoint is inconsistent (membrane bins)");
  }
  bins_.resize(slice.size());
  for (std::size_t k = 0; k < bins_.size(); ++k) {
    bins_[k].slice = slice[k];
    bins_[k].tau = tau[k];
    bins_[k].grains = std::move(grains[k]);
  }
}

void TriaxialTest::checkpoint(StateArchive& a) {
  bool has_membrane = membrane_ != nullptr;
  a(top_, bottom_, stage_, has_membrane);
  if (a.loading()) {
    membrane_ = has_membrane ? std::make_unique<PressureMembrane>(1, 3) : nullptr;
  }
  if (has_membrane) a(*membrane_);
  a(d50_, density_, solid_volume_, consolidation_start_, shear_start_time_, stage_start_step_,
    calm_checks_, consolidated_, h0_, v0_, r0_, stop_, radius_at_shear_start_, end_reason_,
    records_, consolidation_, warned_);
}

void HeapTest::checkpoint(StateArchive& a) {
  a(phase_, mould_, floor_, also_removed_, axis_point_, bin_width_, next_measure_, settle_start_,
    lift_time_, start_step_, converged_, end_reason_, measurements_, profile_);
}

void DamageTracker::Snapshot::checkpoint(StateArchive& a) {
  a(row, time, load, axial_strain, cracks, position);
}

void DamageTracker::checkpoint(StateArchive& a) {
  a(load_name_, reference_, radius_, reference_bonds_, pairs_, mean_distance_, threshold_,
    neighbours_, column_, unrolled_, face_, detached_at_reference_, reference_time_,
    reference_cracks_, last_row_, snapshots_, peak_);
}

void HistoryWriter::checkpoint(StateArchive& a) {
  if (!a.loading() && !pending_.empty()) {
    throw std::logic_error("HistoryWriter::checkpoint: flush() first");
  }
  a(created_, rows_, bytes_written_);
  if (a.loading()) pending_.clear();
}

void HistoryWriter::truncate_to_written() const {
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(file_, ec);
  if (!created_) {
    if (!ec) std::filesystem::remove(file_, ec);
    return;
  }
  if (ec || size < bytes_written_) {
    throw CheckpointError(fmt::format("{} is shorter than at the checkpoint ({} bytes, {} written)",
                                      file_.filename().string(), ec ? 0 : size, bytes_written_));
  }
  std::filesystem::resize_file(file_, bytes_written_, ec);
  if (ec) {
    throw CheckpointError(
        fmt::format("cannot cut {} back: {}", file_.filename().string(), ec.message()));
  }
}

void VtkWriter::checkpoint(StateArchive& a) {
  std::uint64_t extras = extra_.size();
  a(times_, bond_times_, extras);
  if (a.loading() && extras != extra_.size()) {
    throw CheckpointError("the checkpoint is inconsistent (ParaView collections)");
  }
  for (Extra& e : extra_) a(e.times);
}

void RunFileList::checkpoint(StateArchive& a) { a(before_); }

void EnergyMonitor::checkpoint(StateArchive& a) {
  a(baseline_, step_, kinetic_, elastic_, potential_, work_, time_step_, bonds_);
}

// ---- the file -------------------------------------------------------------------------------

namespace {

constexpr char kMagic[8] = {'M', 'I', 'C', 'P', 'D', 'C', 'K', 'P'};

std::uint64_t bytes_hash(std::string_view bytes) {
  StateHash h;
  h.add_bytes(bytes.data(), bytes.size());
  return h.value();
}

void header_fields(StateArchive& a, CheckpointHeader& h, std::uint64_t& payload_size,
                   std::uint64_t& payload_hash) {
  a(h.version, h.git_revision, h.scenario_hash, h.initial_hash, h.packed_sample, h.step, h.time,
    payload_size, payload_hash);
}

}  // namespace

std::uint64_t file_content_hash(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  if (!in) throw InputError(fmt::format("{}: cannot read the file", file.string()));
  return bytes_hash(text.str());
}

std::uint64_t initial_state_hash(const Simulation& sim) {
  StateHash h;
  const ParticleStore& p = sim.particles();
  const std::uint64_t n = p.size();
  h.add_bytes(&n, sizeof n);
  auto vec = [&](const Vec3& v) {
    h.add_double(v.x());
    h.add_double(v.y());
    h.add_double(v.z());
  };
  for (std::size_t pid = 0; pid < n; ++pid) {
    const std::uint32_t i = p.index_of(static_cast<ParticleId>(pid));
    vec(p.position[i]);
    vec(p.velocity[i]);
    vec(p.angular_velocity[i]);
    h.add_double(p.radius[i]);
    h.add_double(p.mass[i]);
    h.add_bytes(&p.material[i], sizeof p.material[i]);
    h.add_bytes(&p.fixed[i], sizeof p.fixed[i]);
    h.add_bytes(&p.clump[i], sizeof p.clump[i]);
  }
  for (const Wall& w : sim.walls()) {
    vec(w.origin);
    vec(w.normal);
    h.add_double(w.radius);
    h.add_double(w.height);
  }
  return h.value();
}

void write_checkpoint(const std::filesystem::path& folder, const CheckpointHeader& header,
                      const std::string& payload) {
  StateArchive a = StateArchive::writer();
  std::uint32_t format = kCheckpointFormat;
  CheckpointHeader h = header;
  std::uint64_t size = payload.size(), hash = bytes_hash(payload);
  a(format);
  header_fields(a, h, size, hash);
  std::string file(kMagic, sizeof kMagic);
  file += a.bytes();
  file += payload;
  write_file_atomically(folder / kCheckpointName, file);
}

std::string read_checkpoint(const std::filesystem::path& folder, const CheckpointHeader& expected,
                            CheckpointHeader& header) {
  const std::filesystem::path path = folder / kCheckpointName;
  const std::string name = path.string();
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw InputError(fmt::format(
        "--resume: {}: no checkpoint to resume from (set [output] checkpoint_interval or "
        "checkpoint_wall_minutes; a run stopped by SIGINT or SIGTERM also writes one)",
        name));
  }
  std::ostringstream text;
  text << in.rdbuf();
  const std::string file = text.str();
  if (file.size() < sizeof kMagic + 4 || file.compare(0, sizeof kMagic, kMagic, sizeof kMagic)) {
    throw InputError(fmt::format("--resume: {}: not a micpdem checkpoint", name));
  }
  std::uint64_t size = 0, hash = 0;
  std::size_t payload_start = 0;
  try {
    StateArchive a = StateArchive::reader(std::string_view(file).substr(sizeof kMagic));
    std::uint32_t format = 0;
    a(format);
    if (format != kCheckpointFormat) {
      throw InputError(fmt::format(
          "--resume: {}: checkpoint format {}, this micpdem reads format {} only", name, format,
          kCheckpointFormat));
    }
    header_fields(a, header, size, hash);
    StateArchive b = StateArchive::writer();  // the header's length: write it again
    CheckpointHeader copy = header;
    header_fields(b, copy, size, hash);
    payload_start = sizeof kMagic + sizeof format + b.bytes().size();
  } catch (const CheckpointError&) {
    throw InputError(fmt::format("--resume: {}: the checkpoint is damaged (its header is cut)",
                                 name));
  }
  if (header.version != expected.version || header.git_revision != expected.git_revision) {
    throw InputError(fmt::format(
        "--resume: {}: written by micpdem {} ({}), this is micpdem {} ({}): resume with the "
        "program that wrote it",
        name, header.version, header.git_revision, expected.version, expected.git_revision));
  }
  if (header.scenario_hash != expected.scenario_hash) {
    throw InputError(fmt::format(
        "--resume: {}: written for another scenario (the scenario file's contents differ from "
        "those of the run that wrote it)",
        name));
  }
  if (file.size() - payload_start != size || bytes_hash(std::string_view(file).substr(payload_start)) != hash) {
    throw InputError(fmt::format(
        "--resume: {}: the checkpoint is damaged ({} bytes of state, {} expected, or a checksum "
        "mismatch)",
        name, file.size() - payload_start, size));
  }
  return file.substr(payload_start);
}

}  // namespace micpdem
