#pragma once
// What the bridge serves the web HMI besides its files: /config.json, the joints' names and
// position limits and the named poses of the deployment's parameter file (the planner's, given
// to every service by bolter-launch), so that the HMI's pose buttons are the poses the planner
// knows and nothing is declared twice. No DDS.
#include <string>
#include <vector>

#include "static_files.hpp"

namespace bolter::bridge {

// The HMI's configuration as JSON: {"params": FILE, "joints": [{"id", "name", "position_min_m",
// "position_max_m", "velocity_max_m_s"}], "poses": [{"name", "position_m": [6]}], "arms":
// [NAME...]}; without a parameter file ("") joints and poses are empty lists. `arms`: the booms
// whose per-arm topics the bridge serves as bolter/ARM/... (--arms), empty for one boom under
// the plain names. Throws bolter::config::ConfigError naming what is wrong with the file.
std::string hmi_config_json(const std::string& params_file,
                            const std::vector<std::string>& arms = {});

// What the HMI is given besides the parameter file: the booms (--arms) and the bolting plans it
// offers (hmi_plans.hpp: the plans directory, checked through the geometry file's booms).
struct HmiInputs {
  std::string params_file;
  std::vector<std::string> arms;
  std::string plans_dir;
  std::string geometry_file;
};

// The site the bridge serves: `web_root`, or when empty the HMI installed with the binaries
// (bolter::app::self().web_dir; left empty, with a warning, when there is none), /config.json
// (with "plans") and /bolter.idl (the whole IDL of this build). Throws std::invalid_argument
// when a `web_root` or plans directory given is not a directory.
StaticSite hmi_site(const std::string& web_root, const HmiInputs& inputs);

}  // namespace bolter::bridge
