// The console's command language: every command, its arguments and the error for each way of
// getting it wrong; command files parsed as a whole with file:line errors.
#include "bolter/console/commands.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace bolter::console {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

Command parse_ok(std::string_view line) {
  ParseResult r = parse_command(line);
  EXPECT_TRUE(r.error.empty()) << r.error;
  EXPECT_TRUE(r.command.has_value()) << line;
  return r.command.value_or(Command{});
}

std::string parse_error(std::string_view line) {
  ParseResult r = parse_command(line);
  EXPECT_FALSE(r.command.has_value()) << line;
  return r.error;
}

TEST(Move, TakesSixPositionsAndAnOptionalDuration) {
  Command c = parse_ok("move 0.1 0.2 0.3 0.4 0.5 0.6");
  EXPECT_EQ(c.kind, CommandKind::kGoal);
  EXPECT_EQ(c.goal.kind, goals::Kind::kMove);
  EXPECT_THAT(c.goal.targets, ElementsAre(0.1, 0.2, 0.3, 0.4, 0.5, 0.6));
  EXPECT_EQ(c.goal.duration, 0.0);
  c = parse_ok("  move 1 2 3 4 5 6   duration 2.5  # slowly");
  EXPECT_EQ(c.goal.duration, 2.5);
  EXPECT_EQ(c.text, "move 1 2 3 4 5 6 duration 2.5");
}

TEST(Move, WrongCountsAndNumbersAreErrors) {
  EXPECT_EQ(parse_error("move 0.1 0.2 0.3 0.4 0.5"),
            "move needs six positions (m, joints 1..6), got 5");
  EXPECT_EQ(parse_error("move 1 2 3 4 5 6 7"), "move needs six positions (m, joints 1..6), got 7");
  EXPECT_EQ(parse_error("move 0.1 0.2 x 0.4 0.5 0.6"), "move joint 3: 'x' is not a number");
  EXPECT_EQ(parse_error("move 0.1 0.2 0.3m 0.4 0.5 0.6"), "move joint 3: '0.3m' is not a number");
  EXPECT_EQ(parse_error("move 0.1 0.2 nan 0.4 0.5 0.6"),
            "move joint 3: 'nan' is not a finite number");
  EXPECT_EQ(parse_error("move 0.1 0.2 inf 0.4 0.5 0.6"),
            "move joint 3: 'inf' is not a finite number");
  EXPECT_EQ(parse_error("move 1 2 3 4 5 6 duration"),
            "move: unexpected 'duration' (optional: duration SECONDS)");
  EXPECT_EQ(parse_error("move 1 2 3 4 5 6 duration -1"),
            "move duration: must be > 0 s (omit it to move as fast as the limits allow)");
  EXPECT_EQ(parse_error("move 1 2 3 4 5 6 duration 1 extra"),
            "move: unexpected 'duration' (optional: duration SECONDS)");
}

TEST(Pose, TakesANameAndAnOptionalDuration) {
  Command c = parse_ok("pose home");
  EXPECT_EQ(c.goal.kind, goals::Kind::kPose);
  EXPECT_EQ(c.goal.pose, "home");
  EXPECT_EQ(parse_ok("pose drill duration 4").goal.duration, 4.0);
  EXPECT_EQ(parse_error("pose"), "pose needs a pose name");
  EXPECT_EQ(parse_error("pose home slowly"),
            "pose: unexpected 'slowly' (optional: duration SECONDS)");
}

TEST(Jog, TakesAJointAVelocityAndOptionalSeconds) {
  Command c = parse_ok("jog 3 -0.05");
  EXPECT_EQ(c.goal.kind, goals::Kind::kJog);
  EXPECT_EQ(c.goal.joint, 3);
  EXPECT_EQ(c.goal.velocity, -0.05);
  EXPECT_EQ(c.goal.jog_seconds, 0.0);
  const std::vector<std::string> joints = {"boom_lift", "b", "c", "d", "e", "f"};
  ParseResult r = parse_command("jog boom_lift 0.1 2", joints);
  ASSERT_TRUE(r.command.has_value()) << r.error;
  EXPECT_EQ(r.command->goal.joint, 1);
  EXPECT_EQ(r.command->goal.jog_seconds, 2.0);
  EXPECT_EQ(r.command->text, "jog boom_lift 0.1 2");
  EXPECT_EQ(parse_ok("jog 2 0.1 for 2").goal.jog_seconds, 2.0);
  EXPECT_EQ(parse_command("jog elbow 0.1", joints).error,
            "jog: unknown joint 'elbow' (1..6 or boom_lift, b, c, d, e, f)");
  EXPECT_EQ(parse_error("jog 3"), "jog needs JOINT VELOCITY [for SECONDS]");
  EXPECT_EQ(parse_error("jog 3 fast"), "jog velocity: 'fast' is not a number");
  EXPECT_EQ(parse_error("jog 3 0"), "jog velocity: must not be 0 (m/s, signed)");
  EXPECT_EQ(parse_error("jog 3 0.1 0"), "jog seconds: must be > 0 (omit it to jog to the limit)");
}

TEST(Simple, StopHoldStatusHelpQuit) {
  EXPECT_EQ(parse_ok("stop").goal.kind, goals::Kind::kStop);
  EXPECT_EQ(parse_ok("hold").goal.kind, goals::Kind::kHold);
  EXPECT_EQ(parse_ok("status").kind, CommandKind::kStatus);
  EXPECT_EQ(parse_ok("help").kind, CommandKind::kHelp);
  EXPECT_EQ(parse_ok("quit").kind, CommandKind::kQuit);
  EXPECT_EQ(parse_ok("exit").kind, CommandKind::kQuit);
  EXPECT_EQ(parse_error("stop now"), "stop takes no arguments, got 'now'");
  EXPECT_EQ(parse_error("status now"), "status takes no arguments, got 'now'");
}

TEST(Simple, EstopOnOrOff) {
  EXPECT_EQ(parse_ok("estop on").goal.kind, goals::Kind::kEstop);
  EXPECT_TRUE(parse_ok("estop on").goal.engage);
  EXPECT_FALSE(parse_ok("estop off").goal.engage);
  EXPECT_EQ(parse_error("estop"), "estop needs on or off");
  EXPECT_EQ(parse_error("estop yes"), "estop needs on or off, got 'yes'");
}

TEST(Waits, WaitAndWaitDone) {
  EXPECT_EQ(parse_ok("wait 1.5").seconds, 1.5);
  EXPECT_EQ(parse_ok("wait 0").seconds, 0.0);
  EXPECT_EQ(parse_error("wait"), "wait needs SECONDS");
  EXPECT_EQ(parse_error("wait -1"), "wait: seconds must be >= 0");
  EXPECT_EQ(parse_error("wait soon"), "wait: 'soon' is not a number");
  Command c = parse_ok("wait-done");
  EXPECT_EQ(c.kind, CommandKind::kWaitDone);
  EXPECT_FALSE(c.has_seconds);
  c = parse_ok("wait-done 10");
  EXPECT_TRUE(c.has_seconds);
  EXPECT_EQ(c.seconds, 10.0);
  EXPECT_EQ(parse_error("wait-done 0"), "wait-done timeout: must be > 0 s");
}

TEST(Waits, WaitServicesTakesNamesAndAnOptionalTimeout) {
  Command c = parse_ok("wait-services plant_emulator joint_controller.1");
  EXPECT_EQ(c.kind, CommandKind::kWaitServices);
  EXPECT_THAT(c.services, ElementsAre("plant_emulator", "joint_controller.1"));
  EXPECT_FALSE(c.has_seconds);
  c = parse_ok("wait-services shaper timeout 2.5");
  EXPECT_THAT(c.services, ElementsAre("shaper"));
  EXPECT_TRUE(c.has_seconds);
  EXPECT_EQ(c.seconds, 2.5);
  EXPECT_EQ(parse_error("wait-services"), "wait-services needs one or more service names");
  EXPECT_EQ(parse_error("wait-services timeout 3"),
            "wait-services needs one or more service names");
  EXPECT_EQ(parse_error("wait-services shaper timeout 0"), "wait-services timeout: must be > 0 s");
  EXPECT_EQ(parse_error("wait-services shaper timeout soon"),
            "wait-services timeout: 'soon' is not a number");
  EXPECT_EQ(parse_error("wait-services timeout 3 shaper"),
            "wait-services: 'timeout SECONDS' goes last");
}

TEST(Lines, UnknownCommandsListTheKnownOnes) {
  EXPECT_THAT(parse_error("mvoe 1 2 3"),
              HasSubstr("unknown command 'mvoe' (commands: move, pose, jog, stop"));
}

TEST(Lines, BlankAndCommentLinesAreNothing) {
  for (const char* line : {"", "   ", "# a comment", "  # indented comment"}) {
    ParseResult r = parse_command(line);
    EXPECT_FALSE(r.command.has_value());
    EXPECT_TRUE(r.error.empty());
  }
}

TEST(Files, EveryLineIsParsedAndErrorsNameTheFileAndLine) {
  const ParsedFile f = parse_commands(
      "# scenario\n"
      "pose home\n"
      "wait 1.5\n"
      "mvoe 1 2\n"
      "move 1 2 3\n"
      "wait-done\n",
      "scenario.txt");
  ASSERT_EQ(f.errors.size(), 2u);
  EXPECT_THAT(f.errors[0], HasSubstr("scenario.txt:4: unknown command 'mvoe'"));
  EXPECT_EQ(f.errors[1], "scenario.txt:5: move needs six positions (m, joints 1..6), got 3");
  ASSERT_EQ(f.commands.size(), 3u);
  EXPECT_EQ(f.commands[0].line, 2);
  EXPECT_EQ(f.commands[2].kind, CommandKind::kWaitDone);
  EXPECT_EQ(f.commands[2].line, 6);
}

TEST(Files, AFileWithoutATrailingNewlineKeepsItsLastLine) {
  const ParsedFile f = parse_commands("stop\nhold", "x.txt");
  ASSERT_EQ(f.commands.size(), 2u);
  EXPECT_EQ(f.commands[1].goal.kind, goals::Kind::kHold);
}

}  // namespace
}  // namespace bolter::console
