#pragma once
// The bolting plans the web HMI offers (/config.json's "plans"): every *.yaml of a plans
// directory, read and checked as the console checks a plan (common/bolting: every hole through
// the inverse kinematics of the boom that drills it, the geometry file's boom of the plan's
// `boom`, within the parameter file's limits), and for each hole the goals the plan runner
// sends for it (bolting::PlanRunner): the positioning drill-at, then after the operator's
// confirmation the approach and the retract, as OperatorGoal kind and target. A file that
// cannot be used is listed with its error instead of its holes. No DDS.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace bolter::bridge {

// [{"file", "boom", "arm", "holes": [{"number", "label", "line", "collar_m",
//   "direction_m", "standoff_m", "position": GOAL, "drill": [GOAL, GOAL]}]} | {"file", "error"}],
// GOAL = {"kind": GoalKind value, "target": [6], "text": what the console would print}, files
// in name order. `arms`: the booms the bridge serves (--arms); a plan for a boom not among them
// is listed with an error. Without arms the machine has one boom, the geometry's first: a plan
// for it has "arm" "", any other an error. `dir` empty or missing: no plans. Throws
// std::invalid_argument when `dir` is given but not a directory.
nlohmann::json hmi_plans(const std::string& dir, const std::string& geometry_file,
                         const std::string& params_file, const std::vector<std::string>& arms);

}  // namespace bolter::bridge
