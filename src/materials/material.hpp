#pragma once
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace micpdem {

// Material parameters with YADE CohFrictMat meaning (see docs/ARCHITECTURE.md, "Contact law").
// A value that is "unlimited" is +infinity, never a negative sentinel.
struct Material {
  std::string name = "default";
  double density = 2500.0;                     // kg/m^3
  double contact_modulus = 1e8;                // E_c, Pa: k_n = E_c * R for two equal spheres
  double stiffness_ratio = 0.25;               // k_s / k_n per particle (YADE "poisson")
  double friction_angle = 0.5;                 // rad; tan() is the Coulomb coefficient
  double rolling_stiffness_coefficient = 0.0;  // beta (YADE alphaKr): k_r = beta * k_s * R1 * R2
  double twist_stiffness_coefficient = 0.0;    // YADE alphaKtw: k_tw = coeff * k_s * R1 * R2
  // Plastic rolling/twisting limit: |M| <= coefficient * R * |F_n| (YADE etaRoll / etaTwist).
  double rolling_friction_coefficient = std::numeric_limits<double>::infinity();
  double twist_friction_coefficient = std::numeric_limits<double>::infinity();
  // Normal viscous damping set by the restitution coefficient of a two-body normal impact
  // (1 = no viscous damping).
  double normal_restitution = 1.0;
  // The contact law between grains of this material (docs/scenario-format.md): YADE's linear
  // springs (contact_modulus is E_c, stiffness_ratio k_s/k_n) or Hertz-Mindlin (contact_modulus is
  // Young's modulus E, with poisson_ratio). Every material of a scene takes the same one.
  enum class ContactModel : std::uint8_t { kLinear, kHertzMindlin };
  ContactModel contact_model = ContactModel::kLinear;
  double poisson_ratio = 0.25;  // hertz_mindlin only
};

using MaterialIndex = std::uint16_t;

// Pairwise parameters that depend on the two materials only (not on radii): precomputed once per
// material pair so that the hot loop does table look-ups instead of mins and tans.
struct MaterialPair {
  double modulus_a = 0, modulus_b = 0;  // E_c of each side
  double ratio_a = 0, ratio_b = 0;      // k_s/k_n of each side
  double rolling_coefficient = 0;       // harmonic mean of beta (0 if either is 0)
  double twist_coefficient = 0;         // harmonic mean of alphaKtw
  double friction_coefficient = 0;      // tan(min friction angle)
  double rolling_friction_a = 0, rolling_friction_b = 0;  // eta of each side (may be +inf)
  double twist_friction_a = 0, twist_friction_b = 0;
  double damping_ratio = 0;  // zeta from min(restitution a, b)
  // Hertz-Mindlin (both materials): 1/E* = (1 - nu_a^2)/E_a + (1 - nu_b^2)/E_b and
  // 1/G* = 2 (2 - nu_a)(1 + nu_a)/E_a + 2 (2 - nu_b)(1 + nu_b)/E_b (Pa); beta = ln e /
  // sqrt(ln^2 e + pi^2) from min(restitution a, b) (0: no damping).
  bool hertz_mindlin = false;
  double effective_young_modulus = 0, effective_shear_modulus = 0, hertz_damping_beta = 0;
};

class MaterialTable {
 public:
  MaterialTable() = default;
  explicit MaterialTable(std::vector<Material> materials);
  std::size_t size() const { return materials_.size(); }
  const Material& operator[](std::size_t i) const { return materials_[i]; }
  const MaterialPair& pair(MaterialIndex a, MaterialIndex b) const {
    return pairs_[static_cast<std::size_t>(a) * materials_.size() + b];
  }
  const std::vector<Material>& materials() const { return materials_; }

 private:
  std::vector<Material> materials_;
  std::vector<MaterialPair> pairs_;
};

// Restitution of a free two-body normal impact on a linear spring-dashpot of damping ratio zeta
// whose force is clipped at zero (the contact releases when k x + c x' = 0, before the overlap
// closes): e = exp(-zeta (pi - 2 asin zeta) / sqrt(1 - zeta^2)), continued for zeta >= 1.
// This is also YADE ViscElMat's definition of `en` (collision ends when the force returns to 0).
double clipped_dashpot_restitution(double zeta);
// Its inverse: the damping ratio that gives restitution e in (0, 1]; e >= 1 gives 0.
double damping_ratio_from_restitution(double restitution);

}  // namespace micpdem
