// A shaper change (bolter/parameter_change, CHANGE_SHAPER) against a real bolter-shaper process
// over real DDS (its own network namespace under ctest): the test is the planner (a setpoint per
// tick for joint 1) and reads the shaped references. An invalid request is refused with the
// reason in ShaperStatus and changes nothing; a valid one is staged for its tick, answered with
// the tick it took effect at and the new design, and every reference equals the offline channel
// (the file's shaper, switched at that tick); at the switching tick it is the old shaper's.
#include <gtest/gtest.h>

#include <bolter/services/joint_setup.hpp>
#include <bolter/services/parameter_change.hpp>
#include <bolter/services/service_runtime.hpp>
#include <bolter/transport/transport.hpp>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <filesystem>
#include <limits>
#include <map>
#include <mutex>
#include <string>

#include "bolter/config/params.hpp"
#include "bolter/loop/shaper_channel.hpp"
#include "process_support.hpp"

namespace {

namespace fs = std::filesystem;
namespace bt = bolter::transport;
namespace bs = bolter::services;
namespace msg = bolter::msg;
using bolter::recorder::testing::Child;
using bolter::recorder::testing::fresh_dir;
using namespace std::chrono_literals;

const std::string kShaper = BOLTER_SHAPER_BINARY;
const std::string kParams = std::string(BOLTER_SOURCE_DIR_PATH) + "/deploy/params/joints.yaml";

double setpoint_at(std::uint64_t k) { return 0.5 + 0.1 * (1.0 - std::cos(0.01 * double(k))); }

TEST(ShaperChangeDds, AnInvalidChangeIsRefusedAndAValidOneTakesOverAtItsTickWithoutAStep) {
  auto p = bt::Participant::create({.name = "shaper_change_test"});
  std::mutex m;
  std::condition_variable cv;
  std::map<std::uint64_t, double> refs;
  std::map<std::pair<std::uint64_t, int>, msg::ShaperStatus> answers;
  auto setpoints =
      p.create_writer<msg::JointSetpoint>("bolter/setpoint", {.qos = bs::hot_path_qos("reliable")});
  auto changes = p.create_writer<msg::ParameterChange>("bolter/parameter_change");
  auto references = p.create_reader<msg::ShapedReference>(
      "bolter/reference",
      bt::ReaderOptions<msg::ShapedReference>{.qos = bs::hot_path_qos("no-deadline"),
                                              .on_sample = [&](const msg::ShapedReference& r) {
                                                std::lock_guard l(m);
                                                refs.try_emplace(r.header().tick(), r.position());
                                                cv.notify_all();
                                              }});
  auto statuses = p.create_reader<msg::ShaperStatus>(
      "bolter/shaper_status",
      bt::ReaderOptions<msg::ShaperStatus>{.on_sample = [&](const msg::ShaperStatus& s) {
        std::lock_guard l(m);
        if (s.change_id() != 0) answers[{s.change_id(), s.change_result()}] = s;
        cv.notify_all();
      }});
  const auto dir = fresh_dir("shaper-change");
  Child shaper({kShaper, "--params", kParams, "--joints", "1", "--topics", "keyed"},
               dir / "shaper.log");
  ASSERT_TRUE(shaper.wait_for_output("READY", 20s)) << shaper.output();
  ASSERT_TRUE(setpoints.wait_for_matched(1, 10s) && changes.wait_for_matched(1, 10s) &&
              references.wait_for_matched(1, 10s) && statuses.wait_for_matched(1, 10s));
  const auto drive = [&](std::uint64_t from, std::uint64_t to) {
    for (std::uint64_t k = from; k < to; ++k) {
      msg::JointSetpoint s;
      s.joint(1);
      s.header().tick(k);
      s.position(setpoint_at(k));
      std::unique_lock l(m);
      for (int tries = 0; !refs.count(k); ++tries) {  // re-sent: the shaper repeats its answer
        if (tries == 50) return false;
        l.unlock();
        setpoints.write(s);
        l.lock();
        cv.wait_for(l, 100ms, [&] { return refs.count(k) > 0; });
      }
    }
    return true;
  };
  const auto answer = [&](std::uint64_t id, msg::ChangeResult r) {
    std::unique_lock l(m);
    cv.wait_for(l, 5s, [&] { return answers.count({id, r}) > 0; });
    return answers.count({id, r}) ? std::optional(answers.at({id, r})) : std::nullopt;
  };
  msg::ParameterChange c;
  c.joint(1);
  c.kind(msg::CHANGE_SHAPER);
  c.source("shaper_change_test");
  constexpr std::uint64_t kSwitch = 150, kEnd = 400;
  ASSERT_TRUE(drive(1, 50)) << shaper.output();
  c.request_id(1);
  c.shaper_type("zv");
  c.omega_rad_s(std::numeric_limits<double>::quiet_NaN());
  c.zeta(0.1);
  changes.write(c);
  const auto refused = answer(1, msg::CHANGE_REFUSED);
  ASSERT_TRUE(refused) << shaper.output();
  EXPECT_NE(refused->change_reason().to_string().find("omega must be a finite number"),
            std::string::npos)
      << refused->change_reason().to_string();
  ASSERT_TRUE(drive(50, 100));
  c.request_id(2);
  c.omega_rad_s(15.0);
  c.at_tick(kSwitch);
  changes.write(c);
  const auto pending = answer(2, msg::CHANGE_PENDING);
  ASSERT_TRUE(pending) << shaper.output();
  EXPECT_EQ(pending->change_tick(), kSwitch);
  ASSERT_TRUE(drive(100, kEnd));
  const auto accepted = answer(2, msg::CHANGE_ACCEPTED);
  ASSERT_TRUE(accepted) << shaper.output();
  EXPECT_EQ(accepted->change_tick(), kSwitch);
  EXPECT_EQ(accepted->shaper_type().to_string(), "zv");
  EXPECT_EQ(accepted->omega_rad_s(), 15.0);
  EXPECT_EQ(accepted->amplitudes().size(), 2u);

  // Offline: the file's shaper for joint 1, and the same change through the channel.
  const auto setup =
      bs::joint_setup(bolter::config::load_params(kParams).joint(1), bs::WithShaper::kYes);
  ASSERT_TRUE(setup.shaper);
  const auto next = bs::evaluate_shaper_change(setup, {"zv", false, 15.0, 0.1});
  ASSERT_TRUE(next.accepted) << next.reason;
  bolter::loop::ShaperChannel offline(bolter::shaping::SampledShaper(*setup.shaper, setup.ts_s));
  bolter::loop::ShaperChannel old_only(bolter::shaping::SampledShaper(*setup.shaper, setup.ts_s));
  std::optional<bolter::shaping::SampledShaper> staged(
      bolter::shaping::SampledShaper(*next.shaper, setup.ts_s));
  offline.stage(staged, kSwitch, std::exp(-setup.ts_s / 0.05));
  std::lock_guard l(m);
  for (std::uint64_t k = 1; k < kEnd; ++k) {
    const auto want = offline.on_setpoint(k, setpoint_at(k));
    const auto old = old_only.on_setpoint(k, setpoint_at(k));
    ASSERT_NEAR(refs.at(k), want->position, 1e-12) << "tick " << k;
    if (k == kSwitch) {
      EXPECT_NEAR(refs.at(k), old->position, 1e-12) << "a step at the switch";
    }
  }
  EXPECT_GT(std::abs(refs.at(kSwitch + 100) - old_only.last()->position), 0.0);
  shaper.signal(SIGTERM);
  EXPECT_EQ(shaper.wait(), 0) << shaper.output();
  fs::remove_all(dir);
}

}  // namespace
