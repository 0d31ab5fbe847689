// Verification of the unit-cell finite elements against closed forms: one-element uniaxial
// yield (von Mises 40 MPa, Rankine cut-off 4 MPa, linear softening), the constant-strain patch
// test on an unstructured tet10 mesh, a cylinder between two rigid plates (EA/L), and the limit
// load of the bridge in tension (sigma_t pi a^2).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>

#include "unitcell/config.hpp"
#include "unitcell/fe_model.hpp"
#include "unitcell/load_cases.hpp"
#include "unitcell/mesh.hpp"
#include "unitcell_test_meshes.hpp"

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
  // The trace seam: one line per accepted increment, handed to the caller (nothing printed).
  std::vector<std::string> trace;
  elastic.trace = [&trace](const std::string& line) { trace.push_back(line); };
  const LoadCaseResult e = run_load_case(cell, {grain, grain, cement}, LoadCase::kTension, elastic);
  EXPECT_GT(e.end_tangent_ratio, 0.9);
  EXPECT_FALSE(e.peak_found);
  ASSERT_GE(trace.size(), e.curve.size() - 2);
  for (const std::string& line : trace) EXPECT_EQ(line.rfind("unitcell trace: a/R 0.600 ", 0), 0u) << line;
}

namespace {

// A column of nz cubes of side c along z (one cube in cross-section), each cut into the six
// tetrahedra of Kuhn's triangulation, straight-edged tet10; the cube `soft_layer` is region 2,
// the others region 0.
Mesh column_mesh(double c, int nz, int soft_layer) {
  return test_meshes::prism_bar(c, c, nz,
                                [soft_layer](int layer) { return layer == soft_layer ? 2 : 0; });
}

// The bar of the softening tests: 19 elastic cubes in series with one softening cube (nu = 0:
// uniaxial stress, uniform in each cube), fixed at z = 0 and pulled at z = L through a rigid
// plate; the crack band regularised to half the strain of the law.
struct SofteningBar {
  static constexpr double c = 1e-4, e = 60e9, st = 4e6;
  static constexpr int nz = 20;
  const double l = nz * c, area = c * c, ft = st * area, u_peak = st / e * l;
  const double h = std::cbrt(6.0 * std::sqrt(2.0) * c * c * c / 6.0);  // the model's element size
  const Mesh mesh = column_mesh(c, nz, nz / 2);
  double kappa_u = 0;
  std::unique_ptr<FeModel> model;
  int plate = -1;

  explicit SofteningBar(bool consistent_tangent) {
    MaterialParameters elastic{MaterialModel::kElastic, e, 0.0};
    MaterialParameters soft{MaterialModel::kJ2Rankine, e, 0.0, 40e6, st, 3e-4, true};
    soft.explicit_softening = false;
    soft.consistent_softening_tangent = consistent_tangent;
    soft.softening_reference_length = 0.5 * h;  // regularised: half the strain of the law
    kappa_u = crack_band_material(soft, h).tensile_ultimate_strain - st / e;
    model =
        std::make_unique<FeModel>(mesh, std::vector<MaterialParameters>{elastic, elastic, soft});
    model->set_tolerance(1e-10);
    std::vector<int> top;
    for (std::size_t n = 0; n < mesh.nodes.size(); ++n) {
      if (mesh.nodes[n].z() < 1e-12 * c) {
        for (int k = 0; k < 3; ++k) model->set_node_target(static_cast<int>(n), k, 0.0);
      }
      if (mesh.nodes[n].z() > l * (1 - 1e-12)) top.push_back(static_cast<int>(n));
    }
    plate = model->add_rigid_body(top, Vec3(0, 0, l));
  }
};

}  // namespace

TEST(UnitCellVerification, CrackBandRescalesTheSofteningStrainByTheElementSize) {
  MaterialParameters m{MaterialModel::kJ2Rankine, 60e9, 0.3, 40e6, 4e6, 0.35e-3, true};
  m.softening_reference_length = 2e-5;
  const double yield = 4e6 / 60e9;
  EXPECT_NEAR(crack_band_material(m, 1e-5).tensile_ultimate_strain - yield, 2.0 * (0.35e-3 - yield),
              1e-18);
  EXPECT_NEAR(crack_band_material(m, 4e-5).tensile_ultimate_strain - yield, 0.5 * (0.35e-3 - yield),
              1e-18);
  // Far larger than the band: the softening strain floored at the yield strain (no snap-back
  // inside a Gauss point).
  EXPECT_NEAR(crack_band_material(m, 1.0).tensile_ultimate_strain, 2.0 * yield, 1e-18);
  m.softening_reference_length = 0;  // unregularised: the strain law as given
  EXPECT_EQ(crack_band_material(m, 1e-5).tensile_ultimate_strain, 0.35e-3);
}

namespace {

void expect_snap_back_of_a_softening_layer(bool consistent_tangent) {
  // A bar of 19 elastic cubes in series with one softening cube (nu = 0: uniaxial stress, uniform
  // in each cube). Past the peak F_t = sigma_t A the softening cube's plastic strain is
  // kappa = kappa_u (1 - F/F_t), so the end displacement is u = F L / (E A) + c kappa_u (1 -
  // F/F_t): it decreases as F falls (a snap-back) because L sigma_t / E > c kappa_u. Displacement
  // control cannot pass the peak; dissipation control must trace this line, with the dissipation
  // equal to the sum of F_(n+1)/A dkappa_n c A (backward Euler).
  // The held-strength tangent breaks down here: the whole response is one uniformly softening
  // layer, whose stiffness along the bar it sets to zero. Dissipation control then starts again
  // with the consistent tangent (FeModel::solve_dissipation_controlled); both ways must give the
  // closed form.
  SofteningBar bar(consistent_tangent);
  FeModel& model = *bar.model;
  const int plate = bar.plate;
  const double c = bar.c, e = bar.e, st = bar.st, l = bar.l, area = bar.area, ft = bar.ft;
  const double kappa_u = bar.kappa_u, u_peak = bar.u_peak;
  ASSERT_NEAR(kappa_u, 0.5 * (3e-4 - st / e), 1e-15);
  ASSERT_GT(l * st / e, c * kappa_u);  // the line snaps back
  model.set_rigid_dof_target(plate, 2, 0.99 * u_peak);
  ASSERT_TRUE(model.solve());
  EXPECT_NEAR(model.rigid_body_reaction(plate)[2], 0.99 * ft, 1e-8 * ft);
  EXPECT_EQ(model.dissipated_energy(), 0.0);
  const double total = 0.5 * st * kappa_u * c * area;  // fracture energy of the cube
  double kappa_previous = 0, expected_dissipation = 0, u_previous = 0.99 * u_peak;
  double predictor = 0.02;  // x the last increment (0 to 0.99 u_peak): over the peak
  int snap_back_steps = 0;
  double increment = total / 16, requested = 0;
  for (int step = 0; step < 60; ++step) {
    // As run_load_case: an increment that asks for more than the crack has left is halved.
    int halvings = 0;
    while (!model.solve_dissipation_controlled(plate, 2, increment, predictor)) {
      ASSERT_LT(++halvings, 6) << "step " << step;
      increment *= 0.5;
      predictor *= 0.5;
    }
    const double f = model.rigid_body_reaction(plate)[2];
    const double u = model.rigid_body_displacement(plate)[2];
    const double kappa = kappa_u * (1 - f / ft);
    EXPECT_NEAR(u, f * l / (e * area) + c * kappa, 1e-7 * u_peak) << "step " << step;
    expected_dissipation += f / area * (kappa - kappa_previous) * c * area;
    // The sum of the increments against the closed form: within 1e-5 of the fracture energy
    // (3e-6 measured; each increment meets its dissipation to 1e-6 of itself).
    requested += increment;
    EXPECT_NEAR(model.dissipated_energy(), requested, 1e-6 * requested) << "step " << step;
    EXPECT_NEAR(model.dissipated_energy(), expected_dissipation, 1e-5 * total) << "step " << step;
    if (u < u_previous) ++snap_back_steps;
    predictor = 1.0;  // the same dissipation as the last increment
    kappa_previous = kappa;
    u_previous = u;
    if (f < 0.1 * ft) break;
  }
  EXPECT_LT(model.rigid_body_reaction(plate)[2], 0.1 * ft);
  EXPECT_GE(snap_back_steps, 10);
  // Below 10 % of the force, 1 % of the fracture energy is left; the backward-Euler sum lies below
  // the integral by about half an increment's share (1/32).
  EXPECT_LT(model.dissipated_energy(), total);
  EXPECT_GT(model.dissipated_energy(), 0.92 * total);
}

}  // namespace

TEST(UnitCellVerification, DissipationControlFollowsTheSnapBackOfASofteningLayer) {
  expect_snap_back_of_a_softening_layer(true);
}

TEST(UnitCellVerification, DissipationControlWithTheHeldTangentFallsBackToTheConsistentOne) {
  expect_snap_back_of_a_softening_layer(false);
}

// run_load_case takes back an increment that changed the force too much by restoring the snapshot
// taken before it, and retries with half the dissipation: the restored model must be the committed
// state it was taken from, so that a retry gives the same bits as a first try from there would.
TEST(UnitCellVerification, RestoredSnapshotRepeatsTheSameSofteningPathBitForBit) {
  SofteningBar bar(false);
  FeModel& model = *bar.model;
  const int plate = bar.plate;
  // The start of the snap-back test above, to the bit: with the target written 0.99 * st / e * l
  // (one rounding apart) the first increment failed at every halving. The uniformly softening bar
  // has a singular held-strength tangent (see above), and round-off decides how Newton ends there.
  model.set_rigid_dof_target(plate, 2, 0.99 * bar.u_peak);
  ASSERT_TRUE(model.solve());
  const double fracture_energy = 0.5 * bar.st * bar.kappa_u * bar.c * bar.c * bar.c;
  // As run_load_case: an increment that fails is halved (deterministic, so both paths below
  // halve alike).
  double increment = fracture_energy / 16, predictor = 0.02;
  auto step = [&]() {
    for (int halvings = 0; !model.solve_dissipation_controlled(plate, 2, increment, predictor);
         ++halvings) {
      if (halvings == 6) return false;
      increment *= 0.5;
      predictor *= 0.5;
    }
    predictor = 1.0;
    return true;
  };
  // Two softening increments, so that the snapshot holds plastic history and a last increment.
  for (int k = 0; k < 2; ++k) ASSERT_TRUE(step());
  const FeModel::Snapshot saved = model.snapshot();
  const auto reaction_saved = model.rigid_body_reaction(plate);
  const auto displacement_saved = model.rigid_body_displacement(plate);
  const double dissipated_saved = model.dissipated_energy();
  ASSERT_GT(dissipated_saved, 0.0);
  const double increment_saved = increment;
  auto advance = [&]() {
    increment = increment_saved;
    predictor = 1.0;
    std::vector<double> path;
    for (int k = 0; k < 3; ++k) {
      EXPECT_TRUE(step());
      path.push_back(model.rigid_body_reaction(plate)[2]);
      path.push_back(model.rigid_body_displacement(plate)[2]);
      path.push_back(model.dissipated_energy());
    }
    return path;
  };
  const std::vector<double> first = advance();
  // A failed attempt in between (a dissipation increment far beyond what the crack has left)
  // leaves its trial state behind; restore must not see it.
  EXPECT_FALSE(model.solve_dissipation_controlled(plate, 2, 100 * fracture_energy, 1.0, 3));
  model.restore(saved);
  EXPECT_EQ(model.rigid_body_reaction(plate), reaction_saved);
  EXPECT_EQ(model.rigid_body_displacement(plate), displacement_saved);
  EXPECT_EQ(model.dissipated_energy(), dissipated_saved);
  const std::vector<double> second = advance();
  ASSERT_EQ(first.size(), second.size());
  for (std::size_t i = 0; i < first.size(); ++i) EXPECT_EQ(first[i], second[i]) << i;
  EXPECT_LT(first[first.size() - 3], reaction_saved[2]);  // the path went on down the softening
}

TEST(UnitCellVerification, ShearWithTensionSofteningPeaksAndFallsAtZeroNormalForce) {
  // With the cut-off alone a cracked bridge keeps carrying shear on compression struts; with the
  // tensile strength softening to zero a fully cracked section carries nothing at F_n = 0, so the
  // shear curve must peak and fall (past a snap-back: dissipation control), the normal force held
  // at zero all along. The peak lies below the cut-off curve's force at the same displacement.
  CellGeometry g{1e-3, 0.02, 0.6};
  const UnitCell cell = make_unit_cell(g, MeshSizes{0.5, 0.004, 2.0, 0.15, 1.0}, 0.6);
  MaterialParameters grain{MaterialModel::kElastic, 70e9, 0.3};
  MaterialParameters cement{MaterialModel::kJ2Rankine, 60e9, 0.3, 40e6, 4e6, 0.35e-3, true};
  cement.explicit_softening = false;
  cement.softening_reference_length = g.grain_radius;
  LoadCaseOptions o;
  o.steps = 8;
  o.final_multiple = 3;
  const LoadCaseResult r = run_load_case(cell, {grain, grain, cement}, LoadCase::kShear, o);
  ASSERT_TRUE(r.reached_end);
  EXPECT_TRUE(r.dissipation_controlled);
  EXPECT_TRUE(r.peak_found);
  EXPECT_LT(std::abs(r.curve.back().force), o.stop_fraction * r.peak);
  EXPECT_GT(r.dissipated_energy, 0.0);
  double largest_normal = 0;
  for (const CurvePoint& p : r.curve)
    largest_normal = std::max(largest_normal, std::abs(p.normal_force));
  EXPECT_LT(largest_normal, 1e-6 * r.peak);
  MaterialParameters cut_off = cement;
  cut_off.tension_softening = false;
  LoadCaseOptions to_peak = o;
  to_peak.final_multiple =  // ends at the softening curve's peak displacement
      r.peak_displacement * r.stiffness / strength_estimate(LoadCase::kShear, g, cement);
  const LoadCaseResult p = run_load_case(cell, {grain, grain, cut_off}, LoadCase::kShear, to_peak);
  ASSERT_TRUE(p.reached_end);
  EXPECT_LT(r.peak, p.curve.back().force);
}

// The default example softens (implicit gradient); unitcell_cutoff.toml is the same cell with the
// perfectly plastic tension cut-off.
TEST(UnitCellVerification, CutOffExampleDiffersFromTheDefaultOnlyInTheTensionLaw) {
  const std::string dir = std::string(MICPDEM_SOURCE_DIR) + "/examples/11_unitcell/";
  const UnitCellConfig soft = load_unit_cell_config(dir + "unitcell.toml");
  const UnitCellConfig cut_off = load_unit_cell_config(dir + "unitcell_cutoff.toml");
  EXPECT_TRUE(soft.cement.tension_softening);
  EXPECT_FALSE(cut_off.cement.tension_softening);
  EXPECT_FALSE(soft.cement.explicit_softening);
  // Regularised by the implicit gradient, not the crack band (docs/unitcell.md).
  EXPECT_EQ(soft.cement.softening_reference_length, 0.0);
  EXPECT_DOUBLE_EQ(soft.cement.nonlocal_length, kDefaultGradientLengthRatio * soft.grain_radius);
  EXPECT_EQ(soft.cement.nonlocal_weight, 2.0);
  // The table needs the peak only: the curves end at 90 % of it (docs/unitcell.md, Results).
  EXPECT_EQ(soft.load.stop_fraction, 0.9);
  EXPECT_EQ(soft.levels, cut_off.levels);
  EXPECT_EQ(soft.mesh.size_max, cut_off.mesh.size_max);
  EXPECT_EQ(soft.mesh.bridge_size_ratio, cut_off.mesh.bridge_size_ratio);
  EXPECT_EQ(soft.load.steps, cut_off.load.steps);
}

namespace {
// Longest corner-to-corner edge over the cement elements, in units of R.
double longest_cement_edge(const Mesh& mesh, double grain_radius) {
  double longest = 0;
  for (std::size_t e = 0; e < mesh.elements.size(); ++e) {
    if (mesh.region[e] != kCement) continue;
    for (int i = 0; i < 4; ++i) {
      for (int j = i + 1; j < 4; ++j) {
        const Vec3 d = mesh.nodes[mesh.elements[e][i]] - mesh.nodes[mesh.elements[e][j]];
        longest = std::max(longest, d.norm() / grain_radius);
      }
    }
  }
  return longest;
}
}  // namespace

// bridge_size_ratio: a thin bridge (0.2 R) is meshed at 0.2 a throughout instead of up to the
// rim size 0.1 R; a wide one (0.6 R, where 0.2 a > 0.1 R) gets the same mesh as without it.
TEST(UnitCellMesh, ThinBridgeIsMeshedRelativeToItsRadius) {
  const double r = 1e-3;
  const MeshSizes plain{0.4, 0.004, 2.0, 0.1, 1.0, 0.0};
  MeshSizes relative = plain;
  relative.bridge_size_ratio = 0.2;

  const Mesh thin_plain = mesh_unit_cell({r, 0.02, 0.2}, plain);
  const Mesh thin_relative = mesh_unit_cell({r, 0.02, 0.2}, relative);
  const double target = 0.2 * 0.2;  // R
  // Gmsh aims at the field's size on average, and single edges exceed it: the bound allows 2x.
  EXPECT_LT(longest_cement_edge(thin_relative, r), 2.0 * target);
  EXPECT_GT(longest_cement_edge(thin_plain, r), 2.0 * target);
  EXPECT_GT(thin_relative.elements.size(), thin_plain.elements.size());
  EXPECT_GT(thin_relative.min_jacobian_ratio, 0.0);

  const Mesh wide_plain = mesh_unit_cell({r, 0.02, 0.6}, plain);
  const Mesh wide_relative = mesh_unit_cell({r, 0.02, 0.6}, relative);
  ASSERT_EQ(wide_relative.nodes.size(), wide_plain.nodes.size());
  ASSERT_EQ(wide_relative.elements.size(), wide_plain.elements.size());
  for (std::size_t n = 0; n < wide_plain.nodes.size(); ++n) {
    ASSERT_EQ(wide_relative.nodes[n], wide_plain.nodes[n]) << "node " << n;
  }
}
