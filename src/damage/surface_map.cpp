#include "damage/surface_map.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace micpdem {

const char* view_name(SurfaceView view) {
  return view == SurfaceView::kUnrolled ? "unrolled" : "face";
}

namespace {
// The view's horizontal coordinate of a point: arc length R theta (theta in [0, 2 pi) from +x
// about +z) for the unrolled view, x for the face.
double surface_u(SurfaceView view, const ColumnGeometry& column, const Vec3& p) {
  if (view == SurfaceView::kFace) return p.x();
  double theta = std::atan2(p.y() - column.axis_y, p.x() - column.axis_x);
  if (theta < 0) theta += 2 * M_PI;
  return column.radius * theta;
}
}  // namespace

SurfaceLayout surface_layout(const std::vector<Vec3>& reference, const ColumnGeometry& column,
                             SurfaceView view, double cell_size) {
  SurfaceLayout l;
  l.view = view;
  const std::size_t n = reference.size();
  l.cell_of_grain.assign(n, -1);
  l.horizontal.assign(n, Vec3::UnitX());
  if (n == 0 || cell_size <= 0) return l;
  const bool unrolled = view == SurfaceView::kUnrolled;
  l.u_min = unrolled ? 0.0 : column.axis_x - column.radius;
  l.u_max = unrolled ? 2 * M_PI * column.radius : column.axis_x + column.radius;
  l.z_min = column.bottom;
  l.z_max = column.top;
  l.columns = std::max<std::size_t>(
      1, static_cast<std::size_t>(std::lround((l.u_max - l.u_min) / cell_size)));
  l.rows =
      std::max<std::size_t>(1, static_cast<std::size_t>(std::lround(column.height() / cell_size)));
  std::vector<double> depth(n),
      outermost(l.columns * l.rows, -std::numeric_limits<double>::infinity());
  std::vector<std::int32_t> cell(n, -1);
  for (std::size_t i = 0; i < n; ++i) {
    const double dx = reference[i].x() - column.axis_x, dy = reference[i].y() - column.axis_y;
    double u;
    if (unrolled) {
      double theta = std::atan2(dy, dx);
      if (theta < 0) theta += 2 * M_PI;
      u = column.radius * theta;
      depth[i] = std::hypot(dx, dy);
      l.horizontal[i] = Vec3(-std::sin(theta), std::cos(theta), 0);
    } else {
      u = reference[i].x();
      depth[i] = -dy;
    }
    const auto c = static_cast<std::int64_t>(std::floor((u - l.u_min) / l.cell_u()));
    const auto r = static_cast<std::int64_t>(std::floor((reference[i].z() - l.z_min) / l.cell_z()));
    if (c < 0 || r < 0 || c >= static_cast<std::int64_t>(l.columns) ||
        r >= static_cast<std::int64_t>(l.rows)) {
      continue;
    }
    cell[i] = static_cast<std::int32_t>(r * static_cast<std::int64_t>(l.columns) + c);
    outermost[cell[i]] = std::max(outermost[cell[i]], depth[i]);
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (cell[i] >= 0 && depth[i] >= outermost[cell[i]] - column.mean_grain_diameter) {
      l.cell_of_grain[i] = cell[i];
    }
  }
  return l;
}

SurfaceGrid map_values(const SurfaceLayout& layout, const std::vector<double>& grain_value) {
  SurfaceGrid g;
  const std::size_t cells = layout.columns * layout.rows;
  std::vector<double> sum(cells, 0.0);
  g.grains.assign(cells, 0);
  for (std::size_t i = 0; i < layout.cell_of_grain.size(); ++i) {
    const std::int32_t c = layout.cell_of_grain[i];
    if (c < 0 || !std::isfinite(grain_value[i])) continue;
    sum[c] += grain_value[i];
    ++g.grains[c];
  }
  g.value.assign(cells, std::numeric_limits<double>::quiet_NaN());
  for (std::size_t c = 0; c < cells; ++c) {
    if (g.grains[c]) g.value[c] = sum[c] / g.grains[c];
  }
  return g;
}

std::vector<double> horizontal_strain(const SurfaceLayout& layout,
                                      const std::vector<GrainStrain>& strains) {
  std::vector<double> out(strains.size(), 0.0);
  for (std::size_t i = 0; i < strains.size(); ++i) {
    if (layout.cell_of_grain[i] < 0) continue;
    const Vec3& h = layout.horizontal[i];
    out[i] = h.dot(strains[i].green_lagrange * h);
  }
  return out;
}

std::string surface_grid_csv(const SurfaceLayout& layout, const SurfaceGrid& grid,
                             const std::string& value_column) {
  std::string out =
      fmt::format("{} [m],z [m],{},surface_grains\n",
                  layout.view == SurfaceView::kUnrolled ? "arc_length" : "x", value_column);
  for (std::size_t r = 0; r < layout.rows; ++r) {
    for (std::size_t c = 0; c < layout.columns; ++c) {
      const std::size_t k = r * layout.columns + c;
      out += fmt::format(
          "{},{},{},{}\n", layout.u_min + (c + 0.5) * layout.cell_u(),
          layout.z_min + (r + 0.5) * layout.cell_z(),
          std::isnan(grid.value[k]) ? std::string("nan") : fmt::format("{}", grid.value[k]),
          grid.grains[k]);
    }
  }
  return out;
}

std::vector<SurfaceSegment> surface_pair_segments(const SurfaceLayout& layout,
                                                  const ColumnGeometry& column,
                                                  const std::vector<Vec3>& reference,
                                                  const std::vector<ReferencePair>& pairs) {
  std::vector<SurfaceSegment> out;
  const double half_width = 0.5 * (layout.u_max - layout.u_min);
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    const ReferencePair& p = pairs[k];
    if (p.grain_1 >= layout.cell_of_grain.size() || p.grain_2 >= layout.cell_of_grain.size() ||
        layout.cell_of_grain[p.grain_1] < 0 || layout.cell_of_grain[p.grain_2] < 0) {
      continue;
    }
    const Vec3& a = reference[p.grain_1];
    const Vec3& b = reference[p.grain_2];
    SurfaceSegment s{surface_u(layout.view, column, a), a.z(), surface_u(layout.view, column, b),
                     b.z(), k};
    if (layout.view == SurfaceView::kUnrolled && std::abs(s.u_2 - s.u_1) > half_width) continue;
    out.push_back(s);
  }
  return out;
}

std::string surface_network_csv(const SurfaceLayout& layout,
                                const std::vector<SurfaceSegment>& segments,
                                const std::vector<double>& change,
                                const std::vector<std::uint8_t>& separated) {
  const char* u = layout.view == SurfaceView::kUnrolled ? "arc_length" : "x";
  std::string out = fmt::format(
      "{0}_1 [m],z_1 [m],{0}_2 [m],z_2 [m],relative_distance_change [-],separated\n", u);
  for (const SurfaceSegment& s : segments) {
    out += fmt::format("{},{},{},{},{},{}\n", s.u_1, s.z_1, s.u_2, s.z_2, change[s.pair],
                       separated[s.pair] ? 1 : 0);
  }
  return out;
}

}  // namespace micpdem
