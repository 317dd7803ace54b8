#include "bolter/console/commands.hpp"

#include <fmt/format.h>

namespace bolter::console {

namespace {

constexpr std::string_view kConsoleCommands = "status, wait, wait-done, wait-services, help, quit";

bool parse_number(const std::string& word, double& out, std::string& error, std::string_view what) {
  const auto v = goals::parse_number(word, what, error);
  if (v) out = *v;
  return v.has_value();
}

}  // namespace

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
  help | quit | exit
)",
                     goals::help_text());
}

}  // namespace bolter::console
