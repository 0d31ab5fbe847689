#include "neighbor/neighbor_list.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace micpdem {

namespace {

// A uniform grid over the bounding box of the spheres. The number of cells is capped at a few per
// sphere so that one escaped grain cannot blow up memory; cells then grow, and the search stays
// correct (only slower).
struct CellGrid {
  Vec3 lower;
  double cell_size = 1;
  int nx = 1, ny = 1, nz = 1;
  std::vector<std::uint32_t> cell_start;  // size cells+1
  std::vector<std::uint32_t> members;     // particle indices grouped by cell

  int clamp_index(double coordinate, double low, int n) const {
    const int c = static_cast<int>(std::floor((coordinate - low) / cell_size));
    return std::clamp(c, 0, n - 1);
  }
  std::size_t cell_of(const Vec3& x) const {
    const int ix = clamp_index(x.x(), lower.x(), nx);
    const int iy = clamp_index(x.y(), lower.y(), ny);
    const int iz = clamp_index(x.z(), lower.z(), nz);
    return (static_cast<std::size_t>(iz) * ny + iy) * nx + ix;
  }

  void setup(const ParticleStore& p, double min_cell_size) {
    const std::size_t n = p.size();
    Vec3 lo = Vec3::Constant(0.0), hi = Vec3::Constant(0.0);
    if (n > 0) {
      lo = hi = p.position[0];
      for (std::size_t i = 1; i < n; ++i) {
        lo = lo.cwiseMin(p.position[i]);
        hi = hi.cwiseMax(p.position[i]);
      }
    }
    if (!lo.allFinite() || !hi.allFinite()) {
      throw std::runtime_error(
          "a particle position is not finite: the simulation became unstable (time step too "
          "large for the stiffness, or a contact parameter out of range)");
    }
    cell_size = std::max(min_cell_size, 1e-300);
    const double max_cells = 8.0 * static_cast<double>(std::max<std::size_t>(n, 64));
    for (;;) {
      const Vec3 extent = (hi - lo) / cell_size;
      const double cells = (std::floor(extent.x()) + 1) * (std::floor(extent.y()) + 1) *
                           (std::floor(extent.z()) + 1);
      if (cells <= max_cells) break;
      cell_size *= 1.5;
    }
    lower = lo;
    nx = static_cast<int>(std::floor((hi.x() - lo.x()) / cell_size)) + 1;
    ny = static_cast<int>(std::floor((hi.y() - lo.y()) / cell_size)) + 1;
    nz = static_cast<int>(std::floor((hi.z() - lo.z()) / cell_size)) + 1;
    const std::size_t cells = static_cast<std::size_t>(nx) * ny * nz;
    cell_start.assign(cells + 1, 0);
    std::vector<std::uint32_t> cell(n);
    for (std::size_t i = 0; i < n; ++i) {
      cell[i] = static_cast<std::uint32_t>(cell_of(p.position[i]));
      ++cell_start[cell[i] + 1];
    }
    std::partial_sum(cell_start.begin(), cell_start.end(), cell_start.begin());
    members.resize(n);
    std::vector<std::uint32_t> fill(cell_start.begin(), cell_start.end() - 1);
    for (std::size_t i = 0; i < n; ++i) members[fill[cell[i]]++] = static_cast<std::uint32_t>(i);
  }
};

double max_radius(const ParticleStore& p) {
  double r = 0;
  for (double ri : p.radius) r = std::max(r, ri);
  return r;
}

}  // namespace

void NeighborList::build(const ParticleStore& p, const std::vector<Wall>& walls, double skin) {
  skin_ = skin;
  const std::size_t n = p.size();
  const double cutoff_max = 2.0 * max_radius(p) + skin;
  CellGrid grid;
  grid.setup(p, cutoff_max);

  // Visit candidate partners of sphere i (all spheres in the 27 surrounding cells with a larger
  // id) and call `emit(j)` for those within reach.
  auto for_each_partner = [&](std::size_t i, auto&& emit) {
    const Vec3& xi = p.position[i];
    const double ri = p.radius[i] + skin;
    const ParticleId idi = p.id[i];
    const int cx = grid.clamp_index(xi.x(), grid.lower.x(), grid.nx);
    const int cy = grid.clamp_index(xi.y(), grid.lower.y(), grid.ny);
    const int cz = grid.clamp_index(xi.z(), grid.lower.z(), grid.nz);
    for (int z = std::max(cz - 1, 0); z <= std::min(cz + 1, grid.nz - 1); ++z) {
      for (int y = std::max(cy - 1, 0); y <= std::min(cy + 1, grid.ny - 1); ++y) {
        const std::size_t row = (static_cast<std::size_t>(z) * grid.ny + y) * grid.nx;
        const std::size_t c0 = row + std::max(cx - 1, 0);
        const std::size_t c1 = row + std::min(cx + 1, grid.nx - 1);
        for (std::uint32_t m = grid.cell_start[c0]; m < grid.cell_start[c1 + 1]; ++m) {
          const std::uint32_t j = grid.members[m];
          if (p.id[j] <= idi) continue;
          // Members of one rigid clump never touch each other.
          if (p.clump[j] != kNoClump && p.clump[j] == p.clump[i]) continue;
          const double reach = ri + p.radius[j];
          if ((p.position[j] - xi).squaredNorm() < reach * reach) emit(j);
        }
      }
    }
  };

  // One pass over the grid: each thread collects the partners of its contiguous block of rows
  // into its own buffer (already in row order), then copies it into place after the prefix sum.
  // (Counting first and filling second would test every candidate pair twice.)
  // Sphere-wall candidates are found in the same pass, into a second buffer per thread.
  pair_start.assign(n + 1, 0);
  wall_start.assign(n + 1, 0);
  const int threads = omp_get_max_threads();
  std::vector<std::vector<std::uint32_t>> buffers(static_cast<std::size_t>(threads));
  std::vector<std::vector<std::uint16_t>> wall_buffers(static_cast<std::size_t>(threads));
#pragma omp parallel num_threads(threads)
  {
    const int t = omp_get_thread_num();
    const std::size_t first = n * static_cast<std::size_t>(t) / static_cast<std::size_t>(threads);
    const std::size_t last =
        n * static_cast<std::size_t>(t + 1) / static_cast<std::size_t>(threads);
    std::vector<std::uint32_t>& buffer = buffers[static_cast<std::size_t>(t)];
    std::vector<std::uint16_t>& wall_buffer = wall_buffers[static_cast<std::size_t>(t)];
    for (std::size_t i = first; i < last; ++i) {
      const std::size_t begin = buffer.size();
      for_each_partner(i, [&](std::uint32_t j) { buffer.push_back(j); });
      // Rows sorted by partner id: deterministic, and the history merge is a linear scan.
      std::sort(buffer.begin() + static_cast<std::ptrdiff_t>(begin), buffer.end(),
                [&](std::uint32_t a, std::uint32_t b) { return p.id[a] < p.id[b]; });
      pair_start[i + 1] = static_cast<std::uint32_t>(buffer.size() - begin);
      const std::size_t wall_begin = wall_buffer.size();
      for (std::size_t w = 0; w < walls.size(); ++w) {
        if (!walls[w].active) continue;
        Vec3 normal;
        double distance;
        if (walls[w].closest(p.position[i], p.radius[i] + skin, normal, distance)) {
          wall_buffer.push_back(static_cast<std::uint16_t>(w));
        }
      }
      wall_start[i + 1] = static_cast<std::uint32_t>(wall_buffer.size() - wall_begin);
    }
#pragma omp barrier
#pragma omp single
    {
      std::partial_sum(pair_start.begin(), pair_start.end(), pair_start.begin());
      std::partial_sum(wall_start.begin(), wall_start.end(), wall_start.begin());
      pair_partner.resize(pair_start[n]);
      pair_partner_id.resize(pair_start[n]);
      wall_index.resize(wall_start[n]);
    }
    if (first < last) {
      std::copy(buffer.begin(), buffer.end(), pair_partner.begin() + pair_start[first]);
      for (std::uint32_t e = pair_start[first]; e < pair_start[last]; ++e) {
        pair_partner_id[e] = p.id[pair_partner[e]];
      }
      std::copy(wall_buffer.begin(), wall_buffer.end(), wall_index.begin() + wall_start[first]);
    }
  }

  // Transposed lists: pair entries in which each sphere is body 2, in increasing entry order.
  incoming_start.assign(n + 1, 0);
  for (std::uint32_t j : pair_partner) ++incoming_start[j + 1];
  std::partial_sum(incoming_start.begin(), incoming_start.end(), incoming_start.begin());
  incoming_pair.resize(pair_partner.size());
  {
    std::vector<std::uint32_t> fill(incoming_start.begin(), incoming_start.end() - 1);
    for (std::uint32_t e = 0; e < pair_partner.size(); ++e)
      incoming_pair[fill[pair_partner[e]]++] = e;
  }

  row_of_id = p.index_of_id();
  reference_position_ = p.position;
  wall_reference_origin_.resize(walls.size());
  wall_reference_active_.resize(walls.size());
  for (std::size_t w = 0; w < walls.size(); ++w) {
    wall_reference_origin_[w] = walls[w].origin;
    wall_reference_active_[w] = walls[w].active ? 1 : 0;
  }
  ++build_count_;
}

bool NeighborList::needs_rebuild(const ParticleStore& p, const std::vector<Wall>& walls,
                                 double radius_growth) const {
  if (reference_position_.size() != p.size() || wall_reference_origin_.size() != walls.size()) {
    return true;
  }
  double max_wall = 0;
  for (std::size_t w = 0; w < walls.size(); ++w) {
    // A wall switched on later needs its candidates; one switched off simply stops acting.
    if (walls[w].active && !wall_reference_active_[w]) return true;
    max_wall = std::max(max_wall, (walls[w].origin - wall_reference_origin_[w]).norm());
  }
  double max_sq = 0;
  const std::size_t n = p.size();
#pragma omp parallel for reduction(max : max_sq) schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    max_sq = std::max(max_sq, (p.position[i] - reference_position_[i]).squaredNorm());
  }
  if (!(max_sq == max_sq)) return true;  // NaN: let the build report the instability
  const double max_particle = std::sqrt(max_sq);
  // A pair left out had a gap above the skin: each sphere may have moved and grown since.
  return 2.0 * (max_particle + radius_growth) > skin_ ||
         max_particle + radius_growth + max_wall > skin_;
}

std::vector<std::uint32_t> NeighborList::spatial_order(const ParticleStore& p, double cell_size) {
  CellGrid grid;
  grid.setup(p, cell_size);
  // Cell members are already grouped by cell in increasing storage index; order ties by id so the
  // result does not depend on the current storage order.
  std::vector<std::uint32_t> order = grid.members;
  for (std::size_t c = 0; c + 1 < grid.cell_start.size(); ++c) {
    std::sort(order.begin() + grid.cell_start[c], order.begin() + grid.cell_start[c + 1],
              [&](std::uint32_t a, std::uint32_t b) { return p.id[a] < p.id[b]; });
  }
  return order;
}

}  // namespace micpdem
