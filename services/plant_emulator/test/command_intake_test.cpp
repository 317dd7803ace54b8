#include "bolter/plant_emulator/command_intake.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <thread>

namespace pe = bolter::plant_emulator;

TEST(LockstepCollector, CompletesOnlyWithAllSixCommandsOfTheCurrentTick) {
  pe::LockstepCollector c;
  c.begin(7);
  for (int j = 1; j <= 5; ++j)
    EXPECT_EQ(c.offer(j, {7, 0.1 * j, false}), pe::LockstepCollector::Offer::kAccepted);
  EXPECT_FALSE(c.complete());
  EXPECT_EQ(c.offer(6, {6, 0.0, false}), pe::LockstepCollector::Offer::kOtherTick);
  EXPECT_EQ(c.offer(3, {7, 9.0, false}), pe::LockstepCollector::Offer::kDuplicate);
  EXPECT_EQ(c.offer(0, {7, 0.0, false}), pe::LockstepCollector::Offer::kBadJoint);
  EXPECT_FALSE(c.complete());
  EXPECT_EQ(c.offer(6, {7, 0.6, false}), pe::LockstepCollector::Offer::kAccepted);
  EXPECT_TRUE(c.complete());
  EXPECT_DOUBLE_EQ(c.input(3).spool, 0.3);  // the duplicate did not overwrite
  c.begin(8);
  EXPECT_FALSE(c.complete());
}

TEST(ValveGuard, HoldsTheLastCommandUpToTheTimeoutThenCentres) {
  constexpr int kTimeout = 3;
  pe::ValveGuard g(kTimeout);
  // Before any command the valve is centred, without a timeout flag.
  auto d = g.decide(std::nullopt);
  EXPECT_EQ(d.flags, pe::kValveHeld);
  d = g.decide(pe::ValveInput{0, 0.4, false});
  EXPECT_DOUBLE_EQ(d.spool, 0.4);
  EXPECT_EQ(d.flags, 0u);
  for (int i = 1; i <= kTimeout; ++i) {
    d = g.decide(std::nullopt);
    EXPECT_DOUBLE_EQ(d.spool, 0.4) << i;  // zero-order hold of the latest command
  }
  d = g.decide(std::nullopt);  // the 4th tick without a command
  EXPECT_DOUBLE_EQ(d.spool, 0.0);
  EXPECT_EQ(d.flags, pe::kValveHeld | pe::kCommandTimeout);
  EXPECT_EQ(g.counters().timeouts, 1u);
  d = g.decide(pe::ValveInput{5, -0.2, false});  // commands resume: released
  EXPECT_DOUBLE_EQ(d.spool, -0.2);
}

TEST(ValveGuard, RejectsNonFiniteAndOutOfRangeCommandsAndHonoursHold) {
  pe::ValveGuard g(3);
  g.decide(pe::ValveInput{0, 0.5, false});
  auto d = g.decide(pe::ValveInput{1, std::numeric_limits<double>::quiet_NaN(), false});
  EXPECT_DOUBLE_EQ(d.spool, 0.0);
  EXPECT_EQ(d.flags, pe::kValveHeld | pe::kCommandInvalid);
  d = g.decide(std::nullopt);  // after a rejected command nothing old is held
  EXPECT_DOUBLE_EQ(d.spool, 0.0);
  d = g.decide(pe::ValveInput{3, 1.5, false});
  EXPECT_EQ(d.flags & pe::kCommandInvalid, pe::kCommandInvalid);
  d = g.decide(pe::ValveInput{4, 0.7, true});
  EXPECT_DOUBLE_EQ(d.spool, 0.0);
  EXPECT_EQ(d.flags, pe::kValveHeld);
  d = g.decide(pe::ValveInput{5, -1.0, false});
  EXPECT_EQ(d.flags, pe::kSpoolSaturated);
  EXPECT_EQ(g.counters().invalid, 2u);
}

TEST(CommandMailbox, ReaderNeverSeesATornCommand) {
  pe::CommandMailbox box;
  EXPECT_FALSE(box.load().has_value());
  constexpr std::uint64_t kWrites = 200000;
  // Every write has spool = tick / kWrites and hold = tick odd: a torn read breaks the relation.
  std::thread writer([&] {
    for (std::uint64_t k = 1; k <= kWrites; ++k)
      box.store({k, static_cast<double>(k) / kWrites, (k & 1u) != 0});
  });
  std::uint64_t last_version = 0;
  bool consistent = true;
  for (int i = 0; i < 200000; ++i) {
    const auto s = box.load();
    if (!s) continue;
    consistent &= s->input.spool == static_cast<double>(s->input.state_tick) / kWrites;
    consistent &= s->input.hold == ((s->input.state_tick & 1u) != 0);
    consistent &= s->version >= last_version && s->version == s->input.state_tick;
    last_version = s->version;
  }
  writer.join();
  EXPECT_TRUE(consistent);
  EXPECT_EQ(box.load()->version, kWrites);
}
