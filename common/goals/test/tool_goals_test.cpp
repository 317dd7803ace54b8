// The tool-space goals of the goal language: drill-at, approach, retract (README.md): their
// fields, canonical text, message (idl/bolter.idl: target[] carries the tool pose), and the
// error for each way of getting them wrong.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <limits>

#include "bolter/goals/goals.hpp"

namespace bolter::goals {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

Goal ok(std::string_view text) {
  GoalResult r = parse(text);
  EXPECT_TRUE(r.error.empty()) << text << ": " << r.error;
  return r.goal.value_or(Goal{});
}

std::string error_of(std::string_view text) {
  GoalResult r = parse(text);
  EXPECT_FALSE(r.goal.has_value()) << text;
  return r.error;
}

TEST(DrillAt, ReadsAPointAndAnOptionalDirectionThatDefaultsToUp) {
  Goal g = ok("drill-at 2.4 -1.5 3.0");
  EXPECT_EQ(g.kind, Kind::kToolPose);
  EXPECT_THAT(g.tool_position, ElementsAre(2.4, -1.5, 3.0));
  EXPECT_THAT(g.tool_direction, ElementsAre(0.0, 0.0, 1.0));  // README: the default is up
  g = ok("drill-at 2.4 -1.5 3.0 0 -0.5 1 duration 4");
  EXPECT_THAT(g.tool_direction, ElementsAre(0.0, -0.5, 1.0));
  EXPECT_EQ(g.duration, 4.0);
}

TEST(FeedGoals, ApproachIsIntoTheHoleAndRetractOutOfIt) {
  EXPECT_EQ(ok("approach 0.3").kind, Kind::kFeed);
  EXPECT_EQ(ok("approach 0.3").feed, 0.3);
  EXPECT_EQ(ok("retract 0.3").feed, -0.3);
}

TEST(ToolGoals, FormatParsesBackToTheSameGoal) {
  for (const char* text : {"drill-at 2.4 -1.5 3", "drill-at 1 2 3 0.1 0.2 0.9 duration 2.5",
                           "approach 0.25", "retract 1e-3"}) {
    const Goal g = ok(text);
    EXPECT_EQ(ok(format(g)), g) << text;
  }
  EXPECT_EQ(format(ok("drill-at 2.4 -1.5 3")), "drill-at 2.4 -1.5 3 0 0 1");
  EXPECT_EQ(format(ok("retract 0.3")), "retract 0.3");
}

TEST(ToolGoals, ErrorsNameTheProblem) {
  EXPECT_THAT(error_of("drill-at 1 2"), HasSubstr("drill-at needs X Y Z [DX DY DZ]"));
  EXPECT_THAT(error_of("drill-at 1 2 3 4"), HasSubstr("got 4 numbers"));
  EXPECT_EQ(error_of("drill-at 1 two 3"), "drill-at y: 'two' is not a number");
  EXPECT_EQ(error_of("drill-at 1 2 3 0 0 0"),
            "drill-at: the feed direction 0 0 0 has no direction");
  EXPECT_THAT(error_of("drill-at 1 2 3 slowly 2"), HasSubstr("got 5 numbers"));
  EXPECT_EQ(error_of("approach"), "approach needs one DISTANCE (m along the feed axis, > 0)");
  EXPECT_EQ(error_of("retract -0.1"),
            "retract distance: must be > 0 m (retract moves out of the hole)");
  EXPECT_EQ(error_of("approach 0.1 0.2"),
            "approach needs one DISTANCE (m along the feed axis, > 0)");
  EXPECT_TRUE(is_goal_command("drill-at"));
  EXPECT_THAT(std::string(goal_commands()), HasSubstr("drill-at, approach, retract"));
  EXPECT_THAT(std::string(help_text()), HasSubstr("drill-at X Y Z [DX DY DZ]"));
}

TEST(ToolGoals, MessageCarriesThePoseInTargetAndReadsBack) {
  msg::OperatorGoal m = to_message(ok("drill-at 2.4 -1.5 3 0 0.1 1 duration 3"));
  EXPECT_EQ(m.kind(), msg::GOAL_TOOL_POSE);
  EXPECT_THAT(m.target(), ElementsAre(2.4, -1.5, 3.0, 0.0, 0.1, 1.0));
  EXPECT_EQ(m.duration_s(), 3.0);
  m = to_message(ok("retract 0.3"));
  EXPECT_EQ(m.kind(), msg::GOAL_FEED);
  EXPECT_EQ(m.target()[0], -0.3);
  for (const char* text :
       {"drill-at 2.4 -1.5 3 0 0.1 1 duration 3", "approach 0.3", "retract 0.3"}) {
    const GoalResult back = from_message(to_message(ok(text)));
    ASSERT_TRUE(back.goal.has_value()) << text << ": " << back.error;
    EXPECT_EQ(*back.goal, ok(text)) << text;
  }
}

TEST(ToolGoals, MessageFieldsTextCannotHoldAreErrors) {
  msg::OperatorGoal m = to_message(ok("drill-at 1 2 3"));
  m.target()[4] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(from_message(m).error, "target[4]: inf is not a finite number");
  m.target()[3] = m.target()[4] = m.target()[5] = 0.0;
  EXPECT_EQ(from_message(m).error, "target[3..5]: the feed direction 0 0 0 has no direction");
  m = to_message(ok("approach 0.1"));
  m.target()[0] = 0.0;
  EXPECT_EQ(from_message(m).error, "target[0]: a feed distance of 0 m moves nothing");
}

}  // namespace
}  // namespace bolter::goals
