#include "bolter/plant_emulator/run_control.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

namespace pe = bolter::plant_emulator;
using Cmd = pe::RunCommand;

namespace {
// Drives the control as a scheduler does, from tick `from` up to (excluding) `until`, and
// returns the first tick it has to hold before (kNone if none): the tick it would not publish.
std::uint64_t run_until_pause(pe::RunControl& c, std::uint64_t from, std::uint64_t until) {
  for (std::uint64_t k = from; k < until; ++k) {
    if (c.pause_before(k)) {
      c.enter_pause(k);
      if (!c.released(k)) return k;
      c.leave_pause(k);
    }
  }
  return pe::RunControl::kNone;
}
}  // namespace

TEST(RunControl, BreakpointHoldsUntilAResumeOfThatTick) {
  pe::RunControl c({0, 1500});
  EXPECT_EQ(run_until_pause(c, 0, 5000), 0u);
  c.apply(1, Cmd::kResume, 0);
  ASSERT_TRUE(c.released(0));
  c.leave_pause(0);
  EXPECT_EQ(run_until_pause(c, 1, 5000), 1500u);
  c.apply(2, Cmd::kResume, 1499);  // an earlier tick does not release 1500
  EXPECT_FALSE(c.released(1500));
  c.apply(3, Cmd::kResume, 1500);
  EXPECT_TRUE(c.released(1500));
}

TEST(RunControl, AResumeSentBeforeTheBreakpointReleasesItOnArrival) {
  // A plant that starts late receives the start from the topic's history.
  pe::RunControl c({0});
  c.apply(1, Cmd::kResume, 0);
  EXPECT_EQ(run_until_pause(c, 0, 100), pe::RunControl::kNone);
}

TEST(RunControl, StepToTickHoldsExactlyBeforeTheStatedTick) {
  pe::RunControl c({0});
  EXPECT_EQ(run_until_pause(c, 0, 10), 0u);
  c.apply(1, Cmd::kStepToTick, 250);
  ASSERT_TRUE(c.released(0));
  c.leave_pause(0);
  // Ticks 1..249 run; the hold is before 250, not one tick early or late.
  EXPECT_EQ(run_until_pause(c, 1, 1000), 250u);
  // Another step from there, then the target is used up and the run goes on freely.
  c.apply(2, Cmd::kStepToTick, 251);
  ASSERT_TRUE(c.released(250));
  c.leave_pause(250);
  EXPECT_EQ(run_until_pause(c, 251, 1000), 251u);
  c.apply(3, Cmd::kResume, 251);
  ASSERT_TRUE(c.released(251));
  c.leave_pause(251);
  EXPECT_EQ(run_until_pause(c, 252, 1000), pe::RunControl::kNone);
}

TEST(RunControl, StepToAPassedTickHoldsAtTheNextTick) {
  pe::RunControl c;
  EXPECT_EQ(run_until_pause(c, 0, 40), pe::RunControl::kNone);
  c.apply(1, Cmd::kStepToTick, 10);  // the plant is already at 40
  EXPECT_EQ(run_until_pause(c, 40, 100), 40u);
}

TEST(RunControl, PauseHoldsAtTheNextTickAndIgnoresResumesSentBeforeIt) {
  pe::RunControl c({0});
  c.apply(1, Cmd::kResume, 900);  // released ahead
  EXPECT_EQ(run_until_pause(c, 0, 300), pe::RunControl::kNone);
  c.apply(2, Cmd::kPause, 0);
  EXPECT_EQ(run_until_pause(c, 300, 1000), 300u);
  c.apply(3, Cmd::kResume, 300);
  EXPECT_TRUE(c.released(300));
}

TEST(RunControl, StopReleasesAPauseAndIsReported) {
  pe::RunControl c({0});
  EXPECT_EQ(run_until_pause(c, 0, 10), 0u);
  EXPECT_FALSE(c.stop_requested());
  c.apply(1, Cmd::kStop, 0);
  EXPECT_TRUE(c.released(0));
  EXPECT_TRUE(c.stop_requested());
}

TEST(RunControl, CommandsAreTakenOnceInSeqOrder) {
  pe::RunControl c({0, 10});
  EXPECT_TRUE(c.apply(5, Cmd::kResume, 0));
  EXPECT_FALSE(c.apply(5, Cmd::kResume, 10));  // the same seq again: a re-delivery
  EXPECT_FALSE(c.apply(4, Cmd::kStop, 0));     // older
  EXPECT_FALSE(c.released(10));
  EXPECT_FALSE(c.stop_requested());
  EXPECT_EQ(c.newest_seq(), 5u);
}
