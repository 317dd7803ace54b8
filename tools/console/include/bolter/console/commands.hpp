#pragma once
// The operator console's command language (DDS-free, unit-tested). One command per line;
// blank lines and text after '#' are ignored. The goal commands (move, pose, jog, stop, hold,
// estop) are bolter::goals' (common/goals/README.md); the console adds:
//
//   status                                one snapshot: joint states, references, errors,
//                                         controller health, services
//   wait SECONDS                          pause (showing live lines with --watch)
//   wait-done [TIMEOUT_S]                 until the last goal completed or stopped
//   wait-services NAME... [timeout S]     until a heartbeat of each named service is heard
//                                         (e.g. before a scripted test acts on the system)
//   help | quit | exit                    (interactive)
#include <bolter/goals/goals.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace bolter::console {

enum class CommandKind {
  kGoal,  // a bolter::goals goal (estop included)
  kStatus,
  kWait,
  kWaitDone,
  kWaitServices,
  kHelp,
  kQuit,
};

struct Command {
  CommandKind kind = CommandKind::kHelp;
  goals::Goal goal;                   // kGoal, joints resolved to ids
  double seconds = 0.0;               // wait; wait-done/-services timeout
  bool has_seconds = false;           // wait-done, wait-services: a timeout was given
  std::vector<std::string> services;  // wait-services: Heartbeat.service names
  int line = 0;                       // 1-based line in its file (0 for the command line)
  std::string text;                   // the command as written
};

// Either a command or an error message (no file/line prefix); a blank or comment line gives
// neither (nullopt command, empty error).
struct ParseResult {
  std::optional<Command> command;
  std::string error;
};

// `joints`: the joints' names in id order (jog by name); empty: ids only.
ParseResult parse_command(std::string_view line, goals::JointNames joints = {});

// Every line of a command file; errors are "NAME:LINE: message". Nothing is executed when any
// line is wrong.
struct ParsedFile {
  std::vector<Command> commands;
  std::vector<std::string> errors;
};
ParsedFile parse_commands(std::string_view text, const std::string& name,
                          goals::JointNames joints = {});

// The help text listing the commands.
std::string help_text();

}  // namespace bolter::console
