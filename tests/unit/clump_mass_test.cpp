// Mass properties of clumps as the union of their spheres: closed forms for touching members,
// lens volumes, the principal frame, the voxel fallback for triple overlaps, bad input.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <utility>
#include <vector>

#include "clumps/mass_properties.hpp"

using namespace micpdem;

namespace {

constexpr double kPi = std::numbers::pi;

double sphere_mass(double r, double rho) {
  return rho * 4.0 / 3.0 * kPi * r * r * r;
}

// Largest entry of |a - b| relative to the largest principal value of b.
double inertia_error(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(b);
  return (a - b).cwiseAbs().maxCoeff() / solver.eigenvalues().cwiseAbs().maxCoeff();
}

// An independent estimate of the union's moments computed here: a midpoint grid of n x n rows
// in (y, z) over the bounding box, each row integrated exactly in x over the union of the
// chords (the first member covering a stretch gives its density).
struct Estimate {
  double mass = 0, volume = 0;
  Vec3 center = Vec3::Zero();
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
};

Estimate row_estimate(const std::vector<ClumpMember>& members, int n) {
  Vec3 lo = members[0].center, hi = members[0].center;
  for (const auto& m : members) {
    lo = lo.cwiseMin(Vec3(m.center.array() - m.radius));
    hi = hi.cwiseMax(Vec3(m.center.array() + m.radius));
  }
  const Vec3 p = members[0].center;  // moments about this point
  const double hy = (hi.y() - lo.y()) / n, hz = (hi.z() - lo.z()) / n, area = hy * hz;
  double mass = 0, volume = 0;
  Vec3 m1 = Vec3::Zero();
  Eigen::Matrix3d s = Eigen::Matrix3d::Zero();
  std::vector<std::pair<double, double>> done, parts, next;
  for (int k = 0; k < n; ++k) {
    const double z = lo.z() + (k + 0.5) * hz;
    for (int j = 0; j < n; ++j) {
      const double y = lo.y() + (j + 0.5) * hy;
      done.clear();
      for (const auto& m : members) {
        const double q = m.radius * m.radius - (y - m.center.y()) * (y - m.center.y()) -
                         (z - m.center.z()) * (z - m.center.z());
        if (q <= 0) continue;
        const double h = std::sqrt(q);
        parts.assign(1, {m.center.x() - h, m.center.x() + h});
        for (const auto& [c0, c1] : done) {
          next.clear();
          for (const auto& [a, b] : parts) {
            if (c1 <= a || c0 >= b) {
              next.emplace_back(a, b);
              continue;
            }
            if (a < c0) next.emplace_back(a, c0);
            if (c1 < b) next.emplace_back(c1, b);
          }
          std::swap(parts, next);
        }
        done.emplace_back(m.center.x() - h, m.center.x() + h);
        const double yr = y - p.y(), zr = z - p.z();
        for (const auto& [a0, b0] : parts) {
          const double a = a0 - p.x(), b = b0 - p.x();
          const double i0 = b - a, i1 = (b * b - a * a) / 2, i2 = (b * b * b - a * a * a) / 3;
          const double w = m.density * area;
          mass += w * i0;
          volume += area * i0;
          m1 += w * Vec3(i1, yr * i0, zr * i0);
          s(0, 0) += w * i2;
          s(1, 1) += w * i0 * (yr * yr + hy * hy / 12);
          s(2, 2) += w * i0 * (zr * zr + hz * hz / 12);
          s(0, 1) += w * yr * i1;
          s(0, 2) += w * zr * i1;
          s(1, 2) += w * yr * zr * i0;
        }
      }
    }
  }
  s(1, 0) = s(0, 1);
  s(2, 0) = s(0, 2);
  s(2, 1) = s(1, 2);
  Estimate e;
  e.mass = mass;
  e.volume = volume;
  const Vec3 c = m1 / mass;
  e.center = p + c;
  const Eigen::Matrix3d sc = s - mass * c * c.transpose();
  e.inertia = sc.trace() * Eigen::Matrix3d::Identity() - sc;
  return e;
}

// Near-exact reference for two spheres on the x axis (a at 0, b at d): the union is a solid of
// revolution whose slice is the larger of the two concentric disks; 200 000 midpoint slices.
// The overlap takes a's density. Returns the inertia about the centroid in the (x, y, z) axes.
Estimate axisymmetric_pair(double ra, double rb, double d, double rho_a, double rho_b) {
  const double lo = std::min(-ra, d - rb), hi = std::max(ra, d + rb);
  const int n = 200000;
  const double ds = (hi - lo) / n;
  double m = 0, v = 0, m1 = 0, sx = 0, sp = 0;
  for (int i = 0; i < n; ++i) {
    const double s = lo + (i + 0.5) * ds;
    const double qa = ra * ra - s * s, qb = rb * rb - (s - d) * (s - d);
    double r2 = 0, rho = 0;
    if (qa > 0 && qa >= qb) {
      r2 = qa;
      rho = rho_a;
    } else if (qb > 0) {
      // b's disk is the larger here; its ring outside a's disk has density b, the core a's.
      const double core = std::max(qa, 0.0);
      const double dm = kPi * ds * (rho_b * (qb - core) + rho_a * core);
      const double dmp = kPi * ds * (rho_b * (qb * qb - core * core) + rho_a * core * core) / 4;
      m += dm;
      v += kPi * ds * qb;
      m1 += s * dm;
      sx += s * s * dm;
      sp += dmp;
      continue;
    }
    const double dm = rho * kPi * r2 * ds;
    m += dm;
    v += kPi * r2 * ds;
    m1 += s * dm;
    sx += s * s * dm;
    sp += dm * r2 / 4;
  }
  Estimate e;
  e.mass = m;
  e.volume = v;
  const double c = m1 / m;
  e.center = Vec3(c, 0, 0);
  const double sxc = sx - m * c * c;
  e.inertia = Eigen::Vector3d(2 * sp, sxc + sp, sxc + sp).asDiagonal();
  return e;
}

Eigen::Matrix3d rotation_of(const ClumpMassProperties& p) {
  return p.orientation.toRotationMatrix();
}

void expect_frame_consistent(const std::vector<ClumpMember>& members,
                             const ClumpMassProperties& p) {
  EXPECT_NEAR(p.orientation.norm(), 1.0, 1e-14);
  const Eigen::Matrix3d r = rotation_of(p);
  EXPECT_NEAR(r.determinant(), 1.0, 1e-13);
  EXPECT_LE(p.principal_inertia[0], p.principal_inertia[1]);
  EXPECT_LE(p.principal_inertia[1], p.principal_inertia[2]);
  const Eigen::Matrix3d body = r.transpose() * p.inertia * r;
  const double scale = p.principal_inertia.cwiseAbs().maxCoeff();
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(body(i, i), p.principal_inertia[i], 1e-12 * scale);
    for (int j = 0; j < 3; ++j) {
      if (i != j) {
        EXPECT_NEAR(body(i, j), 0.0, 1e-12 * scale) << i << "," << j;
      }
    }
  }
  EXPECT_NEAR((p.inertia - p.inertia.transpose()).cwiseAbs().maxCoeff(), 0.0, 0.0);
  ASSERT_EQ(p.body_offsets.size(), members.size());
  double size = 0;
  for (const auto& m : members) size = std::max(size, (m.center - p.center_of_mass).norm());
  for (std::size_t i = 0; i < members.size(); ++i) {
    const Vec3 back = p.orientation * p.body_offsets[i] + p.center_of_mass;
    EXPECT_LE((back - members[i].center).norm(), 1e-12 * std::max(size, 1e-300)) << i;
  }
}

// A unit direction that is not along a grid axis, so that nothing is exact by accident.
const Vec3 kTilted = Vec3(1, 2, 2) / 3.0;

}  // namespace

TEST(ClumpMassSingle, OneSphereIsTheSphere) {
  const std::vector<ClumpMember> one = {{Vec3(1, -2, 3), 0.4, 2650}};
  const auto p = clump_mass_properties(one);
  const double m = sphere_mass(0.4, 2650);
  EXPECT_NEAR(p.mass, m, 1e-12 * m);
  EXPECT_NEAR(p.volume, 4.0 / 3.0 * kPi * 0.064, 1e-15);
  EXPECT_NEAR((p.center_of_mass - Vec3(1, -2, 3)).norm(), 0.0, 1e-14);
  EXPECT_TRUE(p.orientation.isApprox(Eigen::Quaterniond::Identity(), 0.0));
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(p.principal_inertia[k], 0.4 * m * 0.16, 1e-13 * m);
  EXPECT_NEAR(p.body_offsets[0].norm(), 0.0, 1e-14);
  EXPECT_FALSE(p.overlaps);
  EXPECT_TRUE(p.exact);
}

TEST(ClumpMassTouching, TwoEqualSpheres) {
  const double r = 1.3e-3, rho = 2650;
  const Vec3 mid(0.1, -0.2, 0.3);
  const std::vector<ClumpMember> pair = {{mid - r * kTilted, r, rho}, {mid + r * kTilted, r, rho}};
  const auto p = clump_mass_properties(pair);
  const double m1 = sphere_mass(r, rho);
  EXPECT_FALSE(p.overlaps);
  EXPECT_TRUE(p.exact);
  EXPECT_NEAR(p.mass, 2 * m1, 1e-12 * 2 * m1);
  EXPECT_NEAR(p.volume, 2 * 4.0 / 3.0 * kPi * r * r * r, 1e-12 * p.volume);
  EXPECT_LE((p.center_of_mass - mid).norm(), 1e-12 * r);
  const double axial = 2 * (0.4 * m1 * r * r);
  const double transverse = 2 * (0.4 * m1 * r * r + m1 * r * r);
  EXPECT_NEAR(p.principal_inertia[0], axial, 1e-12 * axial);
  EXPECT_NEAR(p.principal_inertia[1], transverse, 1e-12 * transverse);
  EXPECT_NEAR(p.principal_inertia[2], transverse, 1e-12 * transverse);
  const Eigen::Matrix3d uu = kTilted * kTilted.transpose();
  const Eigen::Matrix3d expected = axial * uu + transverse * (Eigen::Matrix3d::Identity() - uu);
  EXPECT_LE(inertia_error(p.inertia, expected), 1e-12);
  // The principal axis of the smallest value is the line of centres.
  EXPECT_NEAR(std::abs(rotation_of(p).col(0).dot(kTilted)), 1.0, 1e-12);
  expect_frame_consistent(pair, p);
}

TEST(ClumpMassTouching, FarFromTheOriginKeepsItsDigits) {
  // Millimetre grains a kilometre away: moments are taken about a point near the centroid.
  const double r = 1e-3, rho = 2500;
  const Vec3 mid(1000, -2000, 500);
  const std::vector<ClumpMember> pair = {{mid - r * kTilted, r, rho}, {mid + r * kTilted, r, rho}};
  const auto p = clump_mass_properties(pair);
  const double m1 = sphere_mass(r, rho);
  const double axial = 0.8 * m1 * r * r, transverse = 2.8 * m1 * r * r;
  EXPECT_NEAR(p.principal_inertia[0], axial, 1e-9 * axial);
  EXPECT_NEAR(p.principal_inertia[2], transverse, 1e-9 * transverse);
  EXPECT_LE((p.center_of_mass - mid).norm(), 1e-12 * mid.norm());
}

TEST(ClumpMassTouching, RowOfThreeEqualSpheres) {
  // Centres at -2r u, 0, +2r u: axial I = 3 (2/5) m1 r^2 = 6/5 m1 r^2; transverse
  // I = 3 (2/5) m1 r^2 + 2 m1 (2r)^2 = 46/5 m1 r^2.
  const double r = 0.7, rho = 1000;
  const Vec3 c(2, 1, -1);
  const std::vector<ClumpMember> row = {
      {c - 2 * r * kTilted, r, rho}, {c, r, rho}, {c + 2 * r * kTilted, r, rho}};
  const auto p = clump_mass_properties(row);
  const double m1 = sphere_mass(r, rho);
  EXPECT_FALSE(p.overlaps);
  EXPECT_TRUE(p.exact);
  EXPECT_NEAR(p.mass, 3 * m1, 1e-12 * 3 * m1);
  EXPECT_LE((p.center_of_mass - c).norm(), 1e-12 * r);
  const double axial = 6.0 / 5.0 * m1 * r * r, transverse = 46.0 / 5.0 * m1 * r * r;
  EXPECT_NEAR(p.principal_inertia[0], axial, 1e-12 * axial);
  EXPECT_NEAR(p.principal_inertia[1], transverse, 1e-12 * transverse);
  EXPECT_NEAR(p.principal_inertia[2], transverse, 1e-12 * transverse);
  EXPECT_NEAR(std::abs(rotation_of(p).col(0).dot(kTilted)), 1.0, 1e-12);
  expect_frame_consistent(row, p);
}

TEST(ClumpMassTouching, EquilateralTriangleOfThreeEqualSpheres) {
  // Side 2r, so each centre is at 2r/sqrt(3) from the centroid and sum m1 rho_c^2 = 4 m1 r^2,
  // split equally between the two in-plane directions (2 m1 r^2 each).
  //   normal axis:   I = 3 (2/5) m1 r^2 + 4 m1 r^2 = 26/5 m1 r^2
  //   in-plane axes: I = 3 (2/5) m1 r^2 + 2 m1 r^2 = 16/5 m1 r^2 (twice)
  const double r = 2.0e-3, rho = 2650;
  const Vec3 c(-0.5, 0.25, 1.0);
  const Vec3 e1 = kTilted, e2 = Vec3(2, 1, -2) / 3.0;  // orthonormal pair
  const Vec3 normal = e1.cross(e2);
  const double rc = 2 * r / std::sqrt(3.0);
  std::vector<ClumpMember> tri;
  for (int k = 0; k < 3; ++k) {
    const double a = 2 * kPi * k / 3;
    tri.push_back({c + rc * (std::cos(a) * e1 + std::sin(a) * e2), r, rho});
  }
  const auto p = clump_mass_properties(tri);
  const double m1 = sphere_mass(r, rho);
  EXPECT_FALSE(p.overlaps);  // touching within rounding counts as touching
  EXPECT_TRUE(p.exact);
  EXPECT_NEAR(p.mass, 3 * m1, 1e-12 * 3 * m1);
  EXPECT_LE((p.center_of_mass - c).norm(), 1e-12 * r);
  const double in_plane = 16.0 / 5.0 * m1 * r * r, about_normal = 26.0 / 5.0 * m1 * r * r;
  EXPECT_NEAR(p.principal_inertia[0], in_plane, 1e-12 * in_plane);
  EXPECT_NEAR(p.principal_inertia[1], in_plane, 1e-12 * in_plane);
  EXPECT_NEAR(p.principal_inertia[2], about_normal, 1e-12 * about_normal);
  EXPECT_NEAR(std::abs(rotation_of(p).col(2).dot(normal)), 1.0, 1e-12);
  expect_frame_consistent(tri, p);
}

TEST(ClumpMassOverlap, EqualSpheresAtDistanceR) {
  // Two unit spheres at distance 1: the union is 8/3 pi - pi (4 + 1)(2 - 1)^2 / 12 = 9/4 pi;
  // with rho = 1000 its mass is 7068.58 (YADE counts 8377.6, reference section 5.1).
  const double big_r = 1.0, d = 1.0, rho = 1000;
  const std::vector<ClumpMember> pair = {{Vec3(0, 0, 0), big_r, rho}, {Vec3(d, 0, 0), big_r, rho}};
  const auto p = clump_mass_properties(pair);
  const double v_lens = kPi * (4 * big_r + d) * (2 * big_r - d) * (2 * big_r - d) / 12;
  const double v_union = 2 * 4.0 / 3.0 * kPi * big_r * big_r * big_r - v_lens;
  EXPECT_TRUE(p.overlaps);
  EXPECT_TRUE(p.exact);
  EXPECT_NEAR(p.volume, v_union, 1e-12 * v_union);
  EXPECT_NEAR(p.mass, rho * v_union, 1e-12 * rho * v_union);
  EXPECT_NEAR(p.mass, 7068.58, 0.01);
  EXPECT_NEAR((p.center_of_mass - Vec3(0.5, 0, 0)).norm(), 0.0, 1e-14);

  // Inertia against an axisymmetric midpoint integration (near exact) ...
  const Estimate ref = axisymmetric_pair(big_r, big_r, d, rho, rho);
  EXPECT_NEAR(ref.volume, v_union, 1e-9 * v_union);
  EXPECT_LE(inertia_error(p.inertia, ref.inertia), 1e-9);
  // ... and against the voxel route at the fallback's resolution (min radius / 40).
  const auto vox = detail::clump_mass_properties_voxel(pair, big_r / 40);
  EXPECT_FALSE(vox.exact);
  EXPECT_TRUE(vox.overlaps);
  EXPECT_NEAR(vox.mass, p.mass, 1e-3 * p.mass);
  EXPECT_LE(inertia_error(vox.inertia, p.inertia), 1e-3);
  EXPECT_LE((vox.center_of_mass - p.center_of_mass).norm(), 1e-3 * big_r);
  expect_frame_consistent(pair, p);
}

TEST(ClumpMassOverlap, UnequalSpheresAndDensities) {
  // Lens of radii ra, rb at distance d:
  //   V = pi (ra + rb - d)^2 (d^2 + 2 d rb - 3 rb^2 + 2 d ra + 6 ra rb - 3 ra^2) / (12 d).
  const double ra = 1.0, rb = 0.6, d = 1.2;
  const double v_lens =
      kPi * (ra + rb - d) * (ra + rb - d) *
      (d * d + 2 * d * rb - 3 * rb * rb + 2 * d * ra + 6 * ra * rb - 3 * ra * ra) / (12 * d);
  const double v_union = 4.0 / 3.0 * kPi * (ra * ra * ra + rb * rb * rb) - v_lens;
  for (const auto& [rho_a, rho_b] :
       {std::pair{2000.0, 2000.0}, std::pair{1000.0, 3000.0}, std::pair{3000.0, 1000.0}}) {
    const std::vector<ClumpMember> pair = {{Vec3::Zero(), ra, rho_a}, {Vec3(d, 0, 0), rb, rho_b}};
    const auto p = clump_mass_properties(pair);
    EXPECT_TRUE(p.exact);
    EXPECT_NEAR(p.volume, v_union, 1e-12 * v_union);
    // The overlap keeps the density of member 0.
    const double mass =
        rho_a * 4.0 / 3.0 * kPi * ra * ra * ra + rho_b * (4.0 / 3.0 * kPi * rb * rb * rb - v_lens);
    EXPECT_NEAR(p.mass, mass, 1e-12 * mass);
    const Estimate ref = axisymmetric_pair(ra, rb, d, rho_a, rho_b);
    EXPECT_NEAR(ref.mass, mass, 1e-9 * mass);
    EXPECT_LE((p.center_of_mass - ref.center).norm(), 1e-9 * ra);
    EXPECT_LE(inertia_error(p.inertia, ref.inertia), 1e-9) << rho_a << " " << rho_b;
    // The voxel route gives the overlap to the same member.
    const auto vox = detail::clump_mass_properties_voxel(pair, rb / 40);
    EXPECT_NEAR(vox.mass, p.mass, 2e-3 * p.mass);
    EXPECT_LE(inertia_error(vox.inertia, p.inertia), 2e-3);
  }
}

TEST(ClumpMassOverlap, SphereInsideAnotherAndDuplicates) {
  const double r = 0.5, rho = 2650;
  const Vec3 c(0.3, 0.2, 0.1);
  const double m_big = sphere_mass(r, rho);
  // A small member inside: the union is the big sphere.
  const std::vector<ClumpMember> inner = {{c, r, rho}, {c + 0.2 * kTilted, 0.25, rho}};
  const auto p = clump_mass_properties(inner);
  EXPECT_TRUE(p.overlaps);
  EXPECT_TRUE(p.exact);
  EXPECT_NEAR(p.mass, m_big, 1e-12 * m_big);
  EXPECT_LE((p.center_of_mass - c).norm(), 1e-12 * r);
  for (int k = 0; k < 3; ++k)
    EXPECT_NEAR(p.principal_inertia[k], 0.4 * m_big * r * r, 1e-12 * m_big * r * r);
  expect_frame_consistent(inner, p);
  // The same sphere twice: counted once.
  const std::vector<ClumpMember> twice = {{c, r, rho}, {c, r, rho}};
  const auto q = clump_mass_properties(twice);
  EXPECT_NEAR(q.mass, m_big, 1e-12 * m_big);
  EXPECT_NEAR(q.volume, 4.0 / 3.0 * kPi * r * r * r, 1e-15);
}

TEST(ClumpMassAsymmetric, PrincipalFrameMapsOffsetsBack) {
  // Three radii, not collinear; pairs 0-1 and 1-2 overlap, 0-2 do not.
  const std::vector<ClumpMember> members = {{Vec3(0.010, 0.020, -0.005), 0.0030, 2650},
                                            {Vec3(0.014, 0.021, -0.004), 0.0020, 2650},
                                            {Vec3(0.015, 0.024, -0.001), 0.0012, 2650}};
  const auto p = clump_mass_properties(members);
  EXPECT_TRUE(p.overlaps);
  EXPECT_TRUE(p.exact);
  EXPECT_LT(p.principal_inertia[0], p.principal_inertia[1]);
  EXPECT_LT(p.principal_inertia[1], p.principal_inertia[2]);
  expect_frame_consistent(members, p);
  // Against the independent row integration.
  const Estimate e = row_estimate(members, 800);
  EXPECT_NEAR(p.mass, e.mass, 1e-4 * p.mass);
  EXPECT_LE((p.center_of_mass - e.center).norm(), 1e-4 * 0.003);
  EXPECT_LE(inertia_error(e.inertia, p.inertia), 1e-4);
}

TEST(ClumpMassTriple, PairwiseOverlapsWithoutCommonRegionStayExact) {
  // Equilateral triangle of side s: every pair overlaps for s < 2r; the three share a region
  // only when the circumradius s / sqrt(3) is below r, i.e. s < sqrt(3) r = 1.7321 r.
  const double r = 1.0, rho = 1000;
  for (double s : {1.8, 1.733}) {
    std::vector<ClumpMember> tri;
    for (int k = 0; k < 3; ++k) {
      const double a = 2 * kPi * k / 3;
      tri.push_back({(s * r / std::sqrt(3.0)) * Vec3(std::cos(a), std::sin(a), 0.2), r, rho});
    }
    const auto p = clump_mass_properties(tri);
    EXPECT_TRUE(p.overlaps);
    EXPECT_TRUE(p.exact) << s;
    expect_frame_consistent(tri, p);
    const auto vox = detail::clump_mass_properties_voxel(tri, r / 40);
    EXPECT_NEAR(vox.mass, p.mass, 1e-3 * p.mass) << s;
    EXPECT_LE(inertia_error(vox.inertia, p.inertia), 1e-3) << s;
    const Estimate e = row_estimate(tri, 800);
    EXPECT_NEAR(e.mass, p.mass, 1e-4 * p.mass) << s;
    EXPECT_LE(inertia_error(e.inertia, p.inertia), 1e-4) << s;
  }
  // A chain whose ends do not meet is exact too.
  const std::vector<ClumpMember> chain = {
      {Vec3(0, 0, 0), r, rho}, {Vec3(1.5, 0, 0), r, rho}, {Vec3(3.0, 0.1, 0), r, rho}};
  EXPECT_TRUE(clump_mass_properties(chain).exact);
}

TEST(ClumpMassTriple, CommonRegionFallsBackToVoxels) {
  const double r = 1.0, rho = 1000;
  for (double s : {1.731, 1.6, 1.2}) {
    std::vector<ClumpMember> tri;
    for (int k = 0; k < 3; ++k) {
      const double a = 2 * kPi * k / 3;
      tri.push_back({(s * r / std::sqrt(3.0)) * Vec3(std::cos(a), std::sin(a), 0.2), r, rho});
    }
    const auto p = clump_mass_properties(tri);
    EXPECT_TRUE(p.overlaps);
    EXPECT_FALSE(p.exact) << s;
    expect_frame_consistent(tri, p);
    const Estimate e = row_estimate(tri, 800);
    EXPECT_NEAR(p.volume, e.volume, 1e-2 * e.volume) << s;
    EXPECT_NEAR(p.mass, e.mass, 1e-2 * e.mass) << s;
    EXPECT_LE((p.center_of_mass - e.center).norm(), 1e-2 * r) << s;
    EXPECT_LE(inertia_error(p.inertia, e.inertia), 1e-2) << s;
  }
  // Just inside and just outside the triple threshold the two routes give nearly the same
  // clump (the geometry moves by 0.002 r).
  auto triangle = [&](double s) {
    std::vector<ClumpMember> tri;
    for (int k = 0; k < 3; ++k) {
      const double a = 2 * kPi * k / 3;
      tri.push_back({(s * r / std::sqrt(3.0)) * Vec3(std::cos(a), std::sin(a), 0), r, rho});
    }
    return tri;
  };
  const auto in = clump_mass_properties(triangle(1.731));
  const auto out = clump_mass_properties(triangle(1.733));
  EXPECT_FALSE(in.exact);
  EXPECT_TRUE(out.exact);
  EXPECT_NEAR(in.mass, out.mass, 2e-3 * out.mass);
  EXPECT_LE(inertia_error(in.inertia, out.inertia), 3e-3);
}

TEST(ClumpMassInput, BadInputThrows) {
  const Vec3 o = Vec3::Zero();
  EXPECT_THROW(clump_mass_properties({}), std::invalid_argument);
  EXPECT_THROW(clump_mass_properties({{o, 0.0, 1000}}), std::invalid_argument);
  EXPECT_THROW(clump_mass_properties({{o, 1.0, 1000}, {o, -1.0, 1000}}), std::invalid_argument);
  EXPECT_THROW(clump_mass_properties({{o, 1.0, 0.0}}), std::invalid_argument);
  EXPECT_THROW(clump_mass_properties({{o, 1.0, -5.0}}), std::invalid_argument);
  EXPECT_THROW(clump_mass_properties({{o, std::nan(""), 1000}}), std::invalid_argument);
  EXPECT_THROW(clump_mass_properties({{Vec3(std::nan(""), 0, 0), 1.0, 1000}}),
               std::invalid_argument);
  EXPECT_THROW(detail::clump_mass_properties_voxel({{o, 1.0, 1000}}, 0.0), std::invalid_argument);
  EXPECT_THROW(detail::clump_mass_properties_voxel({{o, 1.0, 1000}}, 1e-9), std::invalid_argument);
  try {
    clump_mass_properties({{o, 1.0, 1000}, {o, -1.0, 1000}});
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("member 1"), std::string::npos) << what;
    EXPECT_NE(what.find("radius"), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  }
}
