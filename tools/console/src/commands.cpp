#include "bolter/console/commands.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>

namespace bolter::console {

namespace {

constexpr std::string_view kCommandNames =
    "move, pose, jog, stop, hold, estop, status, wait, wait-done, wait-services, help, quit";

std::vector<std::string> split_words(std::string_view line) {
  std::vector<std::string> words;
  std::istringstream in{std::string(line)};
  for (std::string w; in >> w;) words.push_back(w);
  return words;
}

// A finite number written in full (no trailing characters), or an error.
bool parse_number(const std::string& word, double& out, std::string& error, std::string_view what) {
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(word.c_str(), &end);
  if (word.empty() || end != word.c_str() + word.size() || errno == ERANGE) {
    error = std::string(what) + ": '" + word + "' is not a number";
    return false;
  }
  if (!std::isfinite(v)) {
    error = std::string(what) + ": '" + word + "' is not a finite number";
    return false;
  }
  out = v;
  return true;
}

}  // namespace

ParseResult parse_command(std::string_view raw) {
  ParseResult r;
  std::string_view line = raw.substr(0, raw.find('#'));
  const std::vector<std::string> w = split_words(line);
  if (w.empty()) return r;
  Command c;
  {
    std::string text;
    for (const auto& x : w) text += (text.empty() ? "" : " ") + x;
    c.text = text;
  }
  const std::string& name = w[0];
  const std::size_t n = w.size() - 1;  // arguments
  auto fail = [&](std::string msg) {
    r.error = std::move(msg);
    return r;
  };
  // Trailing "duration S" of move/pose.
  auto take_duration = [&](std::size_t first_optional) -> bool {
    if (w.size() == first_optional) return true;
    if (w.size() != first_optional + 2 || w[first_optional] != "duration") {
      r.error = name + ": unexpected '" + w[first_optional] + "' (optional: duration SECONDS)";
      return false;
    }
    if (!parse_number(w[first_optional + 1], c.duration, r.error, name + " duration")) {
      return false;
    }
    if (c.duration <= 0.0) {
      r.error = name + " duration: must be > 0 s";
      return false;
    }
    return true;
  };

  if (name == "move") {
    c.kind = CommandKind::kMove;
    std::size_t numbers = 0;
    while (numbers < n && w[1 + numbers] != "duration") ++numbers;
    if (numbers != 6) {
      return fail("move needs six positions (m, joints 1..6), got " + std::to_string(numbers));
    }
    for (std::size_t i = 0; i < 6; ++i) {
      if (!parse_number(w[1 + i], c.targets[i], r.error, "move joint " + std::to_string(i + 1))) {
        return r;
      }
    }
    if (!take_duration(7)) return r;
  } else if (name == "pose") {
    c.kind = CommandKind::kPose;
    if (n < 1) return fail("pose needs a pose name");
    c.pose = w[1];
    if (c.pose.size() > 63) return fail("pose: names are at most 63 characters");
    if (!take_duration(2)) return r;
  } else if (name == "jog") {
    c.kind = CommandKind::kJog;
    if (n < 2 || n > 3) return fail("jog needs JOINT VELOCITY [SECONDS]");
    c.joint = w[1];
    if (!parse_number(w[2], c.velocity, r.error, "jog velocity")) return r;
    if (c.velocity == 0.0) return fail("jog velocity: must not be 0 (m/s, signed)");
    if (n == 3) {
      if (!parse_number(w[3], c.seconds, r.error, "jog seconds")) return r;
      if (c.seconds <= 0.0) return fail("jog seconds: must be > 0 (omit it to jog to the limit)");
    }
  } else if (name == "stop" || name == "hold" || name == "status" || name == "help" ||
             name == "quit" || name == "exit") {
    if (n != 0) return fail(name + " takes no arguments");
    c.kind = name == "stop"     ? CommandKind::kStop
             : name == "hold"   ? CommandKind::kHold
             : name == "status" ? CommandKind::kStatus
             : name == "help"   ? CommandKind::kHelp
                                : CommandKind::kQuit;
  } else if (name == "estop") {
    c.kind = CommandKind::kEstop;
    if (n != 1 || (w[1] != "on" && w[1] != "off")) return fail("estop needs on or off");
    c.engage = w[1] == "on";
  } else if (name == "wait") {
    c.kind = CommandKind::kWait;
    if (n != 1) return fail("wait needs SECONDS");
    if (!parse_number(w[1], c.seconds, r.error, "wait")) return r;
    if (c.seconds < 0.0) return fail("wait: seconds must be >= 0");
  } else if (name == "wait-done") {
    c.kind = CommandKind::kWaitDone;
    if (n > 1) return fail("wait-done takes at most a timeout (s)");
    if (n == 1) {
      if (!parse_number(w[1], c.seconds, r.error, "wait-done timeout")) return r;
      if (c.seconds <= 0.0) return fail("wait-done timeout: must be > 0 s");
      c.has_seconds = true;
    }
  } else if (name == "wait-services") {
    c.kind = CommandKind::kWaitServices;
    std::size_t names = n;
    if (n >= 2 && w[n - 1] == "timeout") {
      names = n - 2;
      if (!parse_number(w[n], c.seconds, r.error, "wait-services timeout")) return r;
      if (c.seconds <= 0.0) return fail("wait-services timeout: must be > 0 s");
      c.has_seconds = true;
    }
    if (names == 0) return fail("wait-services needs one or more service names");
    for (std::size_t i = 1; i <= names; ++i) {
      if (w[i] == "timeout") return fail("wait-services: 'timeout SECONDS' goes last");
      c.services.push_back(w[i]);
    }
  } else {
    return fail("unknown command '" + name + "' (commands: " + std::string(kCommandNames) + ")");
  }
  r.command = c;
  return r;
}

ParsedFile parse_commands(std::string_view text, const std::string& name) {
  ParsedFile out;
  int line_no = 0;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    const std::size_t end = std::min(text.find('\n', pos), text.size());
    ++line_no;
    ParseResult r = parse_command(text.substr(pos, end - pos));
    if (!r.error.empty()) {
      out.errors.push_back(name + ":" + std::to_string(line_no) + ": " + r.error);
    } else if (r.command) {
      r.command->line = line_no;
      out.commands.push_back(*r.command);
    }
    if (end == text.size()) break;
    pos = end + 1;
  }
  return out;
}

std::string_view help_text() {
  return R"(commands (one per line, # starts a comment):
  move X1 X2 X3 X4 X5 X6 [duration S]   move all six joints to these positions (m)
  pose NAME [duration S]                move to a named pose of the parameter file
  jog JOINT VELOCITY [SECONDS]          jog one joint (1..6 or its name) at VELOCITY m/s
  stop | hold                           controlled stop, then hold
  estop on|off                          engage / release the networked emergency stop
  status                                joint states, references, tracking errors, health
  wait SECONDS                          pause
  wait-done [TIMEOUT_S]                 wait until the last goal completed or stopped
  wait-services NAME... [timeout S]     until a heartbeat of each named service is heard
  help | quit | exit
)";
}

}  // namespace bolter::console
