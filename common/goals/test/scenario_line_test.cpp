// Scenario lines ("T GOAL [expect-reject]", "T end"), the legacy forms of the launcher's and
// the console's files, and the fixed point format(parse(x)) over every shipped scenario line.
#include "bolter/goals/scenario_line.hpp"

#include <bolter/config/params.hpp>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace bolter::goals {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

ScenarioLine ok(std::string_view text) {
  LineResult r = parse_scenario_line(text);
  EXPECT_TRUE(r.error.empty()) << text << ": " << r.error;
  EXPECT_TRUE(r.line.has_value()) << text;
  return r.line.value_or(ScenarioLine{});
}

std::string error_of(std::string_view text) {
  LineResult r = parse_scenario_line(text);
  EXPECT_FALSE(r.line.has_value()) << text;
  return r.error;
}

TEST(ScenarioLine, IsATimeAndAGoal) {
  const ScenarioLine l = ok("0.5 pose home duration 2");
  EXPECT_EQ(l.time_s, 0.5);
  ASSERT_TRUE(l.goal.has_value());
  EXPECT_EQ(l.goal->kind, Kind::kPose);
  EXPECT_EQ(l.goal->pose, "home");
  EXPECT_EQ(l.goal->duration, 2.0);
  EXPECT_FALSE(l.expect_reject);
}

TEST(ScenarioLine, MayExpectARejection) {
  const ScenarioLine l = ok("0.08  move 5 0.45 0.20 0.45 0.45 0.20 expect-reject");
  EXPECT_TRUE(l.expect_reject);
  EXPECT_EQ(l.goal->targets[0], 5.0);
  EXPECT_EQ(format(l), "0.08 move 5 0.45 0.2 0.45 0.45 0.2 expect-reject");
  // The word alone, with or without an arm, is a time with nothing to reject.
  EXPECT_THAT(error_of("0 expect-reject"), HasSubstr("expect-reject needs a goal before it"));
  EXPECT_THAT(error_of("0 left: expect-reject"), HasSubstr("expect-reject needs a goal before it"));
}

TEST(ScenarioLine, EndClosesTheScenario) {
  const ScenarioLine l = ok("13.5 end");
  EXPECT_EQ(l.time_s, 13.5);
  EXPECT_FALSE(l.goal.has_value());
  EXPECT_EQ(format(l), "13.5 end");
  EXPECT_EQ(error_of("1 end now"), "end takes no arguments, got 'now'");
  EXPECT_EQ(error_of("1 end expect-reject"), "end takes no arguments, got 'expect-reject'");
}

TEST(ScenarioLine, PlanAndConfirmAnswerABoltingPlan) {
  const ScenarioLine p = ok("3 plan ../plans/roof-3x3.yaml");
  EXPECT_EQ(p.plan, "../plans/roof-3x3.yaml");
  EXPECT_FALSE(p.is_end());
  EXPECT_EQ(format(p), "3 plan ../plans/roof-3x3.yaml");
  EXPECT_TRUE(ok("3.5 confirm").confirm);
  EXPECT_EQ(format(ok("3.5 confirm")), "3.5 confirm");
  EXPECT_TRUE(ok("9 end").is_end());
  EXPECT_EQ(error_of("3 plan"), "plan needs one FILE (a bolting plan, common/bolting)");
  EXPECT_EQ(error_of("3 confirm now"), "confirm takes no arguments, got 'now'");
  EXPECT_EQ(error_of("3 confirm expect-reject"), "confirm takes no arguments, got 'expect-reject'");
}

TEST(ScenarioLine, MayNameTheArmItsGoalIsFor) {
  const ScenarioLine l = ok("1.5 left: pose drill expect-reject");
  EXPECT_EQ(l.arm, "left");
  ASSERT_TRUE(l.goal.has_value());
  EXPECT_EQ(l.goal->pose, "drill");
  EXPECT_TRUE(l.expect_reject);
  EXPECT_EQ(format(l), "1.5 left: pose drill expect-reject");
  EXPECT_EQ(ok("1.5 pose drill").arm, "");  // every arm
  EXPECT_THAT(error_of("2 left:"), HasSubstr("'left:' needs a goal, plan or confirm after it"));
  EXPECT_THAT(error_of("2 left: end"), HasSubstr("end is every boom's"));
}

TEST(ScenarioLine, APlanAndItsConfirmationsMayNameTheirArm) {
  const ScenarioLine p = ok("6 left: plan ../plans/roof-3x3-left.yaml");
  EXPECT_EQ(p.arm, "left");
  EXPECT_EQ(p.plan, "../plans/roof-3x3-left.yaml");
  EXPECT_EQ(format(p), "6 left: plan ../plans/roof-3x3-left.yaml");
  const ScenarioLine c = ok("7.5 right: confirm");
  EXPECT_EQ(c.arm, "right");
  EXPECT_TRUE(c.confirm);
  EXPECT_EQ(format(c), "7.5 right: confirm");
  EXPECT_EQ(error_of("6 left: plan"), "plan needs one FILE (a bolting plan, common/bolting)");
}

TEST(ScenarioLine, BlankAndCommentLinesAreNothing) {
  for (const char* text : {"", "   ", "# demo", "  # indented"}) {
    const LineResult r = parse_scenario_line(text);
    EXPECT_FALSE(r.line.has_value()) << text;
    EXPECT_TRUE(r.error.empty()) << text;
  }
}

TEST(ScenarioLine, ReadsTheLauncherAndConsoleJogForms) {
  // The launcher's files wrote "for S", the console's the bare seconds.
  EXPECT_EQ(ok("0.05  jog 3 -0.05 for 0.03"), ok("0.05 jog 3 -0.05 0.03"));
  EXPECT_EQ(format(ok("0.05 jog 3 -0.05 0.03")), "0.05 jog 3 -0.05 for 0.03");
  EXPECT_EQ(format(ok("0.0 move 0.20 0.45 0.20 0.45 0.45 0.20 duration 1.0")),
            "0 move 0.2 0.45 0.2 0.45 0.45 0.2 duration 1");
}

TEST(ScenarioLine, AcceptsJointNamesWhenGiven) {
  const std::vector<std::string> names = {"a", "b", "c", "d", "e", "f"};
  const LineResult r = parse_scenario_line("1 jog e 0.1", names);
  ASSERT_TRUE(r.line.has_value()) << r.error;
  EXPECT_EQ(r.line->goal->joint, 5);
}

TEST(ScenarioLine, ErrorsNameTheOffendingWordAndHowToWriteTheLine) {
  EXPECT_EQ(error_of("pose home"),
            "time: 'pose' is not a number (a scenario line is 'TIME GOAL', e.g. '0.5 pose home', "
            "or 'TIME end')");
  EXPECT_EQ(error_of("-1 hold"), "time: '-1' is negative");
  EXPECT_THAT(error_of("inf hold"), HasSubstr("time: 'inf' is not a finite number"));
  EXPECT_EQ(error_of("2.5"), "nothing after the time '2.5' (expected 'TIME GOAL' or 'TIME end')");
  EXPECT_EQ(error_of("0 fly"),
            "unknown command 'fly' (goals: move, pose, jog, stop, hold, estop, drill-at, approach, "
            "retract)");
  EXPECT_EQ(error_of("0 move 1 2 3 4 5 6 duration 0"),
            "move duration: must be > 0 s (omit it to move as fast as the limits allow)");
  EXPECT_EQ(error_of("0 jog 3 0.1 for 0"),
            "jog seconds: must be > 0 (omit it to jog to the limit)");
}

// Every line of every scenario file shipped in the repository: it parses (except the lines of
// the files that are wrong on purpose), and its canonical text is a fixed point.
TEST(ShippedScenarios, CanonicalTextIsAFixedPointOfEveryLine) {
  const fs::path src = BOLTER_SOURCE_DIR;
  // Scenarios may name joints as the shipped parameter file does.
  std::vector<std::string> joints;
  for (const auto& j : config::load_params((src / "deploy/params/joints.yaml").string()).joints)
    joints.push_back(j.name);
  ASSERT_EQ(joints.size(), 6u);
  std::vector<fs::path> dirs = {src / "deploy/scenarios", src / "tests/fuzz/corpus/scenario"};
  for (const auto& d : fs::directory_iterator(src / "tests"))
    if (fs::is_directory(d.path() / "scenarios")) dirs.push_back(d.path() / "scenarios");
  int files = 0, lines = 0, goals = 0;
  for (const auto& dir : dirs) {
    for (const auto& f : fs::directory_iterator(dir)) {
      ++files;
      const bool wrong_on_purpose = f.path().filename() == "bad-line.txt";
      std::ifstream in(f.path());
      int n = 0;
      for (std::string raw; std::getline(in, raw);) {
        ++n;
        const LineResult r = parse_scenario_line(raw, joints);
        const std::string where = f.path().string() + ":" + std::to_string(n);
        if (!r.line) {
          EXPECT_TRUE(r.error.empty() || wrong_on_purpose) << where << ": " << r.error;
          continue;
        }
        ++lines;
        if (r.line->goal) ++goals;
        const std::string canonical = format(*r.line);
        const LineResult again = parse_scenario_line(canonical);
        ASSERT_TRUE(again.line.has_value()) << where << ": '" << canonical << "': " << again.error;
        EXPECT_EQ(*again.line, *r.line) << where;
        EXPECT_EQ(format(*again.line), canonical) << where;
      }
    }
  }
  // The repository ships 14 scenario files (44 good lines, 30 of them goals); a test reading none
  // would prove nothing.
  EXPECT_GE(files, 14);
  EXPECT_GE(lines, 44);
  EXPECT_GE(goals, 30);
}

}  // namespace
}  // namespace bolter::goals
