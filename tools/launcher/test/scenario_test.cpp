#include "bolter/launcher/scenario.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace bl = bolter::launcher;
namespace bg = bolter::goals;
using ::testing::HasSubstr;

namespace {
std::string error_of(const std::string& text) {
  try {
    bl::parse_scenario(text, "s.txt");
  } catch (const bl::ScenarioError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(Scenario, ParsesEveryCommandWithItsArguments) {
  const auto sc = bl::parse_scenario(
      "# demo\n"
      "0.0 move 0.1 0.2 0.3 0.4 0.5 0.6 duration 1.5\n"
      "1.0 pose home\n"
      "1.5 jog 3 -0.05 for 0.2\n"
      "2.0 stop   # controlled\n"
      "2.5 hold\n"
      "2.6 move 9 9 9 9 9 9 expect-reject\n"
      "3.0 end\n",
      "s.txt");
  ASSERT_EQ(sc.steps.size(), 6u);
  EXPECT_EQ(sc.steps[0].goal.kind, bg::Kind::kMove);
  EXPECT_DOUBLE_EQ(sc.steps[0].goal.targets[5], 0.6);
  EXPECT_DOUBLE_EQ(sc.steps[0].goal.duration, 1.5);
  EXPECT_EQ(sc.steps[1].goal.pose, "home");
  EXPECT_EQ(sc.steps[2].goal.joint, 3);
  EXPECT_DOUBLE_EQ(sc.steps[2].goal.velocity, -0.05);
  EXPECT_DOUBLE_EQ(sc.steps[2].goal.jog_seconds, 0.2);
  EXPECT_EQ(sc.steps[3].goal.kind, bg::Kind::kStop);
  EXPECT_EQ(sc.steps[4].goal.kind, bg::Kind::kHold);
  EXPECT_EQ(sc.steps[3].line, 5);
  EXPECT_TRUE(sc.steps[5].expect_reject);
  EXPECT_DOUBLE_EQ(sc.end_time_s, 3.0);
}

TEST(Scenario, BadLinesAreReportedWithFileAndLine) {
  EXPECT_THAT(error_of("0 move 1 2 3\n1 end\n"), HasSubstr("s.txt:1: move needs six positions"));
  EXPECT_THAT(error_of("0 fly\n1 end\n"), HasSubstr("unknown command 'fly'"));
  EXPECT_THAT(error_of("1 hold\n0.5 hold\n2 end\n"), HasSubstr("s.txt:2: time 0.5 is earlier"));
  EXPECT_THAT(error_of("0 hold\n"), HasSubstr("missing the final"));
  EXPECT_THAT(error_of("0 end\n1 hold\n"), HasSubstr("after 'end'"));
  EXPECT_THAT(error_of("0 jog 7 0.1\n1 end\n"),
              HasSubstr("s.txt:1: jog: joint '7' is not one of 1..6"));
  EXPECT_THAT(error_of("x hold\n1 end\n"), HasSubstr("s.txt:1: time: 'x' is not a number"));
  EXPECT_THAT(error_of("0 move 1 2 3 4 5 nan\n1 end\n"), HasSubstr("'nan' is not a finite"));
  EXPECT_THAT(error_of("0 move 1 2 3 4 5 6 speed 2\n1 end\n"), HasSubstr("unexpected 'speed'"));
}

TEST(Scenario, NamesJointsWhenGivenTheParameterFilesNames) {
  const std::vector<std::string> joints = {"boom_lift", "boom_swing", "boom_extend",
                                           "feed",      "roll",       "tilt"};
  const auto sc =
      bl::parse_scenario("0 jog roll 0.1 for 1\n1 jog 2 -0.1\n2 end\n", "s.txt", joints);
  ASSERT_EQ(sc.steps.size(), 2u);
  EXPECT_EQ(sc.steps[0].goal.joint, 5);
  EXPECT_EQ(sc.steps[1].goal.joint, 2);
  EXPECT_THAT(error_of("0 jog roll 0.1\n1 end\n"),
              HasSubstr("s.txt:1: jog: joint 'roll' is not one of 1..6 (joint names need"));
}

TEST(Scenario, ReadsTheLegacyJogFormsAndSaysHowToWriteOthers) {
  const auto sc =
      bl::parse_scenario("0 jog 3 -0.05 for 0.2\n0.1 jog 3 -0.05 0.2\n1 end\n", "s.txt");
  ASSERT_EQ(sc.steps.size(), 2u);
  EXPECT_EQ(sc.steps[0].goal, sc.steps[1].goal);
  // A console command file is not a scenario: each line needs its time.
  EXPECT_THAT(error_of("pose home\n1 end\n"),
              HasSubstr("s.txt:1: time: 'pose' is not a number (a scenario line is 'TIME GOAL'"));
  EXPECT_THAT(error_of("0 move 1 2 3 4 5 6 duration 0\n1 end\n"),
              HasSubstr("omit it to move as fast as the limits allow"));
  EXPECT_THAT(error_of("0 estop on\n1 end\n"), HasSubstr("s.txt:1: estop is not a scenario goal"));
}

TEST(Scenario, APlanLineIsResolvedBesideTheScenarioAndConfirmLinesFollowIt) {
  const auto sc = bl::parse_scenario("0 pose drill\n6 plan ../plans/p.yaml\n6 confirm\n9 end\n",
                                     "deploy/scenarios/s.txt");
  ASSERT_EQ(sc.steps.size(), 3u);
  EXPECT_TRUE(sc.has_plan());
  EXPECT_EQ(sc.steps[1].plan, std::filesystem::path("deploy/plans/p.yaml"));
  EXPECT_TRUE(sc.steps[2].confirm);
  EXPECT_DOUBLE_EQ(sc.end_time_s, 9.0);
}

TEST(Scenario, PlanRulesAreReportedWithFileAndLine) {
  EXPECT_THAT(error_of("0 confirm\n1 end\n"), HasSubstr("s.txt:1: confirm before any plan line"));
  EXPECT_THAT(error_of("0 plan a.yaml\n1 hold\n2 end\n"),
              HasSubstr("s.txt:2: a goal after the plan line"));
  EXPECT_THAT(error_of("0 plan a.yaml\n1 plan b.yaml\n2 end\n"),
              HasSubstr("s.txt:2: a second plan line"));
  EXPECT_THAT(error_of("0 plan\n1 end\n"), HasSubstr("s.txt:1: plan needs one FILE"));
  EXPECT_THAT(error_of("0 left: plan a.yaml\n1 left: plan b.yaml\n2 end\n"),
              HasSubstr("s.txt:2: a second plan line for 'left'"));
  EXPECT_THAT(error_of("0 left: plan a.yaml\n1 right: confirm\n2 end\n"),
              HasSubstr("s.txt:2: 'right: confirm' before a 'right: plan' line"));
}

TEST(Scenario, EachBoomRunsItsOwnPlanWithItsOwnConfirmations) {
  const auto sc = bl::parse_scenario(
      "0 pose drill\n6 right: plan r.yaml\n6 left: plan l.yaml\n6 left: confirm\n"
      "7 right: confirm\n9 end\n",
      "deploy/scenarios/s.txt");
  ASSERT_EQ(sc.steps.size(), 5u);
  EXPECT_EQ(sc.steps[1].arm, "right");
  EXPECT_EQ(sc.steps[1].plan, std::filesystem::path("deploy/scenarios/r.yaml"));
  EXPECT_EQ(sc.steps[2].arm, "left");
  EXPECT_TRUE(sc.steps[3].confirm);
  EXPECT_EQ(sc.steps[3].arm, "left");
  EXPECT_EQ(sc.steps[4].arm, "right");
  EXPECT_NO_THROW(bl::check_arms(sc, {"right", "left"}));
}

TEST(Scenario, ArmsTheStepsNameAreTheDeployments) {
  const auto sc = bl::parse_scenario("0 pose home\n1 left: pose drill\n2 end\n", "s.txt");
  EXPECT_EQ(sc.steps[0].arm, "");  // every arm
  EXPECT_EQ(sc.steps[1].arm, "left");
  EXPECT_NO_THROW(bl::check_arms(sc, {"right", "left"}));
  const auto error = [&](const bl::Scenario& s, const std::vector<std::string>& arms) {
    try {
      bl::check_arms(s, arms);
    } catch (const bl::ScenarioError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_THAT(error(sc, {"right"}), HasSubstr("s.txt:2: 'left:' is not an arm of the deployment "
                                              "(right)"));
  EXPECT_THAT(error(sc, {}), HasSubstr("s.txt:2: 'left:': the deployment has one boom"));
  const auto planned = bl::parse_scenario("0 plan p.yaml\n1 confirm\n2 end\n", "s.txt");
  EXPECT_NO_THROW(bl::check_arms(planned, {}));
  EXPECT_THAT(error(planned, {"right", "left"}),
              HasSubstr("s.txt:1: a plan line names its boom on a machine with "
                        "several (right, left): '0 right: plan FILE'"));
}
