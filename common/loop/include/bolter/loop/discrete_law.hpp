#pragma once
// The discrete controller (common/controller) as a ControllerCore's law. It is activated at its
// first sample with the measured position and a zero output (bumpless: the valve starts centred),
// so a controller process and simulation::JointLoop start a joint the same way.
//
// A parameter change reaches the law through a DesignHandover: another thread prepares the new
// design (DiscreteController::prepare, which allocates) and stages it; the law adopts it at the
// first tick >= at_tick, before that tick's update, by swaps only (bumpless transfer). The
// handover's owner guards it (the controller service holds its core lock around both sides).
//
// The reference feed-forward (controller/feed_forward.hpp) is added to the law's output from
// the reference's derivatives the core hands over each tick. Its weight ramps in from 0 whenever
// the law is activated (a takeover mid-motion stays bumpless) and whenever its mode is switched
// (set_feedforward_mode, taking effect at a tick boundary like a design change), so the command
// at the switching tick differs from the unswitched law's by at most one ramp increment of the
// terms switched (feed_forward.hpp). A FeedForwardHandover carries a switch from another thread
// (the controller service's CHANGE_FEEDFORWARD), as DesignHandover carries a design.
#include <cstdint>

#include "bolter/controller/discrete_controller.hpp"
#include "bolter/controller/feed_forward.hpp"
#include "bolter/loop/controller_core.hpp"

namespace bolter::loop {

struct DesignHandover {
  controller::DiscreteController::Prepared design;  // staged; afterwards the replaced one
  bool staged = false;
  std::uint64_t id = 0;                            // the request id of the staged design
  std::uint64_t at_tick = 0;                       // takes effect at the first tick >= at_tick
  std::uint64_t applied_id = 0, applied_tick = 0;  // the last one adopted
};

struct FeedForwardHandover {
  controller::FeedForwardMode mode = controller::FeedForwardMode::kNone;  // staged
  bool staged = false;
  std::uint64_t id = 0;                            // the request id of the staged switch
  std::uint64_t at_tick = 0;                       // takes effect at the first tick >= at_tick
  std::uint64_t applied_id = 0, applied_tick = 0;  // the last one adopted
};

class DiscreteLaw final : public ControlLaw {
 public:
  explicit DiscreteLaw(controller::DiscreteController& c, DesignHandover* handover = nullptr,
                       const controller::FeedForwardParams& feedforward = {},
                       FeedForwardHandover* ff_handover = nullptr) noexcept
      : c_(c), h_(handover), ff_(feedforward), ffh_(ff_handover ? ff_handover : &own_ffh_) {}
  DiscreteLaw(const DiscreteLaw&) = delete;  // ffh_ may point into itself
  DiscreteLaw& operator=(const DiscreteLaw&) = delete;
  // Switches the feed-forward's mode at the first tick >= at_tick (ramped, header comment),
  // through the law's own handover (one thread; the service uses the one it passed instead).
  void set_feedforward_mode(controller::FeedForwardMode mode, std::uint64_t at_tick) noexcept {
    own_ffh_.mode = mode;
    own_ffh_.at_tick = at_tick;
    own_ffh_.staged = true;
  }
  // Back to the configured feed-forward (a restarted loop), nothing staged.
  void reset_feedforward() noexcept {
    ff_ = controller::FeedForward(ff_.params());
    ffh_->staged = false;
  }
  const controller::FeedForward& feedforward() const noexcept { return ff_; }
  double feedforward_command() const noexcept { return ff_command_; }  // of the last update()

  void before_update(std::uint64_t tick) noexcept override {
    if (ffh_->staged && tick >= ffh_->at_tick) {
      ff_.set_mode(ffh_->mode);
      ffh_->staged = false;
      ffh_->applied_id = ffh_->id;
      ffh_->applied_tick = tick;
    }
    if (h_ == nullptr || !h_->staged || tick < h_->at_tick) return;
    c_.adopt(h_->design);
    h_->staged = false;
    h_->applied_id = h_->id;
    h_->applied_tick = tick;
  }
  void reference_derivatives(double velocity, double acceleration) noexcept override {
    velocity_ = velocity;
    acceleration_ = acceleration;
  }
  double update(double reference, double measurement) noexcept override {
    if (!c_.active()) {
      c_.activate(measurement, 0.0);
      ff_.restart();
    }
    ff_command_ = ff_.step(velocity_, acceleration_);
    return c_.update(reference, measurement, ff_command_);
  }
  bool saturated() const noexcept override { return c_.status().saturated(); }

 private:
  controller::DiscreteController& c_;
  DesignHandover* h_;
  controller::FeedForward ff_;
  FeedForwardHandover own_ffh_;
  FeedForwardHandover* ffh_;
  double velocity_ = 0.0, acceleration_ = 0.0;  // of the reference of the coming update()
  double ff_command_ = 0.0;
};

}  // namespace bolter::loop
