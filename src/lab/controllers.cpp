#include "lab/controllers.hpp"

#include <algorithm>
#include <cmath>

#include "core/state_archive.hpp"
#include "sim/simulation.hpp"

namespace micpdem {

double wall_contact_stiffness(const Simulation& sim, std::size_t wall) {
  const NeighborList& nl = sim.neighbors();
  const ContactSlots& contacts = sim.wall_contacts();
  const bool hertz = sim.hertz_mindlin();
  double stiffness = 0;
  for (std::size_t e = 0; e < nl.wall_entry_count(); ++e) {
    if (contacts.active[e] && nl.wall_index[e] == wall) {
      // Hertz-Mindlin: the tangent dF_n/du = 1.5 K_n sqrt(u) at the current overlap.
      stiffness += hertz ? 1.5 * contacts.parameters[e].normal_stiffness *
                               std::sqrt(std::max(contacts.history[e].penetration, 0.0))
                         : contacts.parameters[e].normal_stiffness;
    }
  }
  return stiffness;
}

void PeakStop::checkpoint(StateArchive& archive) { archive(peak_); }

}  // namespace micpdem
