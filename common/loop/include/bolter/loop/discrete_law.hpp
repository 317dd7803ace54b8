#pragma once
// The discrete controller (common/controller) as a ControllerCore's law. It is activated at its
// first sample with the measured position and a zero output (bumpless: the valve starts centred),
// so a controller process and simulation::JointLoop start a joint the same way.
#include "bolter/controller/discrete_controller.hpp"
#include "bolter/loop/controller_core.hpp"

namespace bolter::loop {

class DiscreteLaw final : public ControlLaw {
 public:
  explicit DiscreteLaw(controller::DiscreteController& c) noexcept : c_(c) {}
  double update(double reference, double measurement) noexcept override {
    if (!c_.active()) c_.activate(measurement, 0.0);
    return c_.update(reference, measurement);
  }
  bool saturated() const noexcept override { return c_.status().saturated(); }

 private:
  controller::DiscreteController& c_;
};

}  // namespace bolter::loop
