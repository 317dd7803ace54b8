#pragma once

// GCC 12 reports a false -Wnull-dereference inside CLI11's inline string helpers
// (CLI::detail::split) in every optimised TU that includes it; the code is not ours.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wnull-dereference"
#include <CLI/CLI.hpp>
#pragma GCC diagnostic pop

#include <bolter/transport/participant.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace bolter::transport {

// Adds the transport's command-line options to a CLI11 app, writing into `options`:
//   --dds-vendor fast|cyclone   (default: $BOLTER_DDS_VENDOR, else cyclone)
//   --dds-domain N              (default: $BOLTER_DDS_DOMAIN, else 0)
//   --dds-config FILE           vendor configuration file (must exist)
// Bad values make CLI11 report an error naming the option (exit code non-zero via app.exit).
void add_transport_options(CLI::App& app, ParticipantOptions& options);

// Adds --arms A,B (comma-separated or repeated, each a valid arm name) for a process that serves
// several of the machine's booms at once, each on its arm's topics: `what` says what it does
// with them. arms_error() judges the list against the process's --arm once parsed.
CLI::Option* add_arms_option(CLI::App& app, std::vector<std::string>& arms,
                             const std::string& what);
// What is wrong with --arms beside --arm `arm`: an arm named twice, or both options given;
// nothing when they can be used.
std::optional<std::string> arms_error(const std::vector<std::string>& arms, std::string_view arm);

}  // namespace bolter::transport
