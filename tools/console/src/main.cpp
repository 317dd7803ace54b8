// bolter-console: the operator console. Publishes goals (bolter/goal) from its command line, a
// command file or an interactive prompt, waits for the planner's decision on each
// (bolter/goal_status), and shows the live joint states, references, tracking errors and
// controller health. Exit status: 0 ok, 1 a goal was rejected (the reason is printed),
// 2 a malformed command or option, 3 no planner / no answer in time.
#include <unistd.h>
#include <bolter/app/paths.hpp>
#include <bolter/log/log.hpp>

// GCC 12 reports a false -Wnull-dereference inside CLI11's inline string helpers.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wnull-dereference"
#include <CLI/CLI.hpp>
#pragma GCC diagnostic pop
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <bolter/config/params.hpp>
#include <bolter/transport/cli.hpp>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "bolter/console/commands.hpp"
#include "session.hpp"

using namespace bolter::console_cli;

int main(int argc, char** argv) {
  Options opt;
  std::vector<std::string> words;
  CLI::App app{
      "bolter-console: operator console of the bolter arm.\n"
      "  bolter-console [OPTIONS] COMMAND...      one command, e.g. move 0.1 0.2 0.3 0.4 0.5 0.6\n"
      "  bolter-console [OPTIONS] --file FILE     a command file (one command per line)\n"
      "  bolter-console [OPTIONS]                 interactive (commands from stdin)\n"
      "Exit status: 0 ok, 1 a goal was rejected, 2 malformed command or option, 3 no planner."};
  bolter::log::Program log_program{"bolter-console"};
  bolter::log::add_options(app, log_program);
  app.add_option("--file,-f", opt.file, "Command file (scenario), one command per line")
      ->check(CLI::ExistingFile);
  // The shipped parameter file (installed share/bolter/params, or the source tree's deploy/),
  // for joint names when --params is not given.
  try {
    opt.params = (bolter::app::self().data_dir / "params" / "joints.yaml").string();
    opt.geometry = (bolter::app::self().data_dir / "params" / "boom-geometry.yaml").string();
  } catch (const bolter::app::LayoutError&) {
    opt.params.clear();  // neither installed nor in a build tree: no names unless --params
    opt.geometry.clear();
  }
  app.add_option("--params", opt.params,
                 "Parameter file, for joint names (jog by name, status table)")
      ->check(CLI::ExistingFile)
      ->capture_default_str();
  app.add_option("--geometry", opt.geometry,
                 "The machine's boom geometry file: bolting plans' holes are checked through "
                 "the inverse kinematics of its boom of --arm's name (without --arm: its "
                 "first boom)")
      ->check(CLI::ExistingFile)
      ->capture_default_str();
  bt::add_transport_options(app, opt.transport);
  app.add_option("--timeout", opt.timeout_s,
                 "Seconds to wait for the planner to match and to decide each goal")
      ->check(CLI::Range(0.1, 600.0));
  app.add_option("--done-timeout", opt.done_timeout_s, "Default timeout of wait-done (s)")
      ->check(CLI::Range(0.1, 86400.0));
  app.add_flag("--watch", opt.watch, "Print a live line every 0.5 s while waiting");
  app.add_flag("--quiet,-q", opt.quiet, "Print only rejections and errors");
  app.add_option("--source", opt.source, "Name sent as OperatorGoal.source");
  app.add_option("command", words, "A command and its arguments (see 'help')");
  app.prefix_command();  // everything after the command word is its arguments (e.g. -0.05)
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : kExitUsage;
  }
  bolter::log::init(log_program);
  for (const auto& w : app.remaining()) words.push_back(w);

  std::optional<bolter::config::Params> params;
  if (!opt.params.empty()) {
    try {
      params = bolter::config::load_params(opt.params);
    } catch (const bolter::config::ConfigError& e) {
      std::cerr << "bolter-console: invalid parameter file:\n" << e.what() << "\n";
      return kExitUsage;
    }
  }

  // Jog by name: the parameter file's joint names in id order.
  std::vector<std::string> joint_names;
  if (params)
    for (const auto& j : params->joints) joint_names.push_back(j.name);

  // The commands to run, all parsed before anything is sent.
  std::vector<bc::Command> commands;
  const bool interactive = words.empty() && opt.file.empty();
  if (!words.empty() && !opt.file.empty()) {
    std::cerr << "bolter-console: give a command or --file, not both\n";
    return kExitUsage;
  }
  if (!words.empty()) {
    std::string line;
    for (const auto& w : words) line += (line.empty() ? "" : " ") + w;
    bc::ParseResult r = bc::parse_command(line, joint_names);
    if (!r.error.empty()) {
      std::cerr << "bolter-console: " << r.error << "\n";
      return kExitUsage;
    }
    if (r.command) commands.push_back(*r.command);
  } else if (!opt.file.empty()) {
    std::ifstream in(opt.file);
    std::stringstream text;
    text << in.rdbuf();
    bc::ParsedFile f = bc::parse_commands(text.str(), opt.file, joint_names);
    if (!f.errors.empty()) {
      for (const auto& e : f.errors) std::cerr << e << "\n";
      std::cerr << "bolter-console: " << f.errors.size()
                << " malformed line(s); nothing was sent\n";
      return kExitUsage;
    }
    commands = std::move(f.commands);
  }

  try {
    bt::ShutdownSignal shutdown;
    Session session(opt, std::move(params));
    if (!interactive) {
      for (const auto& c : commands) {
        if (shutdown.requested()) return kExitUsage;
        const int code = session.run(c);
        if (code != kExitOk) {
          if (c.line)
            std::cerr << fmt::format("bolter-console: stopped at {}:{}\n", opt.file, c.line);
          return code;
        }
      }
      return kExitOk;
    }
    // Interactive (or piped): a prompt on a terminal; piped input stops at the first failure
    // like a file, a terminal session goes on.
    const bool tty = isatty(STDIN_FILENO) == 1;
    int line_no = 0;
    for (std::string line;;) {
      if (tty) std::cout << "bolter> " << std::flush;
      if (!std::getline(std::cin, line) || shutdown.requested()) break;
      ++line_no;
      bc::ParseResult r = bc::parse_command(line, joint_names);
      int code = kExitOk;
      if (!r.error.empty()) {
        std::cerr << (tty ? "" : fmt::format("stdin:{}: ", line_no)) << r.error << "\n";
        code = kExitUsage;
      } else if (r.command) {
        if (r.command->kind == bc::CommandKind::kQuit) break;
        code = session.run(*r.command);
      }
      if (code != kExitOk && !tty) return code;
    }
    return kExitOk;
  } catch (const bt::Error& e) {
    std::cerr << "bolter-console: " << e.what() << "\n";
    return kExitNoAnswer;
  }
}
