#include <bolter/transport/catalogue.hpp>
#include <bolter/transport/cli.hpp>

#include <CLI/CLI.hpp>
#include <set>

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

CLI::Option* add_arms_option(CLI::App& app, std::vector<std::string>& arms,
                             const std::string& what) {
  return app.add_option("--arms", arms, what)->delimiter(',')->check([](const std::string& arm) {
    return arm_name_error(arm).value_or("");
  });
}

std::optional<std::string> arms_error(const std::vector<std::string>& arms, std::string_view arm) {
  if (!arms.empty() && !arm.empty())
    return "--arms serves every arm it names in this one process; it does not go with --arm";
  if (std::set<std::string>(arms.begin(), arms.end()).size() != arms.size())
    return "--arms names an arm twice";
  return std::nullopt;
}

}  // namespace bolter::transport
