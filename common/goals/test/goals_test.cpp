// The goal language: every goal, its canonical text, its message, and the error for each way of
// getting it wrong (each quoting the offending word). Expected values follow README.md.
#include "bolter/goals/goals.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace bolter::goals {
namespace {

using ::testing::ElementsAre;

const std::vector<std::string> kNames = {"boom_lift", "boom_swing", "boom_extend",
                                         "feed",      "roll",       "tilt"};

Goal ok(std::string_view text) {
  GoalResult r = parse(text, kNames);
  EXPECT_TRUE(r.error.empty()) << text << ": " << r.error;
  EXPECT_TRUE(r.goal.has_value()) << text;
  return r.goal.value_or(Goal{});
}

std::string error_of(std::string_view text, JointNames names = kNames) {
  GoalResult r = parse(text, names);
  EXPECT_FALSE(r.goal.has_value()) << text;
  return r.error;
}

TEST(MoveGoal, ReadsSixTargetsAndAnOptionalDuration) {
  Goal g = ok("move 0.1 0.2 0.3 0.4 0.5 0.6");
  EXPECT_EQ(g.kind, Kind::kMove);
  EXPECT_THAT(g.targets, ElementsAre(0.1, 0.2, 0.3, 0.4, 0.5, 0.6));
  EXPECT_EQ(g.duration, 0.0);
  EXPECT_EQ(ok("  move 1 2 3 4 5 6   duration 2.5  # slowly").duration, 2.5);
}

TEST(PoseGoal, ReadsANameAndAnOptionalDuration) {
  Goal g = ok("pose drill duration 4");
  EXPECT_EQ(g.kind, Kind::kPose);
  EXPECT_EQ(g.pose, "drill");
  EXPECT_EQ(g.duration, 4.0);
}

TEST(JogGoal, AcceptsAJointByIdOrByName) {
  EXPECT_EQ(ok("jog 3 -0.05").joint, 3);
  Goal g = ok("jog boom_extend -0.05 for 0.4");
  EXPECT_EQ(g.kind, Kind::kJog);
  EXPECT_EQ(g.joint, 3);
  EXPECT_EQ(g.velocity, -0.05);
  EXPECT_EQ(g.jog_seconds, 0.4);
  EXPECT_EQ(ok("jog tilt 0.1").joint, 6);
  EXPECT_EQ(ok("jog 1 0.1").jog_seconds, 0.0);
}

TEST(JogGoal, ReadsTheLegacyBareSecondsAsFor) {
  EXPECT_EQ(ok("jog boom_lift 0.1 2"), ok("jog 1 0.1 for 2"));
}

TEST(SimpleGoals, StopHoldAndEstop) {
  EXPECT_EQ(ok("stop").kind, Kind::kStop);
  EXPECT_EQ(ok("hold").kind, Kind::kHold);
  EXPECT_TRUE(ok("estop on").engage);
  EXPECT_EQ(ok("estop off").kind, Kind::kEstop);
  EXPECT_FALSE(ok("estop off").engage);
}

TEST(Format, WritesTheCanonicalText) {
  EXPECT_EQ(format(ok("move 0.60 0.30 0.70 0.35 0.80 0.50")), "move 0.6 0.3 0.7 0.35 0.8 0.5");
  EXPECT_EQ(format(ok("move 1 2 3 4 5 6 duration 1.0")), "move 1 2 3 4 5 6 duration 1");
  EXPECT_EQ(format(ok("pose  home")), "pose home");
  EXPECT_EQ(format(ok("pose home duration 2.50")), "pose home duration 2.5");
  EXPECT_EQ(format(ok("jog boom_extend -0.050 0.4")), "jog 3 -0.05 for 0.4");
  EXPECT_EQ(format(ok("jog 6 1e-3")), "jog 6 0.001");
  EXPECT_EQ(format(ok("stop")), "stop");
  EXPECT_EQ(format(ok("hold # there")), "hold");
  EXPECT_EQ(format(ok("estop on")), "estop on");
  EXPECT_EQ(format(ok("estop off")), "estop off");
}

TEST(Format, ParsesBackToTheSameGoal) {
  for (const char* text : {"move 0.1 0.2 0.30000000000000004 -1e-9 5 6 duration 0.25", "pose mid",
                           "pose a.b-c_9 duration 3", "jog 2 0.1", "jog roll -0.7 for 1.5", "stop",
                           "hold", "estop on", "estop off"}) {
    const Goal g = ok(text);
    EXPECT_EQ(ok(format(g)), g) << text;
    EXPECT_EQ(format(ok(format(g))), format(g)) << text;
  }
}

// A line and the exact error it must give.
struct ErrorCase {
  const char* text;
  const char* error;
};

TEST(Errors, NameTheOffendingWord) {
  const ErrorCase cases[] = {
      {"move 0.1 0.2 x 0.4 0.5 0.6", "move joint 3: 'x' is not a number"},
      {"move 0.1 0.2 0.3 0.4 0.5 nan", "move joint 6: 'nan' is not a finite number"},
      {"move 1 2 3 4 5 6 speed 2", "move: unexpected 'speed' (optional: duration SECONDS)"},
      {"move 1 2 3 4 5 6 7", "move needs six positions (m, joints 1..6), got 7"},
      {"move 1 2 3 4 5 6 duration 1 extra",
       "move: unexpected 'duration' (optional: duration SECONDS)"},
      {"move 1 2 3 4 5 6 duration soon", "move duration: 'soon' is not a number"},
      {"pose home slowly", "pose: unexpected 'slowly' (optional: duration SECONDS)"},
      {"pose ho/me",
       "pose: 'ho/me' is not a pose name (letters, digits, '_', '.', '-'; at most 64 "
       "characters)"},
      {"jog 3 fast", "jog velocity: 'fast' is not a number"},
      {"jog elbow 0.1",
       "jog: unknown joint 'elbow' (1..6 or boom_lift, boom_swing, boom_extend, feed, roll, "
       "tilt)"},
      {"jog 7 0.1",
       "jog: unknown joint '7' (1..6 or boom_lift, boom_swing, boom_extend, feed, roll, "
       "tilt)"},
      {"jog 3 0.1 for later", "jog seconds: 'later' is not a number"},
      {"jog 3 0.1 for 2 more", "jog: unexpected 'more' (optional: for SECONDS)"},
      {"jog 3 0.1 during 2", "jog: unexpected 'during' (optional: for SECONDS)"},
      {"stop now", "stop takes no arguments, got 'now'"},
      {"hold still", "hold takes no arguments, got 'still'"},
      {"estop yes", "estop needs on or off, got 'yes'"},
      {"estop on now", "estop: unexpected 'now' (estop on|off)"},
      {"fly 1 2",
       "unknown command 'fly' (goals: move, pose, jog, stop, hold, estop, drill-at, approach, "
       "retract)"},
  };
  for (const auto& c : cases) EXPECT_EQ(error_of(c.text), c.error) << c.text;
}

TEST(Errors, SayWhatIsMissingOrOutOfRange) {
  const ErrorCase cases[] = {
      {"move 0.1 0.2 0.3 0.4 0.5", "move needs six positions (m, joints 1..6), got 5"},
      {"move 1 2 3 4 5 6 duration 0",
       "move duration: must be > 0 s (omit it to move as fast as the limits allow)"},
      {"pose", "pose needs a pose name"},
      {"jog 3", "jog needs JOINT VELOCITY [for SECONDS]"},
      {"jog 3 0", "jog velocity: must not be 0 (m/s, signed)"},
      {"jog 3 0.1 for", "jog: 'for' needs SECONDS"},
      {"jog 3 0.1 0", "jog seconds: must be > 0 (omit it to jog to the limit)"},
      {"estop", "estop needs on or off"},
      {"  # only a comment",
       "no goal (goals: move, pose, jog, stop, hold, estop, drill-at, approach, retract)"},
  };
  for (const auto& c : cases) EXPECT_EQ(error_of(c.text), c.error) << c.text;
}

TEST(Errors, JointNamesNeedTheParameterFile) {
  EXPECT_EQ(error_of("jog boom_lift 0.1", {}),
            "jog: joint 'boom_lift' is not one of 1..6 (joint names need the joints' parameter "
            "file)");
  EXPECT_EQ(parse("jog 6 0.1").goal->joint, 6);
}

TEST(Message, CarriesEveryFieldOfTheGoal) {
  msg::OperatorGoal m = to_message(ok("move 0.1 0.2 0.3 0.4 0.5 0.6 duration 2"));
  EXPECT_EQ(m.kind(), msg::GOAL_MOVE_JOINTS);
  EXPECT_THAT(m.target(), ElementsAre(0.1, 0.2, 0.3, 0.4, 0.5, 0.6));
  EXPECT_EQ(m.duration_s(), 2.0);
  m = to_message(ok("pose drill duration 3"));
  EXPECT_EQ(m.kind(), msg::GOAL_NAMED_POSE);
  EXPECT_EQ(m.pose_name().to_string(), "drill");
  EXPECT_EQ(m.duration_s(), 3.0);
  m = to_message(ok("jog feed -0.2 for 1.5"));
  EXPECT_EQ(m.kind(), msg::GOAL_JOG);
  EXPECT_EQ(m.jog_joint(), 4);
  EXPECT_EQ(m.jog_velocity(), -0.2);
  EXPECT_EQ(m.jog_duration_s(), 1.5);
  EXPECT_EQ(to_message(ok("stop")).kind(), msg::GOAL_STOP);
  EXPECT_EQ(to_message(ok("hold")).kind(), msg::GOAL_HOLD);
  EXPECT_THROW(to_message(ok("estop on")), std::invalid_argument);
}

TEST(Message, ReadsBackToTheSameGoal) {
  for (const char* text : {"move 0.1 0.2 0.3 0.4 0.5 0.6 duration 2", "pose mid", "jog 2 0.1",
                           "jog roll -0.7 for 1.5", "stop", "hold"}) {
    const GoalResult back = from_message(to_message(ok(text)));
    ASSERT_TRUE(back.goal.has_value()) << text << ": " << back.error;
    EXPECT_EQ(*back.goal, ok(text)) << text;
  }
}

TEST(Message, FieldsTextCannotHoldAreErrorsNamingTheField) {
  msg::OperatorGoal m = to_message(ok("move 1 2 3 4 5 6"));
  m.target()[2] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(from_message(m).error, "target[2]: nan is not a finite number");
  m = to_message(ok("pose home"));
  m.pose_name("two\nlines\\\xff");
  EXPECT_EQ(from_message(m).error, R"(pose_name: 'two\x0alines\\\xff' is not a pose name)");
  m.pose_name("home");
  m.duration_s(-1);
  EXPECT_EQ(from_message(m).error, "duration_s: -1 is negative");
  m = to_message(ok("jog 1 0.1"));
  m.jog_duration_s(std::numeric_limits<double>::infinity());
  EXPECT_EQ(from_message(m).error, "jog_duration_s: inf is not a finite number");
  m.kind(static_cast<msg::GoalKind>(9));
  EXPECT_EQ(from_message(m).error, "kind: 9 is not a goal kind");
}

TEST(Message, KeepsAJointOutOfRangeForThePlannerToJudge) {
  msg::OperatorGoal m = to_message(ok("jog 1 0.1"));
  m.jog_joint(7);
  ASSERT_TRUE(from_message(m).goal.has_value());
  EXPECT_EQ(format(*from_message(m).goal), "jog 7 0.1");
}

TEST(StateName, IsTheIdlEnumeratorInLowerCase) {
  EXPECT_EQ(state_name(msg::GOAL_ACCEPTED), "accepted");
  EXPECT_EQ(state_name(msg::GOAL_REJECTED), "rejected");
  EXPECT_EQ(state_name(msg::GOAL_ACTIVE), "active");
  EXPECT_EQ(state_name(msg::GOAL_COMPLETED), "completed");
  EXPECT_EQ(state_name(msg::GOAL_STOPPED), "stopped");
  EXPECT_EQ(state_name(static_cast<msg::GoalState>(17)), "?");
}

}  // namespace
}  // namespace bolter::goals
