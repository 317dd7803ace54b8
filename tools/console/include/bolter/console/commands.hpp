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
//   set JOINT kp=V [kd=V] [mu=V] [at=TICK]              change a running joint's gains
//   tune JOINT wcg=RAD_S pm=DEG [at=TICK]               section 3 tuner on the joint's model
//   shaper JOINT TYPE [omega=RAD_S zeta=Z | auto] [at=TICK]   the joint's input shaper
//   feedforward JOINT MODE [at=TICK]      the controller's feed-forward: none, velocity,
//                                         acceleration (ramped in or out)
//   load JOINT FORCE_N [at=TICK]          the plant emulator's constant force on the joint
//                                         (N, extending positive)
//                                         (published on bolter/parameter_change; the console
//                                         waits for the controller's / shaper's / plant's answer)
//   plan FILE                             a bolting plan (common/bolting), hole by hole: each
//                                         hole positioned, then confirm drills it (needs
//                                         --geometry); every hole checked before anything moves
//   confirm                               the go-ahead at the plan's confirmation point
//   authority request|release|status      command authority (bolter/authority_request and
//                                         bolter/authority_state): take it, give it up, or show
//                                         who holds it; the console keeps a hold alive
//   help | quit | exit                    (interactive)
#include <bolter/goals/goals.hpp>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace bolter::console {

enum class CommandKind {
  kGoal,  // a bolter::goals goal (estop included)
  kParameterChange,
  kStatus,
  kWait,
  kWaitDone,
  kWaitServices,
  kAuthority,
  kPlan,     // plan FILE
  kConfirm,  // the plan's go-ahead
  kHelp,
  kQuit,
};

// set / tune / shaper: a change of a running joint (bolter/parameter_change).
struct ParameterChange {
  enum class Kind { kSet, kTune, kShaper, kFeedForward, kLoad };
  Kind kind = Kind::kSet;
  int joint = 0;                      // 1..6
  std::optional<double> kp, kd, mu;   // set: the ones given
  double wcg_rad_s = 0.0;             // tune
  double phase_margin_deg = 0.0;      // tune
  std::string shaper_type;            // shaper: "none", "zv", "zvd", ... (the parameter file's)
  bool shaper_auto = false;           // shaper: on the closed loop's dominant mode
  double omega_rad_s = 0.0;           // shaper, not auto
  double zeta = 0.0;                  // shaper, not auto
  std::string feedforward;            // feedforward: "none", "velocity", "acceleration"
  double force_n = 0.0;               // load: N, extending positive
  std::optional<double> payload_kg;   // load: payload=KG; nullopt keeps the one in effect
  std::optional<double> bit_mass_kg;  // load: bit=KG (the whole boom's); nullopt keeps it
  std::uint64_t at_tick = 0;          // at=TICK; 0: the next tick once accepted
  bool operator==(const ParameterChange&) const = default;
};

// The message's fields of a change (header, request_id and source are the sender's); gains not
// given are NaN ("keep").
msg::ParameterChange to_message(const ParameterChange& c);

// authority request | release | status.
enum class AuthorityOp { kRequest, kRelease, kStatus };

struct Command {
  CommandKind kind = CommandKind::kHelp;
  AuthorityOp authority = AuthorityOp::kStatus;  // kAuthority
  goals::Goal goal;                              // kGoal, joints resolved to ids
  double seconds = 0.0;                          // wait; wait-done/-services timeout
  bool has_seconds = false;                      // wait-done, wait-services: a timeout was given
  std::vector<std::string> services;             // wait-services: Heartbeat.service names
  ParameterChange change;                        // kParameterChange
  std::string file;                              // kPlan: the bolting plan's file
  int line = 0;      // 1-based line in its file (0 for the command line)
  std::string text;  // the command as written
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
