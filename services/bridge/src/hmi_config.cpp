#include "hmi_config.hpp"

#include "hmi_plans.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <bolter/app/paths.hpp>
#include <bolter/config/params.hpp>
#include <bolter/msgs/idl_text.hpp>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace bolter::bridge {

namespace fs = std::filesystem;

std::string hmi_config_json(const std::string& params_file, const std::vector<std::string>& arms) {
  nlohmann::json j = {
      {"params", params_file.empty() ? "" : fs::path(params_file).filename().string()},
      {"joints", nlohmann::json::array()},
      {"poses", nlohmann::json::array()},
      {"arms", arms}};
  if (params_file.empty()) return j.dump();
  const auto params = config::load_params(params_file);
  for (const auto& joint : params.joints)
    j["joints"].push_back({{"id", joint.id},
                           {"name", joint.name},
                           {"position_min_m", joint.limits.position_min_m},
                           {"position_max_m", joint.limits.position_max_m},
                           {"velocity_max_m_s", joint.limits.velocity_max_m_s}});
  for (const auto& pose : params.poses)
    j["poses"].push_back({{"name", pose.name}, {"position_m", pose.position_m}});
  return j.dump();
}

StaticSite hmi_site(const std::string& web_root, const HmiInputs& in) {
  StaticSite site;
  std::error_code ec;
  if (!web_root.empty()) {
    if (!fs::is_directory(web_root, ec))
      throw std::invalid_argument(fmt::format("--web-root {}: not a directory", web_root));
    site.root = web_root;
  } else {
    try {
      const fs::path dir = app::self().web_dir;
      if (fs::is_regular_file(dir / "index.html", ec))
        site.root = dir;
      else
        spdlog::warn(
            "no web HMI at {} (built only when node was found at configure time): "
            "HTTP requests get 404",
            dir.string());
    } catch (const app::LayoutError& e) {
      spdlog::warn("no web HMI: {}", e.what());
    }
  }
  nlohmann::json config = nlohmann::json::parse(hmi_config_json(in.params_file, in.arms));
  config["plans"] = hmi_plans(in.plans_dir, in.geometry_file, in.params_file, in.arms);
  for (const auto& p : config["plans"])
    if (p.contains("error"))
      spdlog::warn("plan {} not offered to the HMI: {}", p["file"].get<std::string>(),
                   p["error"].get<std::string>());
  site.generated["/config.json"] = config.dump();
  // The whole IDL: the HMI names status bits and enum values by its constants (a channel's
  // schema carries its types, not the module's constants).
  site.generated["/bolter.idl"] = std::string(msgs::idl_source());
  return site;
}

}  // namespace bolter::bridge
