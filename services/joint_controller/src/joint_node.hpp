#pragma once
// One joint's controller inside bolter-joint-controller: the configure-time work (parameters,
// tuner, stability check) and, on a participant, its endpoints, hot path and status. The binary
// runs one node per process by default, or several composed into one process sharing one
// participant (--joint 1,2,3,4,5,6), as ROS 2 composition does for small onboard computers.
#include <atomic>
#include <bolter/transport/transport.hpp>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "bolter/config/params.hpp"
#include "bolter/controller/discrete_controller.hpp"
#include "bolter/loop/controller_core.hpp"
#include "bolter/loop/discrete_law.hpp"
#include "bolter/services/change_book.hpp"
#include "bolter/services/concurrency.hpp"
#include "bolter/services/joint_setup.hpp"
#include "bolter/services/service_runtime.hpp"

namespace bolter::joint_controller {

// A joint that cannot be configured; exit_code is the binary's (2: bad configuration,
// 3: refused as unstable).
class ConfigureError : public std::runtime_error {
 public:
  ConfigureError(const std::string& what, int exit_code)
      : std::runtime_error(what), exit_code_(exit_code) {}
  int exit_code() const noexcept { return exit_code_; }

 private:
  int exit_code_;
};

// What every node of one process shares (the binary's options).
struct NodeOptions {
  loop::LoopMode mode = loop::LoopMode::kLockstep;
  bool hold_reference = false;  // --reference hold: hold the first measured position
  bool per_joint_topics = true;
  // nullopt = each topic's own catalogue profile (--hot-qos control), as in the other services.
  std::optional<transport::QosProfile> hot_qos;
  std::optional<transport::QosProfile> command_qos;
  int status_every = 50;  // ticks per ControllerStatus
  // The streams' view period (transport_profile.hpp): bolter/valve_command/view, and whether
  // bolter/controller_status/view is written (0: neither).
  std::uint64_t view_period_ticks = 0;
};

class JointNode {
 public:
  // Configure: the joint's setup, the tuner, the stability analysis (refusing unstable gains
  // unless forced) and the discrete controller. Throws ConfigureError. Prints its description
  // (and a warning when forced) to stdout / stderr.
  JointNode(const config::JointConfig& joint, int joint_id, bool force_unstable,
            const NodeOptions& options);
  JointNode(const JointNode&) = delete;
  JointNode& operator=(const JointNode&) = delete;

  const std::string& service() const { return service_; }

  // Creates the endpoints on `participant` (the callbacks capture this node).
  void connect(transport::Participant& participant);
  // What must be matched before the node is ready.
  std::vector<services::MatchRequirement> requirements() const;
  // Real time answers states only from here on (the bumpless takeover: README "Restart").
  void start_delivering() { delivering_.store(true, std::memory_order_release); }
  // Main thread, about every 10 ms: the status sample when its block of ticks changed, the
  // heartbeat once a second.
  void publish_status();
  // Main thread, about every 10 ms: judges the parameter changes received for this joint (README
  // "Parameter changes"), hands an accepted one to the loop, and answers in ControllerStatus.
  void poll_parameter_changes();
  // The SUMMARY line.
  std::string summary();

 private:
  void emit(const std::optional<loop::Command>& c);

  // What the hot path exports for the status sample (trivially copyable for SeqLockBox).
  struct StatusSnapshot {
    std::uint64_t tick = 0;
    std::uint64_t computed = 0;
    std::uint64_t missed = 0;
    std::uint64_t holds = 0;
    double error = 0.0;
    double command = 0.0;
    bool saturated = false;
    bool hold = false;
  };

  void write_status();  // status_ on its topic and its view
  void answer_change(std::uint64_t id, msg::ChangeResult result, std::uint64_t tick,
                     const std::string& reason);
  void judge_feedforward(const msg::ParameterChange& m);

  const int joint_id_;
  const std::uint8_t joint_key_;
  const std::string service_;
  const NodeOptions options_;
  services::JointSetup setup_;
  controller::DiscreteController controller_;
  // A parameter change on its way from the main thread to the loop (guarded by core_lock_).
  loop::DesignHandover handover_;
  loop::FeedForwardHandover ff_handover_;  // a feed-forward switch, the same way
  // Activated at the first sample, as JointLoop; with the joint's feed-forward (emplaced once
  // the setup is known).
  std::optional<loop::DiscreteLaw> law_;
  std::optional<loop::ControllerCore> core_;
  services::SpinFlag core_lock_;  // the state and reference callbacks may run on two threads
  services::SeqLockBox<StatusSnapshot> status_box_;

  transport::Writer<msg::ValveCommand> command_writer_;
  services::ViewWriter<msg::ValveCommand> command_view_;
  transport::Writer<msg::ControllerStatus> status_writer_;
  services::ViewWriter<msg::ControllerStatus> status_view_;  // every status, for live views
  std::unique_ptr<services::Heartbeat> heartbeat_;
  transport::Reader<msg::JointState> state_reader_;
  transport::Reader<msg::ShapedReference> reference_reader_;
  transport::Reader<msg::ParameterChange> change_reader_;  // polled by the main thread
  std::string state_topic_, reference_topic_;

  // Hot path: no allocation (the sample is a member), no blocking lock.
  std::uint64_t seq_ = 0;
  msg::ValveCommand out_;
  std::atomic<bool> delivering_{false};
  std::optional<double> held_;  // --reference hold: the first measured position

  // Main thread.
  std::uint64_t last_status_block_ = std::numeric_limits<std::uint64_t>::max();  // none yet
  std::uint64_t status_seq_ = 0;
  msg::ControllerStatus status_;
  services::ChangeBook book_;     // which request each ParameterChange answer is for (gains)
  services::ChangeBook ff_book_;  // ... (feed-forward switches)
  std::chrono::steady_clock::time_point next_beat_;
};

}  // namespace bolter::joint_controller
