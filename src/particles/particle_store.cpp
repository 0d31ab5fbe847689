#include "particles/particle_store.hpp"

#include <algorithm>
#include <numbers>

namespace micpdem {

ParticleId ParticleStore::add(const Vec3& x, double r, double density, MaterialIndex mat,
                              const Vec3& v, const Vec3& w, bool is_fixed) {
  const auto pid = static_cast<ParticleId>(index_of_id_.size());
  index_of_id_.push_back(static_cast<std::uint32_t>(id.size()));
  id.push_back(pid);
  position.push_back(x);
  velocity.push_back(v);
  angular_velocity.push_back(w);
  force.push_back(Vec3::Zero());
  torque.push_back(Vec3::Zero());
  radius.push_back(r);
  const double m = density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  mass.push_back(m);
  inertia.push_back(0.4 * m * r * r);
  inverse_mass.push_back(1.0 / m);
  inverse_inertia.push_back(1.0 / inertia.back());
  material.push_back(mat);
  fixed.push_back(is_fixed ? 1 : 0);
  clump.push_back(kNoClump);
  return pid;
}

namespace {
template <typename T>
void apply_order(std::vector<T>& data, const std::vector<std::uint32_t>& order) {
  std::vector<T> sorted(data.size());
  for (std::size_t i = 0; i < order.size(); ++i) sorted[i] = data[order[i]];
  // Copied back rather than swapped: the arrays keep their addresses for the life of the store,
  // so that views of them (the Python module's numpy arrays) stay valid across re-sorts.
  std::copy(sorted.begin(), sorted.end(), data.begin());
}
}  // namespace

void ParticleStore::permute(const std::vector<std::uint32_t>& order) {
  apply_order(id, order);
  apply_order(position, order);
  apply_order(velocity, order);
  apply_order(angular_velocity, order);
  apply_order(force, order);
  apply_order(torque, order);
  apply_order(radius, order);
  apply_order(mass, order);
  apply_order(inertia, order);
  apply_order(inverse_mass, order);
  apply_order(inverse_inertia, order);
  apply_order(material, order);
  apply_order(fixed, order);
  apply_order(clump, order);
  for (std::size_t i = 0; i < id.size(); ++i) index_of_id_[id[i]] = static_cast<std::uint32_t>(i);
}

}  // namespace micpdem
