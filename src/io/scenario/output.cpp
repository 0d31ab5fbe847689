#include <fmt/format.h>

#include "core/error.hpp"
#include "io/scenario/sections.hpp"

namespace micpdem::scenario_sections {

// [output]: intervals, ParaView files, plots, checkpoints, tracked particles.
OutputConfig read_output(const toml::table& t, const std::string& file) {
  TableReader r(t, file, "[output]");
  OutputConfig c;
  c.history_interval = r.count("history_interval", 100, "must be an integer >= 1 (steps)");
  if (c.history_interval == 0) {
    r.fail("history_interval", "0", "must be an integer >= 1 (steps)");
  }
  c.snapshot_interval =
      r.count("snapshot_interval", 0, "must be an integer >= 0 (steps; 0: first and last only)");
  c.particles_vtk = r.boolean("particles_vtk", true);
  c.contacts_vtk = r.boolean("contacts_vtk", true);
  c.plots = r.boolean("plots", true);
  c.checkpoint_interval =
      r.count("checkpoint_interval", 0,
              "must be an integer >= 0 (steps between checkpoints for --resume; 0: none)");
  // Minutes: 1e6 (about two years) bounds it well inside a steady_clock duration.
  c.checkpoint_wall_minutes = r.number(
      "checkpoint_wall_minutes", 0.0, [](double v) { return v >= 0.0 && v <= 1e6; },
      "must be a number from 0 to 1e6 (wall-clock minutes between checkpoints for --resume; 0: "
      "none)");
  if (const toml::node* node = r.get("track_particles")) {
    const std::string valid =
        "must be an array of particle ids (integers >= 0, in the order "
        "the particles are made)";
    const toml::array* array = node->as_array();
    if (array == nullptr) r.fail("track_particles", describe(*node), valid);
    for (const toml::node& e : *array) {
      const auto id = e.as_integer();
      if (!id || id->get() < 0) r.fail("track_particles", describe(*node), valid);
      c.track_particles.push_back(static_cast<std::uint64_t>(id->get()));
    }
  }
  r.finish();
  return c;
}

}  // namespace micpdem::scenario_sections
