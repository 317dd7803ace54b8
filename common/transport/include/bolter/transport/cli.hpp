#pragma once

// GCC 12 reports a false -Wnull-dereference inside CLI11's inline string helpers
// (CLI::detail::split) in every optimised TU that includes it; the code is not ours.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wnull-dereference"
#include <CLI/CLI.hpp>
#pragma GCC diagnostic pop

#include <bolter/transport/participant.hpp>

namespace bolter::transport {

// Adds the transport's command-line options to a CLI11 app, writing into `options`:
//   --dds-vendor fast|cyclone   (default: $BOLTER_DDS_VENDOR, else cyclone)
//   --dds-domain N              (default: $BOLTER_DDS_DOMAIN, else 0)
//   --dds-config FILE           vendor configuration file (must exist)
// Bad values make CLI11 report an error naming the option (exit code non-zero via app.exit).
void add_transport_options(CLI::App& app, ParticipantOptions& options);

}  // namespace bolter::transport
