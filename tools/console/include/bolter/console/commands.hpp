#pragma once
// The operator console's command language (DDS-free, unit-tested). One command per line;
// blank lines and text after '#' are ignored.
//
//   move X1 X2 X3 X4 X5 X6 [duration S]   all six joint targets, m (synchronized move)
//   pose NAME [duration S]                a named pose of the planner's parameter file
//   jog JOINT VELOCITY [SECONDS]          JOINT = 1..6 or a joint name; m/s, signed
//   stop | hold                           controlled stop to rest, then hold
//   estop on|off                          engage / release the networked emergency stop
//   status                                one snapshot: joint states, references, errors,
//                                         controller health, services
//   wait SECONDS                          pause (showing live lines with --watch)
//   wait-done [TIMEOUT_S]                 until the last goal completed or stopped
//   wait-services NAME... [timeout S]     until a heartbeat of each named service is heard
//                                         (e.g. before a scripted test acts on the system)
//   help | quit | exit                    (interactive)
#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace bolter::console {

enum class CommandKind {
  kMove,
  kPose,
  kJog,
  kStop,
  kHold,
  kEstop,
  kStatus,
  kWait,
  kWaitDone,
  kWaitServices,
  kHelp,
  kQuit,
};

struct Command {
  CommandKind kind = CommandKind::kHelp;
  std::array<double, 6> targets{};    // move, m
  std::string pose;                   // pose
  std::string joint;                  // jog: "1".."6" or a name, resolved by the caller
  double velocity = 0.0;              // jog, m/s
  double seconds = 0.0;               // jog (0 = to the limit), wait; wait-done/-services timeout
  bool has_seconds = false;           // wait-done, wait-services: a timeout was given
  std::vector<std::string> services;  // wait-services: Heartbeat.service names
  double duration = 0.0;              // move/pose: requested duration, 0 = as fast as allowed
  bool engage = false;                // estop on|off
  int line = 0;                       // 1-based line in its file (0 for the command line)
  std::string text;                   // the command as written
};

// Either a command or an error message (no file/line prefix); a blank or comment line gives
// neither (nullopt command, empty error).
struct ParseResult {
  std::optional<Command> command;
  std::string error;
};

ParseResult parse_command(std::string_view line);

// Every line of a command file; errors are "NAME:LINE: message". Nothing is executed when any
// line is wrong.
struct ParsedFile {
  std::vector<Command> commands;
  std::vector<std::string> errors;
};
ParsedFile parse_commands(std::string_view text, const std::string& name);

// The help text listing the commands.
std::string_view help_text();

}  // namespace bolter::console
