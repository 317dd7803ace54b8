#include "bolter/log/log.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <unistd.h>

#include <stdexcept>

// GCC 12's false -Wnull-dereference in CLI11's string helpers (as in bolter/transport/cli.hpp).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wnull-dereference"
#include <CLI/CLI.hpp>
#pragma GCC diagnostic pop

namespace bolter::log {

namespace {
constexpr std::string_view kLevels = "trace, debug, info, warning, error or off";
}

std::string version_string(std::string_view program) {
  return fmt::format("{} {} (git {}), Fast DDS {}, Cyclone DDS {}", program, BOLTER_VERSION,
                     BOLTER_GIT_REVISION, BOLTER_FASTDDS_VERSION, BOLTER_CYCLONEDDS_VERSION);
}

spdlog::level::level_enum parse_level(std::string_view name) {
  using L = spdlog::level::level_enum;
  if (name == "trace") return L::trace;
  if (name == "debug") return L::debug;
  if (name == "info") return L::info;
  if (name == "warning" || name == "warn") return L::warn;
  if (name == "error") return L::err;
  if (name == "off") return L::off;
  throw std::invalid_argument(fmt::format("log level '{}': use {}", name, kLevels));
}

void add_options(CLI::App& app, Program& program) {
  app.option_defaults()->always_capture_default();
  app.set_version_flag("--version", version_string(program.name),
                       "Print the version (project, git revision, DDS vendors) and exit");
  app.add_option("--log-level", program.log_level,
                 fmt::format("Least severe log messages shown on stderr: {}", kLevels))
      ->check([](const std::string& v) {
        try {
          parse_level(v);
          return std::string();
        } catch (const std::invalid_argument& e) {
          return std::string(e.what());
        }
      });
}

std::string parse_error_message(const CLI::App& app, const std::exception& error) {
  const auto extra = app.remaining(true);
  if (dynamic_cast<const CLI::ExtrasError*>(&error) || extra.empty()) return error.what();
  return fmt::format("unknown option or argument: {} (and {})", fmt::join(extra, " "),
                     error.what());
}

std::optional<int> parse(CLI::App& app, const Program& program, int argc, const char* const* argv) {
  try {
    app.parse(argc, argv);
    return std::nullopt;
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    init(Program{program.name});
    spdlog::error("{} ({} --help lists the options)", parse_error_message(app, e), program.name);
    return 2;
  }
}

void init(const Program& program) {
  auto sink = std::make_shared<spdlog::sinks::stderr_color_sink_mt>(
      ::isatty(STDERR_FILENO) ? spdlog::color_mode::automatic : spdlog::color_mode::never);
  auto logger = std::make_shared<spdlog::logger>(program.name, std::move(sink));
  // %l is "warning" / "error": the words users and the launcher's --quiet filter look for.
  logger->set_pattern("%Y-%m-%dT%H:%M:%S.%eZ %n: %^%l%$: %v", spdlog::pattern_time_type::utc);
  logger->set_level(parse_level(program.log_level));
  logger->flush_on(spdlog::level::trace);  // every line at once: logs interleave with stdout
  spdlog::set_default_logger(std::move(logger));
}

}  // namespace bolter::log
