#pragma once
#include <algorithm>
#include <cstddef>
#include <optional>
#include <string>

namespace micpdem {

class Simulation;
class StateArchive;

// Stiffness servo of a platen (as YADE's TriaxialStressController): in one step of dt the platen
// moves a fraction `gain` of the way to the target force, estimated from the stiffness of the
// contacts on it, at most max_speed; with no contact it moves towards the sample at max_speed.
// Sign: the velocity is positive away from the sample (a top platen: +z).
struct StiffnessServo {
  double gain = 0.5;
  double max_speed = 0;  // m/s
  double velocity(double force, double target_force, double contact_stiffness, double dt) const {
    const double max_step = max_speed * dt;
    const double error = force - target_force;  // > 0: too much load, back off
    double step = contact_stiffness > 0 ? gain * error / contact_stiffness : -max_step;
    step = std::clamp(step, -max_step, max_step);
    return step / dt;
  }
};

// Sum of the normal stiffnesses of the active contacts on wall `wall` (N/m): the servo's estimate.
double wall_contact_stiffness(const Simulation& sim, std::size_t wall);

// When a platen-driven test (UCS, triaxial shearing) ends: at max_axial_strain, or once the load
// has fallen by stop_after_drop (a fraction; 0: never) below its peak after 0.5 % strain. Fed one
// recorded row at a time; a row that does not count (a UCS row that is not quasi-static, with
// [compression] peak = "quasi_static") neither sets the peak nor ends the test by a drop, so that
// a dynamic burst at the start cannot end it.
class PeakStop {
 public:
  PeakStop(double max_axial_strain, double stop_after_drop, std::string drop_reason)
      : max_axial_strain_(max_axial_strain), stop_after_drop_(stop_after_drop),
        drop_reason_(std::move(drop_reason)) {}
  // The end reason when this row ends the test.
  std::optional<std::string> observe(double load, double axial_strain, bool counts = true) {
    if (counts) peak_ = std::max(peak_, load);
    if (axial_strain >= max_axial_strain_) return std::string("max_axial_strain");
    if (!counts) return std::nullopt;
    if (stop_after_drop_ > 0 && peak_ > 0 && axial_strain >= 0.005 &&
        load < (1.0 - stop_after_drop_) * peak_) {
      return drop_reason_;
    }
    return std::nullopt;
  }
  double peak() const { return peak_; }  // of the rows so far
  void checkpoint(StateArchive& archive);

 private:
  double max_axial_strain_, stop_after_drop_;
  std::string drop_reason_;
  double peak_ = 0;
};

}  // namespace micpdem
