#include "lab/controllers.hpp"

#include <algorithm>
#include <cmath>

#include "core/state_archive.hpp"
#include "sim/simulation.hpp"

namespace micpdem {

double wall_contact_stiffness(const Simulation& sim, std::size_t wall) {
  const NeighborList& nl = sim.neighbors();
  const ContactSlots& contacts = sim.wall_contacts();
  const ContactModelRow& model = sim.contact_model();
  double stiffness = 0;
  for (std::size_t e = 0; e < nl.wall_entry_count(); ++e) {
    if (contacts.active[e] && nl.wall_index[e] == wall) {
      // The tangent dF_n/du at the current overlap.
      stiffness += model.normal_tangent(contacts.parameters[e], contacts.history[e].penetration);
    }
  }
  return stiffness;
}

void PeakStop::checkpoint(StateArchive& archive) { archive(peak_); }

}  // namespace micpdem
