// The console's command language: every command, its arguments and the error for each way of
// getting it wrong; command files parsed as a whole with file:line errors.
#include "bolter/console/commands.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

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

TEST(ParameterChanges, SetTakesAJointAndTheGainsGivenTheOthersKept) {
  Command c = parse_ok("set 3 kp=0.2 mu=0.6");
  EXPECT_EQ(c.kind, CommandKind::kParameterChange);
  EXPECT_EQ(c.change.kind, ParameterChange::Kind::kSet);
  EXPECT_EQ(c.change.joint, 3);
  EXPECT_EQ(c.change.kp, 0.2);
  EXPECT_FALSE(c.change.kd.has_value());
  EXPECT_EQ(c.change.mu, 0.6);
  EXPECT_EQ(c.change.at_tick, 0u);
  const msg::ParameterChange m = to_message(c.change);
  EXPECT_EQ(m.kind(), msg::CHANGE_SET_GAINS);
  EXPECT_EQ(m.joint(), 3);
  EXPECT_EQ(m.kp(), 0.2);
  EXPECT_TRUE(std::isnan(m.kd())) << "a gain not given is NaN on the wire: keep";
  EXPECT_EQ(m.mu(), 0.6);
  c = parse_ok("set 1 kd=0 at=1500");
  EXPECT_EQ(c.change.kd, 0.0);
  EXPECT_EQ(c.change.at_tick, 1500u);
  EXPECT_EQ(to_message(c.change).at_tick(), 1500u);
}

TEST(ParameterChanges, JointsByNameWithTheParameterFilesNames) {
  const std::vector<std::string> names = {"boom_lift",  "boom_swing",  "boom_extend",
                                          "drill_tilt", "drill_swing", "drill_feed"};
  ParseResult r = parse_command("tune boom_extend wcg=12 pm=70", names);
  ASSERT_TRUE(r.command) << r.error;
  EXPECT_EQ(r.command->change.joint, 3);
  EXPECT_EQ(r.command->change.kind, ParameterChange::Kind::kTune);
  EXPECT_EQ(r.command->change.wcg_rad_s, 12.0);
  EXPECT_EQ(r.command->change.phase_margin_deg, 70.0);
  EXPECT_EQ(to_message(r.command->change).kind(), msg::CHANGE_TUNE);
  r = parse_command("set elbow kp=1", names);
  EXPECT_THAT(r.error, HasSubstr("set: unknown joint 'elbow' (1..6 or boom_lift, "));
  EXPECT_THAT(parse_error("set elbow kp=1"),
              HasSubstr("joint 'elbow' is not one of 1..6 (joint names need"));
  EXPECT_THAT(parse_error("set 7 kp=1"), HasSubstr("joint '7' is not one of 1..6"));
}

TEST(ParameterChanges, ShaperTakesATypeAndAModeOrAuto) {
  Command c = parse_ok("shaper 2 zvd omega=20 zeta=0.15");
  EXPECT_EQ(c.change.kind, ParameterChange::Kind::kShaper);
  EXPECT_EQ(c.change.shaper_type, "zvd");
  EXPECT_EQ(c.change.omega_rad_s, 20.0);
  EXPECT_EQ(c.change.zeta, 0.15);
  EXPECT_FALSE(c.change.shaper_auto);
  c = parse_ok("shaper 2 ei auto");
  EXPECT_TRUE(c.change.shaper_auto);
  EXPECT_TRUE(to_message(c.change).shaper_auto());
  c = parse_ok("shaper 2 none");
  EXPECT_EQ(to_message(c.change).shaper_type(), "none");
}

TEST(ParameterChanges, FeedForwardTakesAModeAndLoadAForce) {
  Command c = parse_ok("feedforward 3 velocity at=1500");
  EXPECT_EQ(c.kind, CommandKind::kParameterChange);
  EXPECT_EQ(c.change.kind, ParameterChange::Kind::kFeedForward);
  EXPECT_EQ(c.change.joint, 3);
  msg::ParameterChange m = to_message(c.change);
  EXPECT_EQ(m.kind(), msg::CHANGE_FEEDFORWARD);
  EXPECT_EQ(m.feedforward(), "velocity");
  EXPECT_EQ(m.at_tick(), 1500u);
  EXPECT_EQ(to_message(parse_ok("feedforward 1 none").change).feedforward(), "none");
  c = parse_ok("load 1 -5000");
  EXPECT_EQ(c.change.kind, ParameterChange::Kind::kLoad);
  m = to_message(c.change);
  EXPECT_EQ(m.kind(), msg::CHANGE_LOAD);
  EXPECT_EQ(m.joint(), 1);
  EXPECT_EQ(m.force_n(), -5000.0);
  EXPECT_EQ(m.at_tick(), 0u);
  EXPECT_EQ(to_message(parse_ok("load 2 1.5e3 at=20").change).force_n(), 1500.0);
  EXPECT_TRUE(std::isnan(m.payload_mass_kg()));  // not given: keep the payload in effect
  m = to_message(parse_ok("load 2 -100 payload=350 at=20").change);
  EXPECT_EQ(m.payload_mass_kg(), 350.0);
  EXPECT_EQ(m.force_n(), -100.0);
  EXPECT_EQ(m.at_tick(), 20u);
  EXPECT_TRUE(std::isnan(m.bit_mass_kg()));  // not given: keep the mass at the bit
  m = to_message(parse_ok("load 1 0 bit=40 at=1000").change);
  EXPECT_EQ(m.bit_mass_kg(), 40.0);
  EXPECT_TRUE(std::isnan(m.payload_mass_kg()));
}

TEST(ParameterChanges, BadFeedForwardAndLoadInputIsAnErrorNamingTheProblem) {
  EXPECT_EQ(parse_error("feedforward 3 jerk"),
            "feedforward: unknown mode 'jerk' (none, velocity, acceleration)");
  EXPECT_EQ(parse_error("feedforward 3"),
            "feedforward: usage: feedforward JOINT none|velocity|acceleration [at=TICK]");
  EXPECT_EQ(parse_error("load 1"),
            "load: usage: load JOINT FORCE_N [payload=KG] [bit=KG] [at=TICK]");
  EXPECT_THAT(parse_error("load 1 nan"), HasSubstr("'nan' is not a"));
  EXPECT_THAT(parse_error("load 1 inf"), HasSubstr("'inf' is not a"));
  EXPECT_EQ(parse_error("load 1 100 kp=2"), "load: unknown key 'kp' (keys: payload, bit, at)");
  EXPECT_EQ(parse_error("load 1 100 payload=-1"), "load: payload must be >= 0 kg, got -1");
  EXPECT_EQ(parse_error("load 1 100 bit=-1"), "load: bit must be >= 0 kg, got -1");
  EXPECT_EQ(parse_error("feedforward 3 velocity at=0"),
            "feedforward: at must be a tick number >= 1, got 0");
  EXPECT_THAT(parse_error("load 9 100"), HasSubstr("joint '9' is not one of 1..6"));
}

TEST(ParameterChanges, BadInputIsAnErrorNamingTheProblem) {
  EXPECT_THAT(parse_error("set 3 kp=nan"), HasSubstr("'nan' is not a"));
  EXPECT_THAT(parse_error("set 3 kp=inf"), HasSubstr("'inf' is not a"));
  EXPECT_EQ(parse_error("set 3 ki=1"), "set: unknown key 'ki' (keys: kp, kd, mu, at)");
  EXPECT_EQ(parse_error("set 3 kp=1 kp=2"), "set: kp given twice");
  EXPECT_EQ(parse_error("set 3 kp 1"),
            "set: 'kp' is not KEY=VALUE (usage: set JOINT kp=V "
            "[kd=V] [mu=V] [at=TICK])");
  EXPECT_EQ(parse_error("set 3 kp=-1"), "set: kp must be > 0, got -1");
  EXPECT_EQ(parse_error("set 3 mu=2"), "set: mu must be in (0, 2), got 2");
  EXPECT_EQ(parse_error("set 3 at=5"),
            "set: give at least one of kp, kd, mu (usage: set JOINT "
            "kp=V [kd=V] [mu=V] [at=TICK])");
  EXPECT_EQ(parse_error("set 3 kp=1 at=1.5"), "set: at must be a tick number >= 1, got 1.5");
  EXPECT_THAT(parse_error("set 3"), HasSubstr("set: usage: set JOINT"));
  EXPECT_EQ(parse_error("tune 3 wcg=12"),
            "tune: give both wcg and pm (usage: tune JOINT "
            "wcg=RAD_S pm=DEG [at=TICK])");
  EXPECT_EQ(parse_error("tune 3 wcg=12 pm=180"), "tune: pm must be in (0, 180) deg, got 180");
  EXPECT_EQ(parse_error("tune 3 wcg=0 pm=60"), "tune: wcg must be > 0 rad/s, got 0");
  EXPECT_EQ(parse_error("shaper 3 zzz auto"),
            "shaper: unknown type 'zzz' (none, zv, zvd, zvdd, ei, ei2, ei3, mzv)");
  EXPECT_EQ(parse_error("shaper 3 zv omega=20"),
            "shaper: give omega and zeta, or auto (usage: shaper JOINT TYPE [omega=RAD_S "
            "zeta=Z | auto] [at=TICK])");
  EXPECT_EQ(parse_error("shaper 3 zv auto omega=20 zeta=0.1"),
            "shaper: give omega and zeta, or auto, not both");
  EXPECT_EQ(parse_error("shaper 3 zv omega=20 zeta=1"), "shaper: zeta must be in [0, 1), got 1");
}

TEST(Authority, RequestReleaseStatus) {
  EXPECT_EQ(parse_ok("authority request").kind, CommandKind::kAuthority);
  EXPECT_EQ(parse_ok("authority request").authority, AuthorityOp::kRequest);
  EXPECT_EQ(parse_ok("authority release").authority, AuthorityOp::kRelease);
  EXPECT_EQ(parse_ok("  authority   status # who").authority, AuthorityOp::kStatus);
  EXPECT_THAT(help_text(), HasSubstr("authority request"));
}

TEST(Authority, BadInputIsAnErrorNamingTheProblem) {
  EXPECT_EQ(parse_error("authority"), "authority: usage: authority request|release|status");
  EXPECT_EQ(parse_error("authority take"),
            "authority: unknown action 'take' (request, release, status)");
  EXPECT_EQ(parse_error("authority request now"),
            "authority takes one word (request, release, status), got 2 words");
  EXPECT_THAT(parse_error("authorty request"), HasSubstr("authority, plan, confirm, help"));
}

TEST(Plan, TakesOneFileAndConfirmTakesNothing) {
  Command c = parse_ok("plan deploy/plans/roof-3x3.yaml");
  EXPECT_EQ(c.kind, CommandKind::kPlan);
  EXPECT_EQ(c.file, "deploy/plans/roof-3x3.yaml");
  EXPECT_EQ(parse_ok("confirm").kind, CommandKind::kConfirm);
  EXPECT_EQ(parse_error("plan"),
            "plan needs one FILE (a bolting plan, e.g. deploy/plans/roof-3x3.yaml)");
  EXPECT_EQ(parse_error("confirm now"), "confirm takes no arguments, got 'now'");
  EXPECT_EQ(parse_ok("drill-at 2.3 -1 3").goal.kind, goals::Kind::kToolPose);
  EXPECT_THAT(help_text(), HasSubstr("plan FILE"));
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
