#pragma once
// The logging of every bolter program, and the options every program has.
//
//   CLI::App app{"bolter-planner: ..."};
//   bolter::log::Program prog{"bolter-planner"};
//   bolter::log::add_options(app, prog);   // first: later options show their defaults in --help
//   ... add the program's own options ...
//   if (auto rc = bolter::log::parse(app, prog, argc, argv)) return *rc;
//   bolter::log::init(prog);                // then spdlog::warn(...), spdlog::error(...)
//
// Log lines go to stderr as
//   2026-12-19T19:55:01.123Z bolter-planner: warning: goal 3 rejected: ...
// (UTC time stamp, the program's name, the level, the message): grep for "bolter-planner:" or
// ": error:", journald adds its own time and unit. Colour only when stderr is a terminal.
// stdout stays for the lines other programs read (READY, SUMMARY, reports), unchanged by the
// level. `--log-level` takes trace, debug, info, warning, error or off (default info).
// `--version` prints the project version, its git revision and the DDS vendors' versions.
#include <spdlog/spdlog.h>

#include <optional>
#include <string>
#include <string_view>

namespace CLI {
class App;
}

namespace bolter::log {

struct Program {
  std::string name;                // e.g. "bolter-planner": the prefix of every log line
  std::string log_level = "info";  // --log-level
};

// "bolter-planner 0.1.0 (git 4a750d2), Fast DDS 2.9.1, Cyclone DDS 0.10.2"
std::string version_string(std::string_view program);

// Adds --log-level and --version, and makes every option added after this show its default in
// --help.
void add_options(CLI::App& app, Program& program);

// The level named as --log-level takes it; throws std::invalid_argument for another word.
spdlog::level::level_enum parse_level(std::string_view name);

// Parses the command line. Empty: go on; otherwise the program's exit code: 0 after --help or
// --version, 2 (bad usage) after an error, printed as a log line that names the problem. An
// unknown option is named even when a required one is missing too (CLI11 alone reports only
// the missing one).
std::optional<int> parse(CLI::App& app, const Program& program, int argc, const char* const* argv);

// What parse() says of a failed parse: CLI11's message, led by the unknown arguments if any.
std::string parse_error_message(const CLI::App& app, const std::exception& error);

// Sets up the default logger as described above.
void init(const Program& program);

}  // namespace bolter::log
