#include "bolter/console/commands.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "bolter/controller/feed_forward.hpp"

namespace bolter::console {

namespace {

constexpr std::string_view kConsoleCommands =
    "status, wait, wait-done, wait-services, set, tune, shaper, feedforward, load, authority, "
    "plan, confirm, help, quit";
constexpr const char* kShaperTypes[] = {"none", "zv", "zvd", "zvdd", "ei", "ei2", "ei3", "mzv"};

bool parse_number(const std::string& word, double& out, std::string& error, std::string_view what) {
  const auto v = goals::parse_number(word, what, error);
  if (v) out = *v;
  return v.has_value();
}

bool parse_joint(const std::string& cmd, const std::string& word, goals::JointNames names,
                 int& joint, std::string& error) {
  if (word.size() == 1 && word[0] >= '1' && word[0] <= '6') {
    joint = word[0] - '0';
    return true;
  }
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == word) {
      joint = static_cast<int>(i) + 1;
      return true;
    }
  std::string known;
  for (const auto& n : names) known += fmt::format("{}{}", known.empty() ? "" : ", ", n);
  error = names.empty() ? fmt::format(
                              "{}: joint '{}' is not one of 1..6 (joint names need the "
                              "joints' parameter file)",
                              cmd, word)
                        : fmt::format("{}: unknown joint '{}' (1..6 or {})", cmd, word, known);
  return false;
}

// set / tune / shaper / feedforward / load: "CMD JOINT [TYPE|MODE|FORCE_N] key=value... [auto]".
std::string parse_change(const std::vector<std::string>& w, goals::JointNames names,
                         ParameterChange& c) {
  const std::string& cmd = w[0];
  c.kind = cmd == "set"           ? ParameterChange::Kind::kSet
           : cmd == "tune"        ? ParameterChange::Kind::kTune
           : cmd == "feedforward" ? ParameterChange::Kind::kFeedForward
           : cmd == "load"        ? ParameterChange::Kind::kLoad
                                  : ParameterChange::Kind::kShaper;
  const char* usage =
      c.kind == ParameterChange::Kind::kSet    ? "set JOINT kp=V [kd=V] [mu=V] [at=TICK]"
      : c.kind == ParameterChange::Kind::kTune ? "tune JOINT wcg=RAD_S pm=DEG [at=TICK]"
      : c.kind == ParameterChange::Kind::kFeedForward
          ? "feedforward JOINT none|velocity|acceleration [at=TICK]"
      : c.kind == ParameterChange::Kind::kLoad
          ? "load JOINT FORCE_N [payload=KG] [bit=KG] [at=TICK]"
          : "shaper JOINT TYPE [omega=RAD_S zeta=Z | auto] [at=TICK]";
  if (w.size() < 3) return fmt::format("{}: usage: {}", cmd, usage);
  std::string error;
  if (!parse_joint(cmd, w[1], names, c.joint, error)) return error;
  std::size_t i = 2;
  std::vector<std::string> allowed = {"at"};
  if (c.kind == ParameterChange::Kind::kSet) allowed = {"kp", "kd", "mu", "at"};
  if (c.kind == ParameterChange::Kind::kTune) allowed = {"wcg", "pm", "at"};
  if (c.kind == ParameterChange::Kind::kLoad) allowed = {"payload", "bit", "at"};
  if (c.kind == ParameterChange::Kind::kShaper) {
    allowed = {"omega", "zeta", "at"};
    c.shaper_type = w[2];
    bool known = false;
    for (const char* t : kShaperTypes) known = known || c.shaper_type == t;
    if (!known)
      return fmt::format("shaper: unknown type '{}' (none, zv, zvd, zvdd, ei, ei2, ei3, mzv)",
                         c.shaper_type);
    i = 3;
  }
  if (c.kind == ParameterChange::Kind::kFeedForward) {
    c.feedforward = w[2];
    if (!controller::parse_feedforward_mode(c.feedforward))
      return fmt::format("feedforward: unknown mode '{}' ({})", c.feedforward,
                         fmt::join(controller::kFeedForwardModeNames, ", "));
    i = 3;
  }
  if (c.kind == ParameterChange::Kind::kLoad) {
    // The service checks the range (the parameter file's); a number is all the grammar asks.
    const auto v = goals::parse_number(w[2], "load FORCE_N", error);
    if (!v) return error;
    c.force_n = *v;
    i = 3;
  }
  std::map<std::string, double> given;
  for (; i < w.size(); ++i) {
    if (c.kind == ParameterChange::Kind::kShaper && w[i] == "auto") {
      c.shaper_auto = true;
      continue;
    }
    const auto eq = w[i].find('=');
    if (eq == std::string::npos)
      return fmt::format("{}: '{}' is not KEY=VALUE (usage: {})", cmd, w[i], usage);
    const std::string key = w[i].substr(0, eq);
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end())
      return fmt::format("{}: unknown key '{}' (keys: {})", cmd, key, fmt::join(allowed, ", "));
    if (given.count(key)) return fmt::format("{}: {} given twice", cmd, key);
    const auto v = goals::parse_number(w[i].substr(eq + 1), fmt::format("{} {}", cmd, key), error);
    if (!v) return error;
    given[key] = *v;
  }
  auto range = [&](const char* key, bool ok, const char* rule) {
    if (!ok) error = fmt::format("{}: {} must be {}, got {}", cmd, key, rule, given[key]);
    return ok;
  };
  if (given.count("at")) {
    const double t = given["at"];
    if (!range("at", t >= 1 && t == std::floor(t) && t < 9e15, "a tick number >= 1")) return error;
    c.at_tick = static_cast<std::uint64_t>(t);
  }
  switch (c.kind) {
    case ParameterChange::Kind::kSet:
      if (!given.count("kp") && !given.count("kd") && !given.count("mu"))
        return fmt::format("set: give at least one of kp, kd, mu (usage: {})", usage);
      if (given.count("kp") && !range("kp", given["kp"] > 0, "> 0")) return error;
      if (given.count("kd") && !range("kd", given["kd"] >= 0, ">= 0")) return error;
      if (given.count("mu") && !range("mu", given["mu"] > 0 && given["mu"] < 2, "in (0, 2)"))
        return error;
      if (given.count("kp")) c.kp = given["kp"];
      if (given.count("kd")) c.kd = given["kd"];
      if (given.count("mu")) c.mu = given["mu"];
      break;
    case ParameterChange::Kind::kTune:
      if (!given.count("wcg") || !given.count("pm"))
        return fmt::format("tune: give both wcg and pm (usage: {})", usage);
      if (!range("wcg", given["wcg"] > 0, "> 0 rad/s")) return error;
      if (!range("pm", given["pm"] > 0 && given["pm"] < 180, "in (0, 180) deg")) return error;
      c.wcg_rad_s = given["wcg"];
      c.phase_margin_deg = given["pm"];
      break;
    case ParameterChange::Kind::kShaper: {
      const bool mode = given.count("omega") || given.count("zeta");
      if (c.shaper_type == "none") {
        if (mode || c.shaper_auto) return "shaper: none takes no mode";
        break;
      }
      if (c.shaper_auto && mode) return "shaper: give omega and zeta, or auto, not both";
      if (!c.shaper_auto && !(given.count("omega") && given.count("zeta")))
        return fmt::format("shaper: give omega and zeta, or auto (usage: {})", usage);
      if (!c.shaper_auto) {
        if (!range("omega", given["omega"] > 0, "> 0 rad/s")) return error;
        if (!range("zeta", given["zeta"] >= 0 && given["zeta"] < 1, "in [0, 1)")) return error;
        c.omega_rad_s = given["omega"];
        c.zeta = given["zeta"];
      }
      break;
    }
    case ParameterChange::Kind::kLoad:
      // The range is the service's (the parameter file's); a mass is never negative.
      if (given.count("payload") && !range("payload", given["payload"] >= 0, ">= 0 kg"))
        return error;
      if (given.count("payload")) c.payload_kg = given["payload"];
      if (given.count("bit") && !range("bit", given["bit"] >= 0, ">= 0 kg")) return error;
      if (given.count("bit")) c.bit_mass_kg = given["bit"];
      break;
    case ParameterChange::Kind::kFeedForward:
      break;
  }
  return "";
}

}  // namespace

msg::ParameterChange to_message(const ParameterChange& c) {
  msg::ParameterChange m;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  m.joint(static_cast<std::uint8_t>(c.joint));
  m.kind(c.kind == ParameterChange::Kind::kSet           ? msg::CHANGE_SET_GAINS
         : c.kind == ParameterChange::Kind::kTune        ? msg::CHANGE_TUNE
         : c.kind == ParameterChange::Kind::kFeedForward ? msg::CHANGE_FEEDFORWARD
         : c.kind == ParameterChange::Kind::kLoad        ? msg::CHANGE_LOAD
                                                         : msg::CHANGE_SHAPER);
  m.at_tick(c.at_tick);
  m.kp(c.kp.value_or(nan));
  m.kd(c.kd.value_or(nan));
  m.mu(c.mu.value_or(nan));
  m.wcg_rad_s(c.wcg_rad_s);
  m.phase_margin_deg(c.phase_margin_deg);
  m.shaper_type(c.shaper_type);
  m.shaper_auto(c.shaper_auto);
  m.omega_rad_s(c.omega_rad_s);
  m.zeta(c.zeta);
  m.feedforward(c.feedforward);
  m.force_n(c.force_n);
  m.payload_mass_kg(c.payload_kg.value_or(nan));
  m.bit_mass_kg(c.bit_mass_kg.value_or(nan));
  return m;
}

ParseResult parse_command(std::string_view raw, goals::JointNames joints) {
  ParseResult r;
  const std::vector<std::string> w = goals::split_words(raw);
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
  if (goals::is_goal_command(name)) {
    goals::GoalResult g = goals::parse(std::span<const std::string>(w), joints);
    if (!g.goal) return fail(std::move(g.error));
    c.kind = CommandKind::kGoal;
    c.goal = *g.goal;
  } else if (name == "status" || name == "help" || name == "quit" || name == "exit") {
    if (n != 0) return fail(fmt::format("{} takes no arguments, got '{}'", name, w[1]));
    c.kind = name == "status" ? CommandKind::kStatus
             : name == "help" ? CommandKind::kHelp
                              : CommandKind::kQuit;
  } else if (name == "set" || name == "tune" || name == "shaper" || name == "feedforward" ||
             name == "load") {
    c.kind = CommandKind::kParameterChange;
    if (auto e = parse_change(w, joints, c.change); !e.empty()) return fail(std::move(e));
  } else if (name == "authority") {
    c.kind = CommandKind::kAuthority;
    if (n != 1) {
      return fail(n == 0 ? "authority: usage: authority request|release|status"
                         : fmt::format("authority takes one word (request, release, status), got "
                                       "{} words",
                                       n));
    }
    if (w[1] == "request") {
      c.authority = AuthorityOp::kRequest;
    } else if (w[1] == "release") {
      c.authority = AuthorityOp::kRelease;
    } else if (w[1] == "status") {
      c.authority = AuthorityOp::kStatus;
    } else {
      return fail(fmt::format("authority: unknown action '{}' (request, release, status)", w[1]));
    }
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
  } else if (name == "plan") {
    if (n != 1)
      return fail("plan needs one FILE (a bolting plan, e.g. deploy/plans/roof-3x3.yaml)");
    c.kind = CommandKind::kPlan;
    c.file = w[1];
  } else if (name == "confirm") {
    if (n != 0) return fail(fmt::format("confirm takes no arguments, got '{}'", w[1]));
    c.kind = CommandKind::kConfirm;
  } else {
    return fail(fmt::format("unknown command '{}' (commands: {}, {})", name, goals::goal_commands(),
                            kConsoleCommands));
  }
  r.command = c;
  return r;
}

ParsedFile parse_commands(std::string_view text, const std::string& name,
                          goals::JointNames joints) {
  ParsedFile out;
  int line_no = 0;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    const std::size_t end = std::min(text.find('\n', pos), text.size());
    ++line_no;
    ParseResult r = parse_command(text.substr(pos, end - pos), joints);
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

std::string help_text() {
  return fmt::format(R"(commands (one per line, # starts a comment):
{}  status                                joint states, references, tracking errors, health
  wait SECONDS                          pause
  wait-done [TIMEOUT_S]                 wait until the last goal completed or stopped
  wait-services NAME... [timeout S]     until a heartbeat of each named service is heard
  set JOINT kp=V [kd=V] [mu=V] [at=TICK]
                                        change a running joint's gains (the ones not given stay)
  tune JOINT wcg=RAD_S pm=DEG [at=TICK] gains from the section 3 tuner on the joint's model
  shaper JOINT TYPE [omega=RAD_S zeta=Z | auto] [at=TICK]
                                        the joint's input shaper (TYPE none, zv, zvd, zvdd,
                                        ei, ei2, ei3, mzv)
  feedforward JOINT none|velocity|acceleration [at=TICK]
                                        the joint controller's reference feed-forward
                                        (ramped in or out over controller.feedforward_ramp_s)
  load JOINT FORCE_N [payload=KG] [bit=KG] [at=TICK]
                                        the plant emulator's constant force on the joint
                                        (N, positive extends; replaces the file's load force),
                                        its payload (kg; default: keep) and the mass at the
                                        drill bit (kg, the whole boom's gravity load; the
                                        emulator needs --geometry; default: keep)
                                        each waits for the answer: accepted (from tick N) or
                                        refused with the reason (checked for stability first)
  authority request                     take command authority (refused while another station
                                        holds it); kept alive while this console runs
  authority release                     give it up (also done when the console exits)
  authority status                      who holds command authority, since when, and the last
                                        decision; goals from a station without it are rejected
                                        (with none held, a goal takes it); estop always works
  plan FILE                             a bolting plan, hole by hole: each hole is positioned
                                        at its standoff, then waits for confirm (needs
                                        --geometry; every hole is checked before anything moves)
  confirm                               drill the positioned hole (approach, retract), then
                                        position the next
  help | quit | exit
)",
                     goals::help_text());
}

}  // namespace bolter::console
