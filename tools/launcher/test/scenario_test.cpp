#include "bolter/launcher/scenario.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace bl = bolter::launcher;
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
  EXPECT_EQ(sc.steps[0].kind, bl::ScenarioStep::Kind::kMove);
  EXPECT_DOUBLE_EQ(sc.steps[0].target[5], 0.6);
  EXPECT_DOUBLE_EQ(sc.steps[0].duration_s, 1.5);
  EXPECT_EQ(sc.steps[1].pose, "home");
  EXPECT_EQ(sc.steps[2].jog_joint, 3);
  EXPECT_DOUBLE_EQ(sc.steps[2].jog_velocity, -0.05);
  EXPECT_DOUBLE_EQ(sc.steps[2].jog_duration_s, 0.2);
  EXPECT_EQ(sc.steps[3].kind, bl::ScenarioStep::Kind::kStop);
  EXPECT_TRUE(sc.steps[5].expect_reject);
  EXPECT_DOUBLE_EQ(sc.end_time_s, 3.0);
}

TEST(Scenario, BadLinesAreReportedWithFileAndLine) {
  EXPECT_THAT(error_of("0 move 1 2 3\n1 end\n"), HasSubstr("s.txt:1: 'move' needs six"));
  EXPECT_THAT(error_of("0 fly\n1 end\n"), HasSubstr("unknown command 'fly'"));
  EXPECT_THAT(error_of("1 hold\n0.5 hold\n2 end\n"), HasSubstr("s.txt:2: time 0.5 is earlier"));
  EXPECT_THAT(error_of("0 hold\n"), HasSubstr("missing the final"));
  EXPECT_THAT(error_of("0 end\n1 hold\n"), HasSubstr("after 'end'"));
  EXPECT_THAT(error_of("0 jog 7 0.1\n1 end\n"), HasSubstr("not one of 1..6"));
  EXPECT_THAT(error_of("x hold\n1 end\n"), HasSubstr("time 'x' is not a finite number"));
  EXPECT_THAT(error_of("0 move 1 2 3 4 5 nan\n1 end\n"), HasSubstr("'nan' is not a finite"));
  EXPECT_THAT(error_of("0 move 1 2 3 4 5 6 speed 2\n1 end\n"), HasSubstr("unexpected 'speed'"));
}
