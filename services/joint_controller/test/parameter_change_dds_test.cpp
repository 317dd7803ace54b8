// Parameter changes of a running joint controller (README "Parameter changes"), against a real
// bolter-joint-controller process over real DDS (each ctest entry in its own network namespace):
// the test drives joint 1 in lockstep (reference and state of every tick, as the shaper and the
// plant do), publishes a ParameterChange mid-motion and compares every command with an offline
// computation: the discrete law of the joint's parameter file, switched at the answered tick.
// Then a recording of such a run is replayed by `bolter-bag check-component`.
#include <gtest/gtest.h>

#include <bolter/recorder/bag.hpp>
#include <bolter/recorder/sample_codec.hpp>
#include <bolter/services/joint_setup.hpp>
#include <bolter/services/service_runtime.hpp>
#include <bolter/transport/transport.hpp>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <filesystem>
#include <functional>
#include <limits>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "bolter/config/params.hpp"
#include "bolter/controller/discrete_controller.hpp"
#include "process_support.hpp"

namespace {

namespace fs = std::filesystem;
namespace bt = bolter::transport;
namespace bs = bolter::services;
namespace br = bolter::recorder;
namespace msg = bolter::msg;
using bolter::recorder::testing::Child;
using bolter::recorder::testing::fresh_dir;
using bolter::recorder::testing::run;
using namespace std::chrono_literals;

const std::string kController = BOLTER_CONTROLLER_BINARY;
const std::string kRecorder = BOLTER_RECORDER_BINARY;
const std::string kBag = BOLTER_BAG_BINARY;
const std::string kParams = std::string(BOLTER_SOURCE_DIR_PATH) + "/deploy/params/joints.yaml";
const double kNan = std::numeric_limits<double>::quiet_NaN();

// A motion in progress: the reference and the measured position both moving, 0.1 rad apart in
// phase, so that the error and its fractional derivative are never constant.
double reference_at(std::uint64_t k) { return 0.5 + 0.05 * (1.0 - std::cos(0.02 * double(k))); }
double position_at(std::uint64_t k) {
  return 0.5 + 0.04 * (1.0 - std::cos(0.02 * double(k) - 0.1));
}

// Joint 1 of the parameter file as the controller runs it, offline: activated at tick 0 with
// the measured position and a zero output (tick 0's reference is the measured position), and,
// from `switch_tick`, configured with `changed` (the library's bumpless parameter change).
std::vector<double> offline_commands(std::uint64_t ticks,
                                     const bolter::controller::ControllerParams& original,
                                     std::optional<bolter::controller::ControllerParams> changed,
                                     std::uint64_t switch_tick) {
  bolter::controller::DiscreteController c;
  EXPECT_TRUE(c.configure(original).ok());
  std::vector<double> u;
  for (std::uint64_t k = 0; k < ticks; ++k) {
    if (changed && k == switch_tick) {
      EXPECT_TRUE(c.configure(*changed).ok());
    }
    const double y = position_at(k);
    if (k == 0) c.activate(y, 0.0);
    u.push_back(c.update(k == 0 ? y : reference_at(k), y));
  }
  return u;
}

bs::JointSetup joint1() {
  return bs::joint_setup(bolter::config::load_params(kParams).joint(1), bs::WithShaper::kNo);
}

// The test's side of the loop: reference and state writers, command and status readers.
class Loop {
 public:
  explicit Loop(bt::Participant& p)
      : qos_(bs::hot_path_qos("reliable")),
        state_(p.create_writer<msg::JointState>("bolter/joint_state", {.qos = qos_})),
        reference_(p.create_writer<msg::ShapedReference>("bolter/reference", {.qos = qos_})),
        change_(p.create_writer<msg::ParameterChange>("bolter/parameter_change")) {
    commands_ = p.create_reader<msg::ValveCommand>(
        "bolter/valve_command", bt::ReaderOptions<msg::ValveCommand>{
                                    .qos = qos_, .on_sample = [this](const msg::ValveCommand& c) {
                                      std::lock_guard l(m_);
                                      commands_by_tick_.try_emplace(c.state_tick(),
                                                                    c.spool_command());
                                      cv_.notify_all();
                                    }});
    statuses_ = p.create_reader<msg::ControllerStatus>(
        "bolter/controller_status", bt::ReaderOptions<msg::ControllerStatus>{
                                        .on_sample = [this](const msg::ControllerStatus& s) {
                                          std::lock_guard l(m_);
                                          if (s.change_id() != 0)
                                            answers_[{s.change_id(), s.change_result()}] = s;
                                          cv_.notify_all();
                                        }});
  }

  bool matched() {
    return state_.wait_for_matched(1, 10s) && reference_.wait_for_matched(1, 10s) &&
           change_.wait_for_matched(1, 10s) && commands_.wait_for_matched(1, 10s) &&
           statuses_.wait_for_matched(1, 10s);
  }

  // Ticks [from, to): inputs of each tick, then its command (re-sent until answered).
  bool drive(std::uint64_t from, std::uint64_t to) {
    for (std::uint64_t k = from; k < to; ++k) {
      msg::ShapedReference r;
      r.joint(1);
      r.header().tick(k);
      r.position(reference_at(k));
      msg::JointState s;
      s.joint(1);
      s.header().tick(k);
      s.position(position_at(k));
      if (k > 0) reference_.write(r);  // none at tick 0, as in the system
      state_.write(s);
      std::unique_lock l(m_);
      if (!cv_.wait_for(l, 5s, [&] { return commands_by_tick_.count(k) > 0; })) return false;
    }
    return true;
  }

  void send(msg::ParameterChange m) { change_.write(m); }

  std::optional<msg::ControllerStatus> answer(std::uint64_t id, msg::ChangeResult result,
                                              std::chrono::milliseconds timeout = 5s) {
    std::unique_lock l(m_);
    if (!cv_.wait_for(l, timeout, [&] { return answers_.count({id, result}) > 0; }))
      return std::nullopt;
    return answers_.at({id, result});
  }

  std::vector<double> commands() {
    std::lock_guard l(m_);
    std::vector<double> out;
    for (const auto& [k, u] : commands_by_tick_) out.push_back(u);
    return out;
  }

 private:
  std::optional<bt::QosProfile> qos_;
  bt::Writer<msg::JointState> state_;
  bt::Writer<msg::ShapedReference> reference_;
  bt::Writer<msg::ParameterChange> change_;
  std::mutex m_;
  std::condition_variable cv_;
  std::map<std::uint64_t, double> commands_by_tick_;
  std::map<std::pair<std::uint64_t, int>, msg::ControllerStatus> answers_;
  bt::Reader<msg::ValveCommand> commands_;
  bt::Reader<msg::ControllerStatus> statuses_;
};

msg::ParameterChange set_gains(std::uint64_t id, double kp, double kd, double mu,
                               std::uint64_t at_tick) {
  msg::ParameterChange m;
  m.request_id(id);
  m.source("parameter_change_test");
  m.joint(1);
  m.kind(msg::CHANGE_SET_GAINS);
  m.at_tick(at_tick);
  m.kp(kp);
  m.kd(kd);
  m.mu(mu);
  return m;
}

std::vector<std::string> controller_args() {
  return {kController, "--joint",       "1",        "--mode",         "lockstep",
          "--params",  kParams,         "--topics", "keyed",          "--hot-qos",
          "reliable",  "--command-qos", "reliable", "--status-every", "1000"};
}

constexpr std::uint64_t kTicks = 400, kSent = 100, kSwitch = 200;
constexpr double kNewKp = 0.2;

// Drives kTicks ticks, sending `change` at tick kSent for tick kSwitch; returns the commands.
std::vector<double> run_with_change(Loop& loop, const msg::ParameterChange& change,
                                    msg::ChangeResult expect, std::string* reason = nullptr) {
  EXPECT_TRUE(loop.drive(0, kSent));
  loop.send(change);
  // The answer comes before the run goes on: an accepted change is staged (pending) for its tick.
  const auto first =
      loop.answer(change.request_id(),
                  expect == msg::CHANGE_REFUSED ? msg::CHANGE_REFUSED : msg::CHANGE_PENDING);
  EXPECT_TRUE(first) << "no answer to the parameter change";
  if (first && reason) *reason = first->change_reason().to_string();
  EXPECT_TRUE(loop.drive(kSent, kTicks));
  return loop.commands();
}

TEST(ParameterChangeDds, AnAcceptedChangeMidMotionTakesEffectAtItsTickWithoutABump) {
  auto p = bt::Participant::create({.name = "parameter_change_test"});
  Loop loop(p);
  const auto dir = fresh_dir("change-accepted");
  Child c(controller_args(), dir / "controller.log");
  ASSERT_TRUE(c.wait_for_output("READY", 20s)) << c.output();
  ASSERT_TRUE(loop.matched()) << c.output();
  const auto got =
      run_with_change(loop, set_gains(7, kNewKp, kNan, kNan, kSwitch), msg::CHANGE_PENDING);
  const auto done = loop.answer(7, msg::CHANGE_ACCEPTED);
  ASSERT_TRUE(done) << c.output();
  EXPECT_EQ(done->change_tick(), kSwitch);
  EXPECT_EQ(done->kp(), kNewKp);
  const auto setup = joint1();
  EXPECT_EQ(done->kd(), setup.controller.gains.kd);  // not given: kept
  EXPECT_EQ(done->mu(), setup.controller.gains.mu);
  auto changed = setup.controller;
  changed.gains.kp = kNewKp;
  const auto want = offline_commands(kTicks, setup.controller, changed, kSwitch);
  const auto old = offline_commands(kTicks, setup.controller, std::nullopt, 0);
  ASSERT_EQ(got.size(), kTicks);
  for (std::uint64_t k = 0; k < kTicks; ++k) ASSERT_NEAR(got[k], want[k], 1e-12) << "tick " << k;
  // Bumpless: at the switching tick the command is the old law's own, and the new gains act
  // from the next tick on (the command leaves the old law's).
  EXPECT_NEAR(got[kSwitch], old[kSwitch], 1e-12);
  EXPECT_GT(std::abs(got[kTicks - 1] - old[kTicks - 1]), 1e-3 * std::abs(old[kTicks - 1]));
  c.signal(SIGTERM);
  EXPECT_EQ(c.wait(), 0) << c.output();
  fs::remove_all(dir);
}

TEST(ParameterChangeDds, AnUnstableSetIsRefusedWithTheReasonAndTheOldGainsStay) {
  auto p = bt::Participant::create({.name = "parameter_change_test"});
  Loop loop(p);
  const auto dir = fresh_dir("change-refused");
  Child c(controller_args(), dir / "controller.log");
  ASSERT_TRUE(c.wait_for_output("READY", 20s)) << c.output();
  ASSERT_TRUE(loop.matched()) << c.output();
  // The paper's printed gains: an unstable loop on eq. 1 (deploy/params/joints.yaml says why).
  std::string reason;
  const auto got =
      run_with_change(loop, set_gains(9, 32.0, 0.189, 0.308, 0), msg::CHANGE_REFUSED, &reason);
  EXPECT_NE(reason.find("unstable closed loop"), std::string::npos) << reason;
  EXPECT_NE(reason.find("right half plane"), std::string::npos) << reason;
  EXPECT_FALSE(loop.answer(9, msg::CHANGE_ACCEPTED, 300ms)) << "a refused change took effect";
  const auto setup = joint1();
  const auto old = offline_commands(kTicks, setup.controller, std::nullopt, 0);
  ASSERT_EQ(got.size(), kTicks);
  for (std::uint64_t k = 0; k < kTicks; ++k) ASSERT_NEAR(got[k], old[k], 1e-12) << "tick " << k;
  c.signal(SIGTERM);
  EXPECT_EQ(c.wait(), 0) << c.output();
  fs::remove_all(dir);
}

// A copy of `in` without the samples `drop` selects (a tampered recording).
void copy_bag(const fs::path& in, const fs::path& out,
              const std::function<bool(const std::string&, const br::SampleView&)>& drop) {
  const br::BagReader r(in);
  br::BagWriter w(out, true);
  for (const auto& [k, v] : r.metadata()) w.set_metadata(k, v);
  std::map<std::int64_t, std::int64_t> topic_ids, writer_ids;
  std::map<std::int64_t, std::string> names;
  for (const auto& t : r.topics()) {
    topic_ids[t.id] = w.add_topic(t.name, t.type_name, t.idl, t.qos);
    names[t.id] = t.name;
  }
  w.begin();
  for (const auto& wr : r.writers())
    writer_ids[wr.id] = w.add_writer(topic_ids[wr.topic_id], wr.guid);
  r.for_each_sample({}, [&](const br::SampleView& v) {
    if (!drop(names[v.topic_id], v))
      w.add_sample({topic_ids[v.topic_id], writer_ids[v.writer_id], v.source_ns, v.receive_ns,
                    v.seq, v.tick, v.data});
    return true;
  });
  w.commit();
  w.finish();
}

TEST(ParameterChangeDds, ARecordedChangeIsReplayedByBagCheckAndARecordingWithoutItDiverges) {
  auto p = bt::Participant::create({.name = "parameter_change_test"});
  Loop loop(p);
  const auto dir = fresh_dir("change-replay");
  const auto bag = dir / "run.bag";
  Child recorder({kRecorder, "--out", bag.string(), "--reliable-control", "--meta", "mode=lockstep",
                  "--topics",
                  "bolter/joint_state,bolter/reference,bolter/valve_command,"
                  "bolter/controller_status,bolter/parameter_change",
                  "--expect", "bolter/joint_state=1", "--expect", "bolter/valve_command=1",
                  "--expect", "bolter/parameter_change=1"},
                 dir / "recorder.log");
  Child c(controller_args(), dir / "controller.log");
  ASSERT_TRUE(c.wait_for_output("READY", 20s)) << c.output();
  ASSERT_TRUE(loop.matched()) << c.output();
  ASSERT_TRUE(recorder.wait_for_output("READY", 20s)) << recorder.output();
  // at_tick 0: the controller picks the tick (the next one it computes); the recording says
  // which, and the replay must put the change into effect at that same tick.
  EXPECT_TRUE(loop.drive(0, kSent));
  loop.send(set_gains(11, kNewKp, kNan, 0.6, 0));
  const auto done = loop.answer(11, msg::CHANGE_ACCEPTED, 500ms);
  EXPECT_FALSE(done) << "accepted before the next tick ran";  // lockstep: no tick runs meanwhile
  EXPECT_TRUE(loop.drive(kSent, kTicks));
  const auto accepted = loop.answer(11, msg::CHANGE_ACCEPTED);
  ASSERT_TRUE(accepted) << c.output();
  EXPECT_EQ(accepted->change_tick(), kSent);
  std::this_thread::sleep_for(200ms);  // the last status on its way to the recorder
  recorder.signal(SIGTERM);
  ASSERT_EQ(recorder.wait(), 0) << recorder.output();
  c.signal(SIGTERM);
  EXPECT_EQ(c.wait(), 0) << c.output();

  const auto check = [&](const fs::path& b) {
    return run(fmt::format("{} --no-progress check-component {} --joint 1 --params {}", kBag,
                           b.string(), kParams));
  };
  auto r = check(bag);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("1 parameter change(s)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("EQUAL"), std::string::npos) << r.output;

  // Tampered: the change and its answers removed. The replayed controller keeps the old gains
  // and its commands leave the recorded ones at the recorded tick.
  const auto without = dir / "without-change.bag";
  copy_bag(bag, without, [](const std::string& topic, const br::SampleView& v) {
    if (topic == "bolter/parameter_change") return true;
    if (topic != "bolter/controller_status") return false;
    msg::ControllerStatus s;
    return br::decode(v.data, s) && s.change_id() != 0;
  });
  r = check(without);
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(
      r.output.find(fmt::format("FIRST DIVERGENCE: bolter/valve_command [1] tick {}", kSent + 1)),
      std::string::npos)
      << r.output;

  // Tampered: only the request removed. The recording then says a change took effect that it
  // does not hold: refused as incomplete, nothing replayed.
  const auto no_request = dir / "no-request.bag";
  copy_bag(bag, no_request, [](const std::string& topic, const br::SampleView&) {
    return topic == "bolter/parameter_change";
  });
  r = check(no_request);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("holds no such request"), std::string::npos) << r.output;
  fs::remove_all(dir);
}

}  // namespace
