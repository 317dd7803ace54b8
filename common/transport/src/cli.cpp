#include <bolter/transport/catalogue.hpp>
#include <bolter/transport/cli.hpp>

#include <CLI/CLI.hpp>

namespace bolter::transport {

void add_transport_options(CLI::App& app, ParticipantOptions& options) {
  // Defaults come from the environment; a malformed variable is reported when the option is
  // parsed (the callback below runs for the default too).
  app.add_option_function<std::string>(
         "--dds-vendor",
         [&options](const std::string& name) {
           try {
             options.vendor = parse_vendor(name);
           } catch (const Error& e) {
             throw CLI::ValidationError("--dds-vendor", e.what());
           }
         },
         "DDS implementation: fast or cyclone (default: $BOLTER_DDS_VENDOR, else cyclone)")
      ->envname(std::string(kVendorEnv));
  app.add_option_function<std::string>(
         "--dds-domain",
         [&options](const std::string& text) {
           try {
             options.domain = parse_domain(text);
           } catch (const Error& e) {
             throw CLI::ValidationError("--dds-domain", e.what());
           }
         },
         "DDS domain id 0..232 (default: $BOLTER_DDS_DOMAIN, else 0)")
      ->envname(std::string(kDomainEnv));
  app.add_option_function<std::string>(
      "--arm",
      [&options](const std::string& arm) {
        if (const auto error = arm_name_error(arm)) throw CLI::ValidationError("--arm", *error);
        options.arm = arm;
      },
      "The boom this process serves on a machine with several: its per-arm topics are named "
      "bolter/ARM/... (default: none, a one-boom machine's plain names)");
  app.add_option("--dds-config", options.config_file,
                 "vendor configuration file (Fast DDS XML profiles or Cyclone DDS XML)")
      ->check(CLI::ExistingFile);
}

}  // namespace bolter::transport
