#include "io/output.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "core/atomic_file.hpp"

namespace micpdem {

namespace {
// Shortest text that reads back to the same double.
std::string num(double v) {
  return fmt::format("{}", v);
}

// 1: the bending moment is at its plastic cap, 2: the twisting moment, 3: both (relative 1e-9).
int moment_plastic_state(const Vec3& bending, const Vec3& twist, double bending_limit_length,
                         double twist_limit_length, double abs_normal_force) {
  auto at_cap = [&](const Vec3& m, double length) {
    const double magnitude = m.norm();
    return std::isfinite(length) && magnitude > 0.0 &&
           magnitude >= (1.0 - 1e-9) * length * abs_normal_force;
  };
  return (at_cap(bending, bending_limit_length) ? 1 : 0) | (at_cap(twist, twist_limit_length) ? 2 : 0);
}
}  // namespace

HistoryWriter::HistoryWriter(const Simulation& sim, std::filesystem::path file,
                             std::vector<ParticleId> tracked)
    : file_(std::move(file)), tracked_(std::move(tracked)) {
  pending_ =
      "step,time [s],kinetic_energy [J],unbalanced_force_ratio [-],contact_count [-],"
      "wall_contact_count [-],mean_contact_force [N],intact_bonds [-],broken_bonds [-]";
  for (const Wall& w : sim.walls()) {
    pending_ += fmt::format(",{0}_force_x [N],{0}_force_y [N],{0}_force_z [N]", w.name);
    if (w.shape == WallShape::kCylinder) pending_ += fmt::format(",{}_radial_force [N]", w.name);
    pending_ += fmt::format(",{0}_torque_x [N m],{0}_torque_y [N m],{0}_torque_z [N m]", w.name);
  }
  for (const ParticleId id : tracked_) {
    pending_ += fmt::format(
        ",particle_{0}_force_x [N],particle_{0}_force_y [N],particle_{0}_force_z [N],"
        "particle_{0}_torque_x [N m],particle_{0}_torque_y [N m],particle_{0}_torque_z [N m]",
        id);
  }
  pending_ += '\n';
}

void HistoryWriter::record(const Simulation& sim) {
  const ContactStatistics c = sim.contact_statistics();
  const double ratio = sim.unbalanced_force_ratio();
  pending_ += fmt::format(
      "{},{},{},{},{},{},{},{},{}", sim.step_count(), num(sim.time()), num(sim.kinetic_energy()),
      std::isnan(ratio) ? std::string("nan") : num(ratio), c.contact_count, c.wall_contact_count,
      num(c.mean_contact_force), sim.intact_bond_count(), sim.cracks().size());
  for (const Wall& w : sim.walls()) {
    pending_ += fmt::format(",{},{},{}", num(w.force.x()), num(w.force.y()), num(w.force.z()));
    if (w.shape == WallShape::kCylinder) pending_ += fmt::format(",{}", num(w.radial_force));
    pending_ += fmt::format(",{},{},{}", num(w.torque.x()), num(w.torque.y()), num(w.torque.z()));
  }
  const ParticleStore& p = sim.particles();
  for (const ParticleId id : tracked_) {
    const std::uint32_t i = p.index_of(id);
    const Vec3& f = p.force[i];
    const Vec3& t = p.torque[i];
    pending_ += fmt::format(",{},{},{},{},{},{}", num(f.x()), num(f.y()), num(f.z()), num(t.x()),
                         num(t.y()), num(t.z()));
  }
  pending_ += '\n';
  ++rows_;
  if (pending_.size() > (1u << 20)) flush();
}

void HistoryWriter::flush() {
  if (!created_) {
    // The header and the first rows appear at once (a reader never sees an empty file).
    write_file_atomically(file_, pending_);
    created_ = true;
    bytes_written_ = pending_.size();
    pending_.clear();
    return;
  }
  if (pending_.empty()) return;
  std::FILE* file = std::fopen(file_.c_str(), "ab");
  if (file == nullptr) {
    throw std::runtime_error(
        fmt::format("cannot append to {}: {}", file_.string(), std::strerror(errno)));
  }
  const bool written = std::fwrite(pending_.data(), 1, pending_.size(), file) == pending_.size();
  const bool closed = std::fclose(file) == 0;  // fclose flushes
  if (!written || !closed) {
    throw std::runtime_error(
        fmt::format("cannot append to {}: {}", file_.string(), std::strerror(errno)));
  }
  bytes_written_ += pending_.size();
  pending_.clear();
}

namespace {

void append_vector_array(std::string& out, const char* name, const std::vector<Vec3>& values) {
  out += fmt::format(
      "        <DataArray type=\"Float64\" Name=\"{}\" NumberOfComponents=\"3\" "
      "format=\"ascii\">\n",
      name);
  for (const Vec3& v : values) out += fmt::format("{} {} {}\n", v.x(), v.y(), v.z());
  out += "        </DataArray>\n";
}
template <typename T>
void append_scalar_array(std::string& out, const char* type, const char* name,
                         const std::vector<T>& values) {
  out += fmt::format("        <DataArray type=\"{}\" Name=\"{}\" format=\"ascii\">\n", type, name);
  for (const T& v : values) out += fmt::format("{}\n", v);
  out += "        </DataArray>\n";
}

// Points plus one cell per point (vertices) or per pair of points (lines).
void append_cells(std::string& out, std::size_t cells, int points_per_cell, int vtk_type) {
  out += "      <Cells>\n";
  out += "        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
  for (std::size_t c = 0; c < cells * points_per_cell; ++c) out += fmt::format("{}\n", c);
  out += "        </DataArray>\n";
  out += "        <DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  for (std::size_t c = 1; c <= cells; ++c) out += fmt::format("{}\n", c * points_per_cell);
  out += "        </DataArray>\n";
  out += "        <DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";
  for (std::size_t c = 0; c < cells; ++c) out += fmt::format("{}\n", vtk_type);
  out += "        </DataArray>\n";
  out += "      </Cells>\n";
}

std::string vtu_header(std::size_t points, std::size_t cells) {
  return fmt::format(
      "<?xml version=\"1.0\"?>\n"
      "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" "
      "header_type=\"UInt64\">\n  <UnstructuredGrid>\n"
      "    <Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">\n",
      points, cells);
}
const char* kVtuFooter = "    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n";

}  // namespace

std::string particles_vtu(const Simulation& sim, const std::vector<PointArray>& extra) {
  const ParticleStore& p = sim.particles();
  const std::size_t n = p.size();
  // Written in id order, so that snapshots line up row by row in ParaView's spreadsheet.
  std::vector<Vec3> x(n), v(n), w(n);
  std::vector<ParticleId> ids(n);
  std::vector<double> r(n);
  std::vector<int> material(n);
  const std::vector<double>& level = sim.grain_levels();
  for (std::size_t pid = 0; pid < n; ++pid) {
    const std::uint32_t i = p.index_of(static_cast<ParticleId>(pid));
    x[pid] = p.position[i];
    v[pid] = p.velocity[i];
    w[pid] = p.angular_velocity[i];
    ids[pid] = p.id[i];
    r[pid] = p.radius[i];
    material[pid] = p.material[i];
  }
  std::string out = vtu_header(n, n);
  out += "      <PointData Scalars=\"radius\" Vectors=\"velocity\">\n";
  append_scalar_array(out, "UInt32", "id", ids);
  append_scalar_array(out, "Float64", "radius", r);
  append_vector_array(out, "velocity", v);
  append_vector_array(out, "angular_velocity", w);
  append_scalar_array(out, "Int32", "material", material);
  if (level.size() == n) append_scalar_array(out, "Float64", "cementation_level", level);
  for (const PointArray& a : extra) {
    if (a.values.size() != n * static_cast<std::size_t>(a.components)) continue;
    out += fmt::format(
        "        <DataArray type=\"Float64\" Name=\"{}\" NumberOfComponents=\"{}\" "
        "format=\"ascii\">\n",
        a.name, a.components);
    for (std::size_t k = 0; k < a.values.size(); ++k) {
      out += fmt::format("{}{}", a.values[k], (k + 1) % a.components ? ' ' : '\n');
    }
    out += "        </DataArray>\n";
  }
  out += "      </PointData>\n      <Points>\n";
  append_vector_array(out, "position", x);
  out += "      </Points>\n";
  append_cells(out, n, 1, 1);  // VTK_VERTEX
  out += kVtuFooter;
  return out;
}

std::string particles_text(const Simulation& sim, const std::string& comment) {
  const ParticleStore& p = sim.particles();
  std::string out = "# " + comment + "\n";
  const bool clumps = sim.clumps().size() > 0;
  out += fmt::format("# step {} time {} s, {} spheres; columns: x y z r (m){}\n", sim.step_count(),
                     num(sim.time()), p.size(),
                     clumps ? " clump (0: free, k > 0: member of clump k)" : "");
  for (std::size_t pid = 0; pid < p.size(); ++pid) {
    const std::uint32_t i = p.index_of(static_cast<ParticleId>(pid));
    const Vec3& x = p.position[i];
    out += fmt::format("{} {} {} {}", num(x.x()), num(x.y()), num(x.z()), num(p.radius[i]));
    if (clumps) out += fmt::format(" {}", p.clump[i] + 1);
    out += '\n';
  }
  return out;
}

std::string contacts_vtu(const Simulation& sim) {
  const ParticleStore& p = sim.particles();
  const NeighborList& nl = sim.neighbors();
  const ContactSlots& pairs = sim.pair_contacts();
  const ContactSlots& walls = sim.wall_contacts();
  std::vector<Vec3> points, normal_force, shear_force, bending, twist;
  std::vector<double> normal_magnitude;
  std::vector<int> is_wall, plastic;
  auto add = [&](const Vec3& a, const Vec3& b, const ContactSlots& slots, std::size_t e,
                 bool wall) {
    const ContactHistory& h = slots.history[e];
    points.push_back(a);
    points.push_back(b);
    normal_force.push_back(h.normal_force * h.normal);
    shear_force.push_back(h.shear_force);
    normal_magnitude.push_back(h.normal_force);
    is_wall.push_back(wall ? 1 : 0);
    if (slots.has_moments()) {
      const MomentParameters& m = slots.moment_parameters[e];
      const MomentHistory& mh = slots.moment_history[e];
      bending.push_back(mh.rolling_moment);
      twist.push_back(mh.twist_moment);
      plastic.push_back(moment_plastic_state(mh.rolling_moment, mh.twist_moment,
                                             m.rolling_limit_length, m.twist_limit_length,
                                             h.normal_force));
    } else {
      bending.push_back(Vec3::Zero());
      twist.push_back(Vec3::Zero());
      plastic.push_back(0);
    }
  };
  for (std::size_t i = 0; i < p.size() && nl.build_count() > 0; ++i) {
    for (std::uint32_t e = nl.pair_start[i]; e < nl.pair_start[i + 1]; ++e) {
      if (pairs.active[e]) add(p.position[i], p.position[nl.pair_partner[e]], pairs, e, false);
    }
    for (std::uint32_t e = nl.wall_start[i]; e < nl.wall_start[i + 1]; ++e) {
      if (!walls.active[e]) continue;
      // A line from the sphere centre to its contact point on the wall.
      add(p.position[i], p.position[i] - p.radius[i] * walls.history[e].normal, walls, e, true);
    }
  }
  const std::size_t cells = normal_force.size();
  std::string out = vtu_header(points.size(), cells);
  out += "      <CellData Vectors=\"normal_force\">\n";
  append_vector_array(out, "normal_force", normal_force);
  append_vector_array(out, "shear_force", shear_force);
  append_scalar_array(out, "Float64", "normal_force_magnitude", normal_magnitude);
  append_scalar_array(out, "Int32", "wall_contact", is_wall);
  append_vector_array(out, "bending_moment", bending);
  append_vector_array(out, "twist_moment", twist);
  append_scalar_array(out, "Int32", "moment_plastic_1bending_2twist", plastic);
  out += "      </CellData>\n      <Points>\n";
  append_vector_array(out, "position", points);
  out += "      </Points>\n";
  append_cells(out, cells, 2, 3);  // VTK_LINE
  out += kVtuFooter;
  return out;
}

std::string bonds_vtu(const Simulation& sim) {
  const ParticleStore& p = sim.particles();
  const BondSlots& bonds = sim.bonds();
  std::vector<Vec3> points, normal_force, shear_force, bending, twist;
  std::vector<double> level;
  std::vector<int> plastic;
  auto add_state = [&](const BondState& s, const BondParameters& bp) {
    normal_force.push_back(s.normal_force * s.normal);
    shear_force.push_back(s.shear_force);
    bending.push_back(s.rolling_moment);
    twist.push_back(s.twist_moment);
    // With moment breakage the limits are strengths, not caps: nothing is plastic.
    plastic.push_back(bp.moment_breakage ? 0
                                         : moment_plastic_state(s.rolling_moment, s.twist_moment,
                                                                bp.rolling_limit_length,
                                                                bp.twist_limit_length,
                                                                std::abs(s.normal_force)));
    level.push_back(bp.level);
  };
  for (std::size_t b = 0; b < bonds.size(); ++b) {
    if (!bonds.intact[b]) continue;
    points.push_back(p.position[p.index_of(bonds.id_1[b])]);
    points.push_back(p.position[p.index_of(bonds.id_2[b])]);
    add_state(bonds.state[b], bonds.parameters[b]);
  }
  // Grain-wall bonds: a segment from the grain centre to its bond point on the wall.
  const WallBondSlots& wall_bonds = sim.wall_bonds();
  for (std::size_t b = 0; b < wall_bonds.size(); ++b) {
    if (!wall_bonds.intact[b]) continue;
    const std::uint32_t i = p.index_of(wall_bonds.id[b]);
    const BondState& s = wall_bonds.state[b];
    const double reach = p.radius[i] - s.reference_penetration;  // bond length at rest
    points.push_back(p.position[i]);
    points.push_back(s.normal.isZero() ? p.position[i] : Vec3(p.position[i] - reach * s.normal));
    add_state(s, wall_bonds.parameters[b]);
  }
  std::string out = vtu_header(points.size(), level.size());
  out += "      <CellData Scalars=\"bond_level\">\n";
  append_scalar_array(out, "Float64", "bond_level", level);
  append_vector_array(out, "normal_force", normal_force);
  append_vector_array(out, "shear_force", shear_force);
  append_vector_array(out, "bending_moment", bending);
  append_vector_array(out, "twist_moment", twist);
  append_scalar_array(out, "Int32", "moment_plastic_1bending_2twist", plastic);
  out += "      </CellData>\n      <Points>\n";
  append_vector_array(out, "position", points);
  out += "      </Points>\n";
  append_cells(out, level.size(), 2, 3);
  out += kVtuFooter;
  return out;
}

namespace {
const char* mode_name(BondBreak mode) {
  switch (mode) {
    case BondBreak::kTension:
      return "tension";
    case BondBreak::kShear:
      return "shear";
    case BondBreak::kMoment:
      return "moment";
    case BondBreak::kNone:
      break;
  }
  return "none";
}
}  // namespace

std::string cracks_csv(const Simulation& sim) {
  std::string out =
      "time [s],step,id_1,id_2,x [m],y [m],z [m],mode,normal_force [N],shear_force [N],"
      "bond_level [%],wall,bending_moment [N m],twist_moment [N m]\n";
  for (const CrackRecord& c : sim.cracks()) {
    // A grain-wall bond names its wall (id_1 = id_2 = the grain); the column is empty otherwise.
    out += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", num(c.time), c.step, c.id_1,
                       c.id_2, num(c.position.x()), num(c.position.y()), num(c.position.z()),
                       mode_name(c.mode), num(c.normal_force), num(c.shear_force), num(c.level),
                       c.wall >= 0 ? sim.walls()[static_cast<std::size_t>(c.wall)].name : "",
                       num(c.bending_moment), num(c.twist_moment));
  }
  return out;
}

std::string cracks_vtu(const Simulation& sim) {
  const auto& cracks = sim.cracks();
  std::vector<Vec3> points;
  std::vector<double> time, level;
  std::vector<int> mode;
  for (const CrackRecord& c : cracks) {
    points.push_back(c.position);
    time.push_back(c.time);
    level.push_back(c.level);
    mode.push_back(static_cast<int>(c.mode));
  }
  std::string out = vtu_header(points.size(), points.size());
  out += "      <PointData Scalars=\"time\">\n";
  append_scalar_array(out, "Float64", "time", time);
  append_scalar_array(out, "Float64", "bond_level", level);
  append_scalar_array(out, "Int32", "mode_1tension_2shear_3moment", mode);
  out += "      </PointData>\n      <Points>\n";
  append_vector_array(out, "position", points);
  out += "      </Points>\n";
  append_cells(out, points.size(), 1, 1);
  out += kVtuFooter;
  return out;
}

VtkWriter::VtkWriter(std::filesystem::path folder, bool particles, bool contacts)
    : folder_(std::move(folder)), particles_(particles), contacts_(contacts) {}

void VtkWriter::snapshot(const Simulation& sim) {
  if (!particles_ && !contacts_) return;
  const std::string suffix = fmt::format("{:09d}", sim.step_count());
  if (!times_.empty() && times_.back().second == suffix) return;
  times_.emplace_back(sim.time(), suffix);
  if (particles_) {
    std::vector<PointArray> extra;
    for (const auto& source : point_sources_) {
      for (PointArray& a : source(sim)) extra.push_back(std::move(a));
    }
    write_file_atomically(folder_ / ("particles_" + suffix + ".vtu"), particles_vtu(sim, extra));
    write_collection("particles", times_);
    for (Extra& e : extra_) {
      const std::string file = e.make(sim);
      if (file.empty()) continue;
      write_file_atomically(folder_ / (e.prefix + "_" + suffix + ".vtu"), file);
      e.times.emplace_back(sim.time(), suffix);
      write_collection(e.prefix, e.times);
    }
  }
  if (contacts_) {
    write_file_atomically(folder_ / ("contacts_" + suffix + ".vtu"), contacts_vtu(sim));
    write_collection("contacts", times_);
    if (sim.bonds().size() > 0) {
      write_file_atomically(folder_ / ("bonds_" + suffix + ".vtu"), bonds_vtu(sim));
      bond_times_.emplace_back(sim.time(), suffix);
      write_collection("bonds", bond_times_);
    }
  }
}

void VtkWriter::write_collection(const std::string& prefix,
                                 const std::vector<std::pair<double, std::string>>& times) const {
  std::string out =
      "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"1.0\">\n  <Collection>\n";
  for (const auto& [time, suffix] : times) {
    out += fmt::format("    <DataSet timestep=\"{}\" file=\"{}_{}.vtu\"/>\n", time, prefix, suffix);
  }
  out += "  </Collection>\n</VTKFile>\n";
  write_file_atomically(folder_ / (prefix + ".pvd"), out);
}

}  // namespace micpdem
