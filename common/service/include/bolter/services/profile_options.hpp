#pragma once
// The transport-profile options every service takes: --profile FILE (transport_profile.hpp) and,
// kept working, the older per-setting flags --topics, --hot-qos and --command-qos of the services
// that had them. A flag given together with --profile must say the same as the profile; a
// different value is a usage error naming both.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wnull-dereference"  // CLI11's inline helpers (cli.hpp)
#include <CLI/CLI.hpp>
#pragma GCC diagnostic pop

#include <string>

#include "bolter/services/transport_profile.hpp"

namespace bolter::services {

// Which of the older flags a service offers.
struct ProfileFlags {
  bool topics = false;       // --topics per-joint|keyed
  bool hot_qos = false;      // --hot-qos NAME
  bool command_qos = false;  // --command-qos NAME
};

class ProfileOptions {
 public:
  ProfileOptions(CLI::App& app, ProfileFlags flags);
  // After parsing: the profile of --profile (or the defaults) with the flags applied. Throws
  // ProfileError for an unreadable or invalid file and for a flag that contradicts it.
  TransportProfile resolve() const;
  const std::string& file() const { return file_; }  // --profile, empty when not given

 private:
  std::string file_;
  std::string layout_ = "per-joint";
  std::string hot_qos_ = "no-deadline";
  std::string command_qos_ = "no-deadline";
  CLI::Option* layout_opt_ = nullptr;
  CLI::Option* hot_opt_ = nullptr;
  CLI::Option* command_opt_ = nullptr;
};

}  // namespace bolter::services
