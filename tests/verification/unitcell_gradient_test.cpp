// Verification of the implicit gradient regularisation of the tension softening
// (MaterialParameters::nonlocal_length, FeModel's kappa_bar field) on bars of tet10 prisms:
// a uniformly softening bar against its closed form (kappa_bar = kappa exactly), and a bar with a
// weak zone, whose dissipated energy must not depend on the element size (it does without the
// gradient).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <vector>

#include "unitcell/fe_model.hpp"
#include "unitcell/mesh.hpp"
#include "unitcell_test_meshes.hpp"

using namespace micpdem::unitcell;
using micpdem::Vec3;
using micpdem::unitcell::test_meshes::prism_bar;

namespace {

constexpr double kE = 60e9, kSt = 4e6, kUltimate = 3e-4;

MaterialParameters gradient_cement(double tensile_strength, double length) {
  MaterialParameters m{MaterialModel::kJ2Rankine, kE, 0.0, 40e6, tensile_strength, kUltimate, true};
  m.explicit_softening = false;
  m.nonlocal_length = length;
  m.nonlocal_weight = 2.0;
  return m;
}

// Fixed at z = 0, pulled along z at z = L through a rigid plate.
struct Bar {
  Mesh mesh;
  std::unique_ptr<FeModel> model;
  int plate = -1;
  Bar(double width, double length, int nz, const std::function<int(int)>& region_of,
      std::vector<MaterialParameters> materials)
      : mesh(prism_bar(width, length / nz, nz, region_of)) {
    model = std::make_unique<FeModel>(mesh, std::move(materials));
    model->set_tolerance(1e-10);
    std::vector<int> top;
    for (std::size_t n = 0; n < mesh.nodes.size(); ++n) {
      if (mesh.nodes[n].z() < 1e-12 * length) {
        for (int k = 0; k < 3; ++k) model->set_node_target(static_cast<int>(n), k, 0.0);
      }
      if (mesh.nodes[n].z() > length * (1 - 1e-12)) top.push_back(static_cast<int>(n));
    }
    plate = model->add_rigid_body(top, Vec3(0, 0, length));
  }
  double force() const { return model->rigid_body_reaction(plate)[2]; }
  double displacement() const { return model->rigid_body_displacement(plate)[2]; }
};

}  // namespace

// Every layer softens alike: the field equation with a uniform source and zero normal gradient has
// the solution kappa_bar = kappa, so kappa_hat = kappa and the bar follows the local law,
// F = F_t (1 - kappa / kappa_u) with u = F L / (E A) + L kappa. A gradient length as long as the
// bar keeps the uniform state stable (its first non-uniform mode, k = pi / L, hardens locally:
// w / (1 + l^2 k^2) + 1 - w < 0 for w = 2).
TEST(UnitCellGradient, UniformlySofteningBarFollowsTheLocalLaw) {
  const double w = 1e-4, length = 1e-3;
  const int nz = 10;
  Bar bar(w, length, nz, [](int) { return 1; },
          {MaterialParameters{MaterialModel::kElastic, kE, 0.0}, gradient_cement(kSt, length)});
  const double area = w * w, ft = kSt * area, kappa_u = kUltimate - kSt / kE;
  const double u_peak = kSt / kE * length;
  // Beyond the peak u grows as F falls (L kappa_u > F_t L / (E A): no snap-back), to L kappa_u
  // where F = 0: displacement control from just below the peak to 80 % of the way there.
  int checked = 0;
  for (int step = 0; step <= 20; ++step) {
    const double u = 0.99 * u_peak + step * 0.04 * (length * kappa_u - u_peak);
    bar.model->set_rigid_dof_target(bar.plate, 2, u);
    ASSERT_TRUE(bar.model->solve()) << "step " << step;
    // u = F L / (E A) + L kappa_u (1 - F / F_t) on the softening branch.
    const double expected =
        u <= u_peak ? u * kE * area / length
                    : (u - length * kappa_u) / (length / (kE * area) - length * kappa_u / ft);
    EXPECT_NEAR(bar.force(), expected, 1e-6 * ft) << "step " << step << " u " << u;
    if (u > u_peak) ++checked;
  }
  EXPECT_GE(checked, 15);
  EXPECT_LT(bar.force(), 0.3 * ft);
}

namespace {

// A bar with a smooth weak spot: the tensile strength 2 % lower at z0 = 0.52 L, recovering over
// about 0.05 L (a Gaussian; each layer takes the value at its middle, so one layer is the weakest),
// pulled past its peak under dissipation control to half the peak force; returns the plastic work
// done up to there (interpolated to exactly half).
double energy_to_half_the_peak(int nz, bool gradient) {
  const double w = 5e-5, length = 1e-3, l = 0.04 * length;
  std::vector<MaterialParameters> materials{MaterialParameters{MaterialModel::kElastic, kE, 0.0}};
  double weakest = kSt;
  for (int k = 0; k < nz; ++k) {
    const double z = (k + 0.5) * length / nz, d = (z - 0.52 * length) / (0.05 * length);
    const double st = kSt * (1.0 - 0.02 * std::exp(-d * d));
    weakest = std::min(weakest, st);
    materials.push_back(gradient_cement(st, gradient ? l : 0.0));
  }
  const auto own_region = [](int layer) { return layer + 1; };  // one material per layer
  Bar bar(w, length, nz, own_region, materials);
  const double area = w * w, ft = weakest * area;
  bar.model->set_rigid_dof_target(bar.plate, 2, 0.995 * weakest / kE * length);
  EXPECT_TRUE(bar.model->solve());
  const double g_band = 0.5 * kSt * (kUltimate - kSt / kE) * l * area;  // rough scale
  double increment = g_band / 40, predictor = 0.01, peak = bar.force();
  double previous_energy = bar.model->dissipated_energy(), previous_force = bar.force();
  for (int step = 0; step < 400; ++step) {
    int halvings = 0;
    while (!bar.model->solve_dissipation_controlled(bar.plate, 2, increment, predictor)) {
      if (++halvings > 8) {
        ADD_FAILURE() << "nz " << nz << " step " << step << " failed at force " << bar.force();
        return std::nan("");
      }
      increment *= 0.5;
      predictor *= 0.5;
    }
    predictor = 1.0;
    const double f = bar.force(), energy = bar.model->dissipated_energy();
    peak = std::max(peak, f);
    if (f < 0.5 * peak) {
      const double t = (previous_force - 0.5 * peak) / (previous_force - f);
      return previous_energy + t * (energy - previous_energy);
    }
    // Steady increments: twice the dissipation where the force changed by under 2 % of F_t.
    if (std::abs(f - previous_force) < 0.02 * ft) increment *= 2;
    previous_energy = energy;
    previous_force = f;
  }
  ADD_FAILURE() << "nz " << nz << ": force did not fall to half its peak";
  return std::nan("");
}

}  // namespace

// The point of the regularisation: with the gradient the energy a crack dissipates is a property
// of the material (and its length l), not of the mesh. Unregularised, the crack would take one
// layer, dissipating A dz sigma_t kappa_u 3/8 down to half the force, halving with the layer
// height dz (not simulated: a local softening law in neighbouring layers of nearly the same
// strength has many equilibrium paths, and which one Newton finds depends on the increments).
TEST(UnitCellGradient, DissipatedEnergyOfALocalisedCrackDoesNotDependOnTheMesh) {
  const double coarse = energy_to_half_the_peak(40, true);  // layers of l / 1.6
  const double fine = energy_to_half_the_peak(80, true);    // l / 3.2
  EXPECT_NEAR(fine / coarse, 1.0, 0.03) << coarse << " J, " << fine << " J";
  // Spread over many layers: several times the energy of one layer of the fine mesh.
  const double one_layer =
      5e-5 * 5e-5 * (1e-3 / 80) * 0.98 * kSt * (kUltimate - 0.98 * kSt / kE) * 3.0 / 8.0;
  EXPECT_GT(fine, 4.0 * one_layer) << fine << " J against " << one_layer << " J";
  std::printf("energy to half the peak: %.6e J (40 layers), %.6e J (80 layers), one layer %.6e J\n",
              coarse, fine, one_layer);
}
