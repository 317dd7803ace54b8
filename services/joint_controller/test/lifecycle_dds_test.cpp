// The controller's lifecycle as ControllerStatus.mode says it (idl/bolter.idl): a configuration
// it refuses is published as MODE_FAULT with the reason before the process exits; a configured,
// connected controller is MODE_INACTIVE until it has computed a command, then MODE_ACTIVE.
// Real processes over real DDS (each ctest entry in its own network namespace).
#include <gtest/gtest.h>

#include <bolter/services/service_runtime.hpp>
#include <bolter/transport/transport.hpp>
#include <chrono>
#include <filesystem>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "process_support.hpp"

namespace {

namespace fs = std::filesystem;
namespace bt = bolter::transport;
namespace bs = bolter::services;
namespace msg = bolter::msg;
using bolter::recorder::testing::Child;
using bolter::recorder::testing::fresh_dir;
using namespace std::chrono_literals;

const std::string kController = BOLTER_CONTROLLER_BINARY;
const std::string kSource = BOLTER_SOURCE_DIR_PATH;

struct Seen {
  std::mutex m;
  std::vector<msg::ControllerStatus> statuses;
  bool any(int joint, msg::ControllerMode mode, std::string* message = nullptr) {
    std::lock_guard l(m);
    for (const auto& s : statuses)
      if (s.joint() == joint && s.mode() == mode) {
        if (message) *message = s.message();
        return true;
      }
    return false;
  }
};

// Every ControllerStatus heard, in `seen`.
bt::Reader<msg::ControllerStatus> status_reader(bt::Participant& p, Seen& seen) {
  return p.create_reader<msg::ControllerStatus>(
      "bolter/controller_status", bt::ReaderOptions<msg::ControllerStatus>{
                                      .on_sample = [&seen](const msg::ControllerStatus& s) {
                                        std::lock_guard l(seen.m);
                                        seen.statuses.push_back(s);
                                      }});
}

bool eventually(const std::function<bool()>& f, std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    if (f()) return true;
    std::this_thread::sleep_for(10ms);
  }
  return f();
}

TEST(ControllerLifecycle, ARefusedConfigurationIsPublishedAsFaultWithItsReason) {
  auto p = bt::Participant::create({.name = "lifecycle_test"});
  Seen seen;
  auto reader = status_reader(p, seen);
  const auto dir = fresh_dir("lifecycle-fault");
  // The paper's printed gains on eq. 1 as printed: unstable, so the controller refuses (exit 3).
  Child c({kController, "--joint", "1", "--params",
           kSource + "/tests/system/params/paper-gains-unstable.yaml"},
          dir / "controller.log");
  EXPECT_EQ(c.wait(), 3) << c.output();
  std::string message;
  EXPECT_TRUE(eventually([&] { return seen.any(1, msg::MODE_FAULT, &message); }, 2s))
      << "no MODE_FAULT status for joint 1; log:\n"
      << c.output();
  EXPECT_NE(message.find("refusing to activate"), std::string::npos) << message;
  fs::remove_all(dir);
}

TEST(ControllerLifecycle, AConnectedControllerIsInactiveUntilItComputesThenActive) {
  auto p =
      bt::Participant::create({.name = "lifecycle_test", .extra_topics = bs::per_joint_topics()});
  Seen seen;
  auto statuses = status_reader(p, seen);
  // The controller's defaults: per-joint hot-path topics, QoS "no-deadline" for both.
  const auto hot = bs::hot_path_qos("no-deadline");
  auto state = p.create_writer<msg::JointState>("bolter/joint_state/1", {.qos = hot});
  auto reference = p.create_writer<msg::ShapedReference>("bolter/reference/1", {.qos = hot});
  auto commands = p.create_reader<msg::ValveCommand>("bolter/valve_command", {.qos = hot});
  const auto dir = fresh_dir("lifecycle-active");
  Child c({kController, "--joint", "1", "--mode", "lockstep", "--params",
           kSource + "/deploy/params/joints.yaml"},
          dir / "controller.log");
  ASSERT_TRUE(c.wait_for_output("READY", 20s)) << c.output();
  // Connected, no input yet: inactive (published with the heartbeat, once a second).
  EXPECT_TRUE(eventually([&] { return seen.any(1, msg::MODE_INACTIVE); }, 3s)) << c.output();
  EXPECT_FALSE(seen.any(1, msg::MODE_ACTIVE));
  // A few lockstep ticks: reference and state of each tick; the controller answers each.
  for (std::uint64_t k = 0; k < 20; ++k) {
    msg::ShapedReference r;
    r.joint(1);
    r.header().tick(k);
    r.position(0.5);
    reference.write(r);
    msg::JointState s;
    s.joint(1);
    s.header().tick(k);
    s.position(0.5);
    state.write(s);
    std::this_thread::sleep_for(5ms);
  }
  msg::ValveCommand command;
  EXPECT_TRUE(eventually([&] { return commands.take(command); }, 2s)) << "no valve command; log:\n"
                                                                      << c.output();
  EXPECT_TRUE(eventually([&] { return seen.any(1, msg::MODE_ACTIVE); }, 3s)) << c.output();
  c.signal(SIGTERM);
  EXPECT_EQ(c.wait(), 0) << c.output();
  fs::remove_all(dir);
}

}  // namespace
