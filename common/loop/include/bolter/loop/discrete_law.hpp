#pragma once
// The discrete controller (common/controller) as a ControllerCore's law. It is activated at its
// first sample with the measured position and a zero output (bumpless: the valve starts centred),
// so a controller process and simulation::JointLoop start a joint the same way.
//
// A parameter change reaches the law through a DesignHandover: another thread prepares the new
// design (DiscreteController::prepare, which allocates) and stages it; the law adopts it at the
// first tick >= at_tick, before that tick's update, by swaps only (bumpless transfer). The
// handover's owner guards it (the controller service holds its core lock around both sides).
#include <cstdint>

#include "bolter/controller/discrete_controller.hpp"
#include "bolter/loop/controller_core.hpp"

namespace bolter::loop {

struct DesignHandover {
  controller::DiscreteController::Prepared design;  // staged; afterwards the replaced one
  bool staged = false;
  std::uint64_t id = 0;                            // the request id of the staged design
  std::uint64_t at_tick = 0;                       // takes effect at the first tick >= at_tick
  std::uint64_t applied_id = 0, applied_tick = 0;  // the last one adopted
};

class DiscreteLaw final : public ControlLaw {
 public:
  explicit DiscreteLaw(controller::DiscreteController& c,
                       DesignHandover* handover = nullptr) noexcept
      : c_(c), h_(handover) {}
  void before_update(std::uint64_t tick) noexcept override {
    if (h_ == nullptr || !h_->staged || tick < h_->at_tick) return;
    c_.adopt(h_->design);
    h_->staged = false;
    h_->applied_id = h_->id;
    h_->applied_tick = tick;
  }
  double update(double reference, double measurement) noexcept override {
    if (!c_.active()) c_.activate(measurement, 0.0);
    return c_.update(reference, measurement);
  }
  bool saturated() const noexcept override { return c_.status().saturated(); }

 private:
  controller::DiscreteController& c_;
  DesignHandover* h_;
};

}  // namespace bolter::loop
