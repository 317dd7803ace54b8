#pragma once
// The plant emulator's DDS adapter: the endpoints, the samples of each tick, the recording and
// the summary around a Scheduler (bolter/plant_emulator/scheduler.hpp), which decides when.
#include <bolter/transport/transport.hpp>

#include <array>
#include <atomic>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "bolter/plant_emulator/engine.hpp"
#include "bolter/plant_emulator/run_control.hpp"
#include "bolter/plant_emulator/scheduler.hpp"
#include "bolter/services/change_book.hpp"
#include "bolter/services/concurrency.hpp"
#include "bolter/services/service_runtime.hpp"

namespace bolter::plant_emulator {

struct Options {
  std::string params_file;
  std::string mode = "lockstep";
  double pace = 0.0;
  std::uint64_t ticks = 0;
  double duration_s = 0.0;
  std::string initial_pose;
  std::string record;
  std::size_t record_max_ticks = 120000;  // 2 min at 1 kHz, 36 MB (rows are reserved up front)
  std::vector<std::uint64_t> breakpoints;
  bool wait_start = false;
  double resend_ms = 20.0;
  double lockstep_timeout_ms = 2000.0;
  int arm_state_every = 10;
  int expect_readers = 1;
  bool observe_references = true;
  bool per_joint_topics = true;
  std::string hot_qos = "no-deadline";
  std::string command_qos = "no-deadline";  // the transport profile's defaults
  std::uint64_t view_period_ticks = 0;      // bolter/joint_state/view (0: none)
  std::uint64_t warmup_ticks = 0;  // real time: ticks not counted in on-time share and latency
};

class Emulator final : public PlantPort {
 public:
  Emulator(const Options& o, Engine engine, transport::Participant& p,
           const transport::ShutdownSignal& shutdown);

  bool wait_ready();
  // One thread, about every 10 ms: judges the CHANGE_LOAD requests received (README "Load
  // changes"), stages the accepted ones in the engine and answers on bolter/plant_status.
  void poll_load_changes();
  // Runs the scheduler to the end; prints the summary, writes the recording. Exit status.
  int run();

  void publish(std::uint64_t k, const Readings& readings, Publisher from) override;
  void stepped(std::uint64_t k, const Readings& before) override;
  bool emergency_stop() override { return estop_.load(std::memory_order_acquire); }
  bool prepare_hold(std::uint64_t k) override;
  bool observes_references() override;
  bool first_references_seen() override;
  bool references_seen(std::uint64_t k) const;
  void run_state(RunPhase phase, std::uint64_t k) override;
  bool wait_ns(std::int64_t ns) override;
  bool shutdown_requested() override { return shutdown_.requested(); }
  void kick() override;
  void warn(const std::string& message) override;

 private:
  static constexpr std::uint64_t kNone = std::numeric_limits<std::uint64_t>::max();
  static constexpr std::size_t kRefRing = 8;
  struct RefSample {
    std::uint64_t tick = kNone;
    double position = 0.0;
    double unshaped = 0.0;
  };
  // Samples are reused (no allocation per tick): one outbox per publishing thread.
  struct Outbox {
    std::array<msg::JointState, kJointCount> states;
    msg::ArmState arm;
  };

  void create_endpoints(transport::Participant& p);
  std::int64_t lockstep_stamp(std::uint64_t k) const;
  int finish(std::int64_t wall_ns);
  void answer_load(int joint, std::uint64_t id, msg::ChangeResult result, std::uint64_t tick,
                   const std::string& reason);

  const Options& o_;
  Engine engine_;
  const transport::ShutdownSignal& shutdown_;
  RunControl control_;
  Recorder recorder_;
  double ts_;
  bool lockstep_;
  std::unique_ptr<Scheduler> scheduler_;

  transport::Writer<msg::JointState> state_writer_;
  services::ViewWriter<msg::JointState> state_view_;
  std::array<transport::Writer<msg::JointState>, kJointCount> joint_writers_;
  transport::Writer<msg::ArmState> arm_writer_;
  transport::Writer<msg::RunState> run_state_writer_;
  transport::Reader<msg::ValveCommand> command_reader_;
  transport::Reader<msg::RunCommand> run_command_reader_;
  transport::Reader<msg::EmergencyStop> estop_reader_;
  transport::Reader<msg::ShapedReference> reference_reader_;
  transport::Reader<msg::ParameterChange> change_reader_;  // polled by poll_load_changes()
  transport::Writer<msg::PlantStatus> plant_status_writer_;

  std::array<std::array<services::SeqLockBox<RefSample>, kRefRing>, kJointCount> refs_;
  std::array<services::SeqLockBox<RefSample>, kJointCount> latest_ref_;
  std::atomic<bool> estop_{false};  // bolter/emergency_stop: every valve centred while set
  std::atomic<int> keyed_state_readers_{0};
  Outbox cb_box_, main_box_;
  std::uint64_t run_state_seq_ = 0;
  // poll_load_changes()'s: per joint, the answer sample and the request bookkeeping.
  std::array<msg::PlantStatus, kJointCount> plant_status_;
  std::array<services::ChangeBook, kJointCount> load_books_;
  std::uint64_t plant_status_seq_ = 0;
};

}  // namespace bolter::plant_emulator
