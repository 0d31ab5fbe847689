// Verification of the unit-cell finite elements against closed forms: one-element uniaxial
// yield (von Mises 40 MPa, Rankine cut-off 4 MPa, linear softening), the constant-strain patch
// test on an unstructured tet10 mesh, a cylinder between two rigid plates (EA/L), and the limit
// load of the bridge in tension (sigma_t pi a^2).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "unitcell/fe_model.hpp"
#include "unitcell/load_cases.hpp"
#include "unitcell/mesh.hpp"

using namespace micpdem::unitcell;
using micpdem::Vec3;

namespace {

// One tet10 with edge length l, straight edges: corners (0,0,0), (l,0,0), (0,l,0), (0,0,l).
Mesh one_element(double l) {
  Mesh m;
  const Vec3 c[4] = {{0, 0, 0}, {l, 0, 0}, {0, l, 0}, {0, 0, l}};
  const int edge[6][2] = {{0, 1}, {1, 2}, {2, 0}, {3, 0}, {3, 2}, {3, 1}};
  for (const Vec3& x : c) m.nodes.push_back(x);
  for (const auto& e : edge) m.nodes.push_back(0.5 * (c[e[0]] + c[e[1]]));
  m.elements.push_back({0, 1, 2, 3, 4, 5, 6, 7, 8, 9});
  m.region.push_back(0);
  return m;
}

// Uniaxial stress sigma_zz on one element: u_z = eps z prescribed at every node, lateral motion
// free apart from the rigid-body pins. By virtual work with the field z, the stress is
// sum_a F_z,a z_a / V (V = l^3 / 6).
std::vector<double> uniaxial_stress(const MaterialParameters& m,
                                    const std::vector<double>& strains) {
  const double l = 1e-3;
  const Mesh mesh = one_element(l);
  FeModel model(mesh, {m});
  model.set_tolerance(1e-12);
  std::vector<int> top;
  for (int n = 0; n < 10; ++n) {
    if (mesh.nodes[n].z() > 0) top.push_back(n);
  }
  std::vector<double> out;
  for (double eps : strains) {
    for (int n = 0; n < 10; ++n) model.set_node_target(n, 2, eps * mesh.nodes[n].z());
    model.set_node_target(0, 0, 0.0);
    model.set_node_target(0, 1, 0.0);
    model.set_node_target(1, 1, 0.0);
    EXPECT_TRUE(model.solve()) << "at strain " << eps;
    double work = 0;
    for (int n : top) work += model.nodal_reaction_sum({n}, 2) * mesh.nodes[n].z();
    out.push_back(work / (l * l * l / 6.0));
  }
  return out;
}

}  // namespace

TEST(UnitCellVerification, OneElementVonMisesYieldsAt40MPa) {
  MaterialParameters j2{MaterialModel::kJ2, 60e9, 0.3, 40e6, 4e6, 0, false};
  const double ey = 40e6 / 60e9;
  const auto s = uniaxial_stress(j2, {0.5 * ey, 1.5 * ey, 3 * ey, -2 * ey});
  EXPECT_NEAR(s[0], 0.5 * 40e6, 1e-6 * 40e6);  // elastic: E eps
  EXPECT_NEAR(s[1], 40e6, 1e-6 * 40e6);
  EXPECT_NEAR(s[2], 40e6, 1e-6 * 40e6);
  EXPECT_NEAR(s[3], -40e6, 1e-6 * 40e6);  // reversed to compression: yields at -40 MPa again
}

TEST(UnitCellVerification, OneElementTensionCutOffAt4MPaAndCompressionAt40MPa) {
  MaterialParameters c{MaterialModel::kJ2Rankine, 60e9, 0.3, 40e6, 4e6, 0, false};
  const double et = 4e6 / 60e9, ec = 40e6 / 60e9;
  EXPECT_NEAR(uniaxial_stress(c, {0.5 * et})[0], 2e6, 1e-6 * 4e6);
  EXPECT_NEAR(uniaxial_stress(c, {2 * et})[0], 4e6, 1e-6 * 4e6);
  EXPECT_NEAR(uniaxial_stress(c, {-2 * ec})[0], -40e6, 1e-6 * 40e6);
}

TEST(UnitCellVerification, OneElementLinearTensionSoftening) {
  // sigma = sigma_t (1 - kappa / kappa_u), kappa = eps - sigma / E: closed form in eps.
  // Implicit (backward-Euler) softening.
  MaterialParameters c{MaterialModel::kJ2Rankine, 60e9, 0.3, 40e6, 4e6, 0.35e-3, true};
  c.explicit_softening = false;
  const double e = 60e9, st = 4e6, ku = 0.35e-3 - st / e;
  auto closed_form = [&](double eps) { return st * (1 - eps / ku) / (1 - st / (e * ku)); };
  const std::vector<double> strains = {0.5e-4, 1.0e-4, 1.5e-4, 2.0e-4, 2.5e-4, 2.75e-4};
  const auto s = uniaxial_stress(c, strains);
  for (std::size_t i = 1; i < strains.size(); ++i) {
    EXPECT_NEAR(s[i], closed_form(strains[i]), 1e-6 * st) << "at strain " << strains[i];
  }
}

TEST(UnitCellVerification, OneElementExplicitSofteningLagsOneIncrementAndConverges) {
  // Explicit softening: in each increment the strength is that of the committed softening
  // variable, sigma_{n+1} = sigma_t (1 - kappa_n / kappa_u) with kappa_n = eps_n - sigma_n / E,
  // and with finer increments the curve tends to the implicit closed form.
  MaterialParameters c{MaterialModel::kJ2Rankine, 60e9, 0.3, 40e6, 4e6, 0.35e-3, true};
  ASSERT_TRUE(c.explicit_softening);  // the default
  const double e = 60e9, st = 4e6, ku = 0.35e-3 - st / e;
  auto closed_form = [&](double eps) { return st * (1 - eps / ku) / (1 - st / (e * ku)); };
  for (int increments : {10, 200}) {
    std::vector<double> strains;
    for (int i = 1; i <= increments; ++i) strains.push_back(2.75e-4 * i / increments);
    const auto s = uniaxial_stress(c, strains);
    double worst = 0;
    for (std::size_t i = 1; i < strains.size(); ++i) {
      const double kappa_before = std::max(0.0, strains[i - 1] - s[i - 1] / e);
      const double frozen = st * std::max(0.0, 1 - kappa_before / ku);
      if (strains[i] * e > frozen) {  // on the cut-off in this increment
        EXPECT_NEAR(s[i], frozen, 1e-6 * st) << "at strain " << strains[i];
        if (strains[i] * e > st) worst = std::max(worst, std::abs(s[i] - closed_form(strains[i])));
      }
    }
    // The lag is first order in the increment: 10 increments err by a few per cent of sigma_t,
    // 200 by well below one per cent.
    EXPECT_LT(worst, (increments == 10 ? 0.2 : 0.01) * st) << increments << " increments";
    std::printf("explicit softening, %d increments: largest deviation %.3g of sigma_t\n",
                increments, worst / st);
  }
}

TEST(UnitCellVerification, PatchTestOnUnstructuredTet10Mesh) {
  // A linear displacement field on the boundary of an unstructured mesh is reproduced exactly
  // inside (constant strain).
  const Mesh mesh = mesh_box(1e-3, 1e-3, 2e-3, 0.45e-3);
  ASSERT_GT(mesh.min_jacobian_ratio, 0.0);
  FeModel model(mesh, {{MaterialModel::kElastic, 60e9, 0.3}});
  model.set_tolerance(1e-12);
  auto field = [](const Vec3& x) {
    return Vec3(1e-6 * x.x() + 2e-6 * x.y() - 1e-6 * x.z(), -3e-6 * x.x() + 0.5e-6 * x.z(),
                4e-6 * x.z() + 1e-6 * x.y());
  };
  std::vector<int> interior;
  for (std::size_t n = 0; n < mesh.nodes.size(); ++n) {
    const Vec3& x = mesh.nodes[n];
    const bool boundary = x.x() < 1e-12 || x.y() < 1e-12 || x.z() < 1e-12 || x.x() > 1e-3 - 1e-12 ||
                          x.y() > 1e-3 - 1e-12 || x.z() > 2e-3 - 1e-12;
    if (!boundary) {
      interior.push_back(static_cast<int>(n));
      continue;
    }
    const Vec3 u = field(x);
    for (int c = 0; c < 3; ++c) model.set_node_target(static_cast<int>(n), c, u[c]);
  }
  ASSERT_FALSE(interior.empty());
  ASSERT_TRUE(model.solve());
  double worst = 0;
  for (int n : interior) {
    worst = std::max(worst, (model.node_displacement(n) - field(mesh.nodes[n])).norm());
  }
  EXPECT_LT(worst, 1e-10 * 4e-9);
}

TEST(UnitCellVerification, CylinderBetweenTwoRigidPlatesIsEAOverL) {
  // nu = 0: the rigid plates do not constrain a lateral contraction, so k = E pi r^2 / L; the
  // curved boundary of tet10 carries the circle to ~1e-4.
  const double r = 1e-3, l = 4e-3, e = 60e9;
  const Mesh mesh = mesh_cylinder(r, l, 0.6e-3);
  FeModel model(mesh, {{MaterialModel::kElastic, e, 0.0}});
  std::vector<int> bottom, top;
  for (std::size_t n = 0; n < mesh.nodes.size(); ++n) {
    if (mesh.nodes[n].z() < 1e-12) bottom.push_back(static_cast<int>(n));
    if (mesh.nodes[n].z() > l - 1e-12) top.push_back(static_cast<int>(n));
  }
  model.add_rigid_body(bottom, Vec3::Zero());
  const int plate = model.add_rigid_body(top, Vec3(0, 0, l));
  model.set_rigid_dof_target(plate, 2, 1e-7);
  ASSERT_TRUE(model.solve());
  const double k = model.rigid_body_reaction(plate)[2] / 1e-7;
  EXPECT_NEAR(k, e * M_PI * r * r / l, 5e-4 * e * M_PI * r * r / l);
  // Tension and compression give the same stiffness; a rigid plate rotation gives the bending
  // stiffness of the beam between clamped ends, E I / L for pure rotation of one end... here only
  // checked for equal and opposite reactions at the two plates (equilibrium).
  EXPECT_NEAR(model.rigid_body_reaction(0)[2], -model.rigid_body_reaction(plate)[2],
              1e-9 * k * 1e-7);
}

TEST(UnitCellVerification, TensionPlateauOfTheBridgeIsTheLimitLoad) {
  // Rankine cut-off without softening: the plateau is sigma_t pi a^2 (plus a little from the
  // lateral constraint of the thin layer; unitcell-notes measured +0.6 %).
  CellGeometry g{1e-3, 0.02, 0.6};
  const UnitCell cell = make_unit_cell(g, MeshSizes{0.5, 0.004, 2.0, 0.15, 1.0}, 0.3);
  MaterialParameters grain{MaterialModel::kElastic, 70e9, 0.3};
  MaterialParameters cement{MaterialModel::kJ2Rankine, 60e9, 0.3, 40e6, 4e6, 0, false};
  LoadCaseOptions o;
  o.steps = 6;
  o.final_multiple = 2.5;
  const LoadCaseResult r = run_load_case(cell, {grain, grain, cement}, LoadCase::kTension, o);
  ASSERT_TRUE(r.reached_end);
  const double limit = 4e6 * M_PI * 0.6e-3 * 0.6e-3;
  EXPECT_GT(r.peak, limit);
  EXPECT_LT(r.peak, 1.02 * limit);
  // A plateau: the last increment's slope is a tiny fraction of k, so the peak counts as found.
  EXPECT_LT(std::abs(r.end_tangent_ratio), kPlateauTangentRatio);
  EXPECT_TRUE(r.peak_found);
  // The same bridge stopped on the elastic branch has no peak: the flag is not always set.
  LoadCaseOptions elastic = o;
  elastic.final_multiple = 0.3;
  const LoadCaseResult e = run_load_case(cell, {grain, grain, cement}, LoadCase::kTension, elastic);
  EXPECT_GT(e.end_tangent_ratio, 0.9);
  EXPECT_FALSE(e.peak_found);
}
