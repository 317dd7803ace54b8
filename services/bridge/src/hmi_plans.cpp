#include "hmi_plans.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <bolter/bolting/plan.hpp>
#include <bolter/bolting/runner.hpp>
#include <bolter/goals/goals.hpp>
#include <bolter/kinematics/boom.hpp>
#include <filesystem>
#include <optional>
#include <stdexcept>

namespace bolter::bridge {

namespace fs = std::filesystem;

namespace {

nlohmann::json vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

nlohmann::json step(const goals::Goal& g) {
  const msg::OperatorGoal m = goals::to_message(g);
  return {{"kind", static_cast<int>(m.kind())}, {"target", m.target()}, {"text", goals::format(g)}};
}

// The plan's holes with the goals the runner sends for each: driven offline, every goal taken
// as completed and every confirmation given, so the goals are the runner's own.
nlohmann::json holes(const bolting::Plan& plan) {
  nlohmann::json out = nlohmann::json::array();
  bolting::PlanRunner runner(plan);
  while (runner.phase() == bolting::PlanRunner::Phase::kSend) {
    const auto& h = plan.holes[static_cast<std::size_t>(runner.hole_index())];
    if (out.empty() || out.back()["number"] != h.number)
      out.push_back({{"number", h.number},
                     {"label", h.label},
                     {"line", h.line},
                     {"collar_m", vec(h.collar_m)},
                     {"direction_m", vec(h.direction_m)},
                     {"standoff_m", vec(h.standoff_m)},
                     {"drill", nlohmann::json::array()}});
    auto& hole = out.back();
    (hole.contains("position") ? hole["drill"].emplace_back() : hole["position"]) =
        step(runner.goal());
    runner.sent();
    runner.finished(true, "");
    if (runner.phase() == bolting::PlanRunner::Phase::kWaitConfirm) runner.confirm();
  }
  return out;
}

}  // namespace

nlohmann::json hmi_plans(const std::string& dir, const std::string& geometry_file,
                         const std::string& params_file, const std::vector<std::string>& arms) {
  nlohmann::json out = nlohmann::json::array();
  std::error_code ec;
  if (dir.empty() || !fs::exists(dir, ec)) return out;
  if (!fs::is_directory(dir, ec))
    throw std::invalid_argument(fmt::format("--plans {}: not a directory", dir));
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.path().extension() == ".yaml" && e.is_regular_file(ec)) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  // The geometry and the limits every plan is checked through, read once; when they cannot be
  // had, every plan is listed with that reason.
  std::optional<kinematics::Geometry> geometry;
  kinematics::Limits limits{};
  std::string unusable;
  try {
    if (geometry_file.empty() || params_file.empty())
      throw std::invalid_argument(
          "needs the boom's geometry and the parameter file (--geometry, --params): every "
          "hole is checked before it is offered");
    geometry = kinematics::load_geometry(geometry_file);
    limits = kinematics::load_joint_limits(params_file);
  } catch (const std::exception& e) {
    unusable = e.what();
  }
  for (const auto& file : files) {
    const std::string name = file.filename().string();
    try {
      if (!geometry) throw std::invalid_argument(unusable);
      const bolting::Plan plan = bolting::load_plan(file.string());
      std::string arm = plan.boom;
      if (arms.empty()) {
        const std::string& only = kinematics::boom_placement(*geometry, "").name;
        if (plan.boom != only)
          throw std::invalid_argument(fmt::format(
              "the plan is for the {} boom (its 'boom' key); this bridge's machine has one "
              "boom, {}",
              plan.boom, only));
        arm.clear();
      } else if (std::find(arms.begin(), arms.end(), plan.boom) == arms.end()) {
        throw std::invalid_argument(
            fmt::format("the plan is for the {} boom (its 'boom' key); this bridge serves {}",
                        plan.boom, fmt::join(arms, ", ")));
      }
      const kinematics::Boom boom(kinematics::boom_geometry(*geometry, plan.boom), limits);
      bolting::check(plan, boom);
      out.push_back({{"file", name}, {"boom", plan.boom}, {"arm", arm}, {"holes", holes(plan)}});
    } catch (const std::exception& e) {
      out.push_back({{"file", name}, {"error", e.what()}});
    }
  }
  return out;
}

}  // namespace bolter::bridge
