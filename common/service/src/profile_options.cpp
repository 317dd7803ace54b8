#include "bolter/services/profile_options.hpp"

#include <fmt/format.h>

namespace bolter::services {

ProfileOptions::ProfileOptions(CLI::App& app, ProfileFlags flags) {
  app.add_option("--profile", file_,
                 "Transport profile of the deployment (YAML: name, layout, hot_qos, "
                 "command_qos; common/service/README.md), the same file in every process")
      ->check(CLI::ExistingFile);
  if (flags.topics)
    layout_opt_ =
        app.add_option("--topics", layout_,
                       "per-joint: the controllers' states and references on "
                       "bolter/joint_state/<j> and bolter/reference/<j> (default); keyed: the "
                       "catalogue topics only (the profile's layout)")
            ->check(CLI::IsMember({"per-joint", "keyed"}));
  if (flags.hot_qos)
    hot_opt_ = app.add_option("--hot-qos", hot_qos_,
                              "QoS of the hot-path endpoints: control (best-effort) | "
                              "no-deadline | reliable | reliable-no-deadline (the profile's "
                              "hot_qos); the same in every process of a deployment")
                   ->check(CLI::IsMember(hot_path_qos_names()));
  if (flags.command_qos)
    command_opt_ =
        app.add_option("--command-qos", command_qos_,
                       "QoS of bolter/valve_command: control (the catalogue's: 3 ms deadline) | "
                       "no-deadline (default) | reliable | reliable-no-deadline (the profile's "
                       "command_qos); the same in the controllers and the emulator")
            ->check(CLI::IsMember(hot_path_qos_names()));
}

TransportProfile ProfileOptions::resolve() const {
  const bool from_file = !file_.empty();
  TransportProfile p = from_file ? load_transport_profile(file_) : TransportProfile{};
  // A given flag overrides the default, and must agree with a given file.
  const auto apply = [&](CLI::Option* opt, const char* key, const std::string& flag_value,
                         std::string current, auto&& set) {
    if (!opt || opt->count() == 0) return;
    if (from_file && flag_value != current)
      throw ProfileError(fmt::format("{} {} conflicts with --profile {} ({}: {})", opt->get_name(),
                                     flag_value, file_, key, current));
    set(flag_value);
  };
  apply(layout_opt_, "layout", layout_, to_string(p.layout),
        [&](const std::string& v) { p.layout = parse_topic_layout(v); });
  apply(hot_opt_, "hot_qos", hot_qos_, p.hot_qos, [&](const std::string& v) { p.hot_qos = v; });
  apply(command_opt_, "command_qos", command_qos_, p.command_qos,
        [&](const std::string& v) { p.command_qos = v; });
  return p;
}

}  // namespace bolter::services
