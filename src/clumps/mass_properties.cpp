#include "clumps/mass_properties.hpp"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <utility>

namespace micpdem {

namespace {

constexpr double kPi = std::numbers::pi;

// Relative gap below which two surfaces count as touching, not overlapping (see the header).
constexpr double kTouchTolerance = 1e-10;

// Mass moments of a body about the reference point p0 (global axes): mass, volume,
// M1 = int (x - p0) dm and S = int (x - p0)(x - p0)^T dm.
struct Moments {
  double mass = 0;
  double volume = 0;
  Vec3 first = Vec3::Zero();
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();

  // Adds (sign = +1) or removes (sign = -1) a body whose moments are known about a point that
  // sits at `a` relative to p0: S_p0 = S_a + a M1^T + M1 a^T + m a a^T, M1_p0 = M1 + m a.
  void add(double sign, double m, double v, const Vec3& m1, const Eigen::Matrix3d& s,
           const Vec3& a) {
    mass += sign * m;
    volume += sign * v;
    first += sign * (m1 + m * a);
    second += sign * (s + a * m1.transpose() + m1 * a.transpose() + m * a * a.transpose());
  }
};

void validate(const std::vector<ClumpMember>& members) {
  if (members.empty())
    throw std::invalid_argument("clump mass properties: the clump has no members");
  for (std::size_t i = 0; i < members.size(); ++i) {
    const ClumpMember& m = members[i];
    if (!m.center.allFinite()) {
      throw std::invalid_argument(fmt::format("clump member {}: centre ({}, {}, {}) is not finite",
                                              i, m.center.x(), m.center.y(), m.center.z()));
    }
    if (!std::isfinite(m.radius) || m.radius <= 0) {
      throw std::invalid_argument(
          fmt::format("clump member {}: radius must be finite and > 0, got {}", i, m.radius));
    }
    if (!std::isfinite(m.density) || m.density <= 0) {
      throw std::invalid_argument(
          fmt::format("clump member {}: density must be finite and > 0, got {}", i, m.density));
    }
  }
}

double sphere_volume(double r) {
  return 4.0 / 3.0 * kPi * r * r * r;
}

// Reference point: the mean of the member centres weighted by the sphere masses, close to the
// centroid, so that S - m c c^T does not lose digits when the clump sits far from the origin.
Vec3 reference_point(const std::vector<ClumpMember>& members) {
  Vec3 sum = Vec3::Zero();
  double total = 0;
  for (const ClumpMember& m : members) {
    const double w = m.density * sphere_volume(m.radius);
    sum += w * m.center;
    total += w;
  }
  return sum / total;
}

// Geometry of the overlap of members a < b.
struct PairOverlap {
  bool overlap = false;
  bool contained = false;  // one sphere inside the other (the lens is the smaller sphere)
  std::size_t inner = 0;   // index of the smaller sphere when contained
  double d = 0;            // distance of the centres
  Vec3 u = Vec3::UnitX();  // unit axis from a to b (not contained)
  double ha = 0, hb = 0;   // heights of the caps of a and b that make the lens (not contained)
};

PairOverlap pair_overlap(const std::vector<ClumpMember>& members, std::size_t a, std::size_t b) {
  PairOverlap p;
  const double ra = members[a].radius, rb = members[b].radius;
  const Vec3 axis = members[b].center - members[a].center;
  p.d = axis.norm();
  if (ra + rb - p.d <= kTouchTolerance * std::min(ra, rb)) return p;
  p.overlap = true;
  if (p.d <= std::abs(ra - rb)) {
    p.contained = true;
    p.inner = ra <= rb ? a : b;
    return p;
  }
  p.u = axis / p.d;
  // The plane of the intersection circle sits at x0 = (d^2 + ra^2 - rb^2) / (2d) from a's centre;
  // the cap heights ra - x0 and x0 - (d - rb), written as products so that thin lenses keep
  // their digits.
  const double gap = ra + rb - p.d;
  p.ha = gap * (rb - ra + p.d) / (2 * p.d);
  p.hb = gap * (ra - rb + p.d) / (2 * p.d);
  return p;
}

// Moments of the lens of members a and b about a's centre (global axes), density rho.
// Slices perpendicular to the axis, s the axial coordinate from a's centre: disk radius^2 is
// ra^2 - s^2 on a's cap (s in [ra - ha, ra]) and rb^2 - (s - d)^2 on b's cap
// (s in [d - rb, d - rb + hb]). Per slice: dm = rho pi rho2 ds, axial moments s dm and s^2 dm,
// perpendicular second moment (rho2 / 4) dm about each transverse axis. Integrands of degree <= 4:
// 3-point Gauss-Legendre on each cap is exact.
void lens_moments(const std::vector<ClumpMember>& members, std::size_t a, std::size_t b,
                  const PairOverlap& p, double rho, double& m, double& v, Vec3& m1,
                  Eigen::Matrix3d& s) {
  static constexpr double kNode[3] = {-0.7745966692414833770358531, 0.0,
                                      0.7745966692414833770358531};  // sqrt(3/5)
  static constexpr double kWeight[3] = {5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0};
  const double ra = members[a].radius, rb = members[b].radius;
  double i0 = 0, i1 = 0, i2 = 0, ip = 0;  // int rho2, s rho2, s^2 rho2, rho2^2 / 4 over ds
  for (int k = 0; k < 3; ++k) {
    // a's cap: ra - s = (ha/2)(1 - xi).
    const double wa = 0.5 * p.ha * (1 - kNode[k]);
    const double sa = ra - wa;
    const double rho2a = wa * (ra + sa);
    const double ja = 0.5 * p.ha * kWeight[k];
    // b's cap: t = s - d, rb + t = (hb/2)(1 + xi).
    const double wb = 0.5 * p.hb * (1 + kNode[k]);
    const double tb = wb - rb;
    const double rho2b = wb * (rb - tb);
    const double sb = tb + p.d;
    const double jb = 0.5 * p.hb * kWeight[k];
    i0 += ja * rho2a + jb * rho2b;
    i1 += ja * sa * rho2a + jb * sb * rho2b;
    i2 += ja * sa * sa * rho2a + jb * sb * sb * rho2b;
    ip += 0.25 * (ja * rho2a * rho2a + jb * rho2b * rho2b);
  }
  v = kPi * i0;
  m = rho * v;
  m1 = rho * kPi * i1 * p.u;
  const Eigen::Matrix3d uu = p.u * p.u.transpose();
  s = rho * kPi * (i2 * uu + ip * (Eigen::Matrix3d::Identity() - uu));
}

// Distance from the lens (intersection) of members a and b to the point x (0 inside).
double lens_distance(const std::vector<ClumpMember>& members, std::size_t a, std::size_t b,
                     const PairOverlap& p, const Vec3& x) {
  if (p.contained) {
    const ClumpMember& in = members[p.inner];
    return std::max(0.0, (x - in.center).norm() - in.radius);
  }
  const ClumpMember& A = members[a];
  const ClumpMember& B = members[b];
  const double da = (x - A.center).norm(), db = (x - B.center).norm();
  if (da <= A.radius && db <= B.radius) return 0.0;
  // The closest point is on a's surface inside b, on b's surface inside a, or on the rim circle.
  const double x0 = A.radius - p.ha;
  const Vec3 o = A.center + x0 * p.u;
  const double rim = std::sqrt(std::max(0.0, p.ha * (2 * A.radius - p.ha)));
  const Vec3 rel = x - o;
  const double axial = rel.dot(p.u);
  const double radial = (rel - axial * p.u).norm();
  double best = std::hypot(axial, radial - rim);
  if (da > A.radius) {
    const Vec3 q = A.center + (A.radius / da) * (x - A.center);
    if ((q - B.center).norm() <= B.radius) best = std::min(best, da - A.radius);
  }
  if (db > B.radius) {
    const Vec3 q = B.center + (B.radius / db) * (x - B.center);
    if ((q - A.center).norm() <= A.radius) best = std::min(best, db - B.radius);
  }
  return best;
}

ClumpMassProperties finish(const std::vector<ClumpMember>& members, const Vec3& p0,
                           const Moments& mo) {
  ClumpMassProperties out;
  out.mass = mo.mass;
  out.volume = mo.volume;
  const Vec3 c = mo.first / mo.mass;
  out.center_of_mass = p0 + c;
  const Eigen::Matrix3d sc = mo.second - mo.mass * c * c.transpose();
  Eigen::Matrix3d inertia = sc.trace() * Eigen::Matrix3d::Identity() - sc;
  out.inertia = 0.5 * (inertia + inertia.transpose());
  if (members.size() == 1) {
    out.principal_inertia = out.inertia.diagonal();
    out.orientation = Eigen::Quaterniond::Identity();
  } else {
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(out.inertia);
    out.principal_inertia = solver.eigenvalues();
    Eigen::Matrix3d axes = solver.eigenvectors();
    if (axes.determinant() < 0) axes.col(2) *= -1;
    out.orientation = Eigen::Quaterniond(axes).normalized();
  }
  const Eigen::Quaterniond to_body = out.orientation.conjugate();
  out.body_offsets.reserve(members.size());
  for (const ClumpMember& m : members) {
    out.body_offsets.push_back(to_body * (m.center - out.center_of_mass));
  }
  return out;
}

// Voxel moments about p0 (see detail::clump_mass_properties_voxel).
Moments voxel_moments(const std::vector<ClumpMember>& members, const Vec3& p0, double dx) {
  Vec3 lo = members[0].center.array() - members[0].radius;
  Vec3 hi = members[0].center.array() + members[0].radius;
  for (const ClumpMember& m : members) {
    lo = lo.cwiseMin(Vec3(m.center.array() - m.radius));
    hi = hi.cwiseMax(Vec3(m.center.array() + m.radius));
  }
  long long n[3];
  double g[3];  // grid origin (lower corner) per axis, centred on the bounding box
  for (int k = 0; k < 3; ++k) {
    const double cells = std::ceil((hi[k] - lo[k]) / dx);
    if (!(cells <= 65536)) {
      throw std::invalid_argument(fmt::format(
          "clump voxel integration: {} cells along axis {} (at most 65536), dx = {} is too small",
          cells, k, dx));
    }
    n[k] = std::max(1LL, static_cast<long long>(cells));
    g[k] = 0.5 * (lo[k] + hi[k]) - 0.5 * static_cast<double>(n[k]) * dx;
  }
  if (n[1] * n[2] > (1LL << 26)) {
    throw std::invalid_argument(
        fmt::format("clump voxel integration: {} x {} rows (at most 2^26), dx = {} is too small",
                    n[1], n[2], dx));
  }
  const double cell_volume = dx * dx * dx;
  const double self = dx * dx / 12.0;  // int x^2 dm / m of a cube about its centre
  Moments mo;
  std::vector<std::size_t> in_slab;
  std::vector<std::pair<long long, long long>> covered, merged;
  for (long long kz = 0; kz < n[2]; ++kz) {
    const double z = g[2] + (static_cast<double>(kz) + 0.5) * dx;
    in_slab.clear();
    for (std::size_t i = 0; i < members.size(); ++i) {
      if (std::abs(z - members[i].center.z()) <= members[i].radius) in_slab.push_back(i);
    }
    if (in_slab.empty()) continue;
    const double zr = z - p0.z();
    for (long long jy = 0; jy < n[1]; ++jy) {
      const double y = g[1] + (static_cast<double>(jy) + 0.5) * dx;
      const double yr = y - p0.y();
      double rm = 0, rv = 0, rmx = 0, rmxx = 0;  // row sums: mass, cells, int x dm, int x^2 dm
      covered.clear();
      for (std::size_t i : in_slab) {
        const ClumpMember& m = members[i];
        const double dy = y - m.center.y(), dz = z - m.center.z();
        const double q = m.radius * m.radius - dy * dy - dz * dz;
        if (q < 0) continue;
        const double h = std::sqrt(q);
        // Cells whose centres g + (i + 1/2) dx lie in [cx - h, cx + h].
        long long a = static_cast<long long>(std::ceil((m.center.x() - h - g[0]) / dx - 0.5));
        long long b = static_cast<long long>(std::floor((m.center.x() + h - g[0]) / dx - 0.5));
        a = std::max(a, 0LL);
        b = std::min(b, n[0] - 1);
        if (a > b) continue;
        const double mc = m.density * cell_volume;
        auto emit = [&](long long lo_i, long long hi_i) {
          const double cnt = static_cast<double>(hi_i - lo_i + 1);
          const double xm = g[0] + (0.5 * static_cast<double>(lo_i + hi_i) + 0.5) * dx - p0.x();
          rm += mc * cnt;
          rv += cnt;
          rmx += mc * cnt * xm;
          rmxx += mc * (cnt * xm * xm + dx * dx * cnt * (cnt * cnt - 1) / 12.0);
        };
        // The part of [a, b] not yet owned by an earlier member.
        long long cur = a;
        for (const auto& [clo, chi] : covered) {
          if (chi < cur) continue;
          if (clo > b) break;
          if (clo > cur) emit(cur, clo - 1);
          cur = std::max(cur, chi + 1);
          if (cur > b) break;
        }
        if (cur <= b) emit(cur, b);
        // Record [a, b] as owned (sorted, disjoint, merged).
        covered.emplace_back(a, b);
        std::sort(covered.begin(), covered.end());
        merged.clear();
        for (const auto& iv : covered) {
          if (!merged.empty() && iv.first <= merged.back().second + 1) {
            merged.back().second = std::max(merged.back().second, iv.second);
          } else {
            merged.push_back(iv);
          }
        }
        std::swap(covered, merged);
      }
      if (rm == 0) continue;
      mo.mass += rm;
      mo.volume += rv * cell_volume;
      mo.first += Vec3(rmx, rm * yr, rm * zr);
      Eigen::Matrix3d& s = mo.second;
      s(0, 0) += rmxx + rm * self;
      s(1, 1) += rm * (yr * yr + self);
      s(2, 2) += rm * (zr * zr + self);
      s(0, 1) += rmx * yr;
      s(0, 2) += rmx * zr;
      s(1, 2) += rm * yr * zr;
    }
  }
  Eigen::Matrix3d& s = mo.second;
  s(1, 0) = s(0, 1);
  s(2, 0) = s(0, 2);
  s(2, 1) = s(1, 2);
  return mo;
}

}  // namespace

ClumpMassProperties clump_mass_properties(const std::vector<ClumpMember>& members) {
  validate(members);
  const Vec3 p0 = reference_point(members);
  const std::size_t n = members.size();

  Moments mo;
  for (const ClumpMember& m : members) {
    const double v = sphere_volume(m.radius);
    const double mass = m.density * v;
    mo.add(+1, mass, v, Vec3::Zero(),
           (mass * m.radius * m.radius / 5.0) * Eigen::Matrix3d::Identity(), m.center - p0);
  }

  std::vector<PairOverlap> pairs(n * n);
  bool overlaps = false;
  for (std::size_t a = 0; a < n; ++a) {
    for (std::size_t b = a + 1; b < n; ++b) {
      pairs[a * n + b] = pair_overlap(members, a, b);
      overlaps = overlaps || pairs[a * n + b].overlap;
    }
  }

  // Pairwise subtraction is exact unless three members share a region of positive volume.
  bool triple = false;
  for (std::size_t a = 0; a < n && !triple; ++a) {
    for (std::size_t b = a + 1; b < n && !triple; ++b) {
      const PairOverlap& ab = pairs[a * n + b];
      if (!ab.overlap) continue;
      for (std::size_t c = b + 1; c < n && !triple; ++c) {
        if (!pairs[a * n + c].overlap || !pairs[b * n + c].overlap) continue;
        const double rmin = std::min({members[a].radius, members[b].radius, members[c].radius});
        const double dist = lens_distance(members, a, b, ab, members[c].center);
        triple = dist < members[c].radius - kTouchTolerance * rmin;
      }
    }
  }

  if (triple) {
    double rmin = members[0].radius;
    Vec3 lo = members[0].center.array() - members[0].radius;
    Vec3 hi = members[0].center.array() + members[0].radius;
    for (const ClumpMember& m : members) {
      rmin = std::min(rmin, m.radius);
      lo = lo.cwiseMin(Vec3(m.center.array() - m.radius));
      hi = hi.cwiseMax(Vec3(m.center.array() + m.radius));
    }
    const double dx = std::max(rmin / 40.0, (hi - lo).maxCoeff() / 4096.0);
    ClumpMassProperties out = finish(members, p0, voxel_moments(members, p0, dx));
    out.overlaps = true;
    out.exact = false;
    return out;
  }

  for (std::size_t a = 0; a < n; ++a) {
    for (std::size_t b = a + 1; b < n; ++b) {
      const PairOverlap& p = pairs[a * n + b];
      if (!p.overlap) continue;
      // The overlap keeps a's density (the lower index): remove the copy that b added.
      const double rho = members[b].density;
      if (p.contained) {
        const ClumpMember& in = members[p.inner];
        const double v = sphere_volume(in.radius);
        const double m = rho * v;
        mo.add(-1, m, v, Vec3::Zero(),
               (m * in.radius * in.radius / 5.0) * Eigen::Matrix3d::Identity(), in.center - p0);
      } else {
        double m = 0, v = 0;
        Vec3 m1;
        Eigen::Matrix3d s;
        lens_moments(members, a, b, p, rho, m, v, m1, s);
        mo.add(-1, m, v, m1, s, members[a].center - p0);
      }
    }
  }
  ClumpMassProperties out = finish(members, p0, mo);
  out.overlaps = overlaps;
  out.exact = true;
  return out;
}

namespace detail {

ClumpMassProperties clump_mass_properties_voxel(const std::vector<ClumpMember>& members,
                                                double dx) {
  validate(members);
  if (!std::isfinite(dx) || dx <= 0) {
    throw std::invalid_argument(
        fmt::format("clump voxel integration: cell size must be finite and > 0, got {}", dx));
  }
  const Vec3 p0 = reference_point(members);
  ClumpMassProperties out = finish(members, p0, voxel_moments(members, p0, dx));
  for (std::size_t a = 0; a < members.size() && !out.overlaps; ++a) {
    for (std::size_t b = a + 1; b < members.size() && !out.overlaps; ++b) {
      out.overlaps = pair_overlap(members, a, b).overlap;
    }
  }
  out.exact = false;
  return out;
}

}  // namespace detail

}  // namespace micpdem
