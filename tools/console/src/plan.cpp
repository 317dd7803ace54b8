// The console's bolting plans: `plan FILE` reads the plan, checks every hole through the boom's
// inverse kinematics (nothing moves when one cannot be drilled), and positions the first hole;
// `confirm` drills it (approach, retract) and positions the next (common/bolting runner.hpp).
// Each hole's positioning error is the planner's (its completed status, from the joint states
// through the forward kinematics).
#include <fmt/format.h>

#include <bolter/kinematics/boom.hpp>
#include <iostream>

#include "session.hpp"

namespace bolter::console_cli {

using Phase = bolter::bolting::PlanRunner::Phase;

int Session::start_plan(const std::string& file) {
  if (plan_ && plan_->phase() != Phase::kDone && plan_->phase() != Phase::kFailed) {
    std::cout << "plan: " << plan_->plan().source << " is still running (confirm, or stop)\n";
    return kExitRejected;
  }
  if (opt_.geometry.empty() || opt_.params.empty()) {
    std::cout << "plan: needs --geometry FILE and --params FILE (every hole is checked through "
                 "the boom's inverse kinematics before anything moves)\n";
    return kExitUsage;
  }
  try {
    bolter::bolting::Plan plan = bolter::bolting::load_plan(file);
    // The boom this console commands: its --arm's, or a one-boom machine's (the geometry's
    // first boom); its geometry is the geometry file's boom of that name.
    const auto geometry = bolter::kinematics::load_geometry(opt_.geometry);
    const std::string arm = bolter::kinematics::boom_placement(geometry, opt_.transport.arm).name;
    if (arm != plan.boom)
      throw std::invalid_argument(fmt::format(
          "{}: the plan is for the {} boom (its 'boom' key); this console commands the {} boom",
          file, plan.boom, arm));
    const bolter::kinematics::Boom boom(bolter::kinematics::boom_geometry(geometry, arm),
                                        bolter::kinematics::load_joint_limits(opt_.params));
    bolter::bolting::check(plan, boom);
    say(fmt::format("plan {}: {} holes, boom {}, every hole inside the workspace", file,
                    plan.holes.size(), plan.boom));
    plan_.emplace(std::move(plan));
  } catch (const std::exception& e) {
    std::cout << "plan refused: " << e.what() << std::endl;
    return kExitUsage;
  }
  return drive_plan();
}

int Session::confirm_plan() {
  if (!plan_ || !plan_->confirm()) {
    std::cout << "confirm: no plan is waiting for a confirmation\n";
    return kExitRejected;
  }
  return drive_plan();
}

int Session::drive_plan() {
  while (plan_->phase() == Phase::kSend) {
    bc::Command c;
    c.kind = bc::CommandKind::kGoal;
    c.goal = plan_->goal();
    c.text = plan_->describe();
    const bool positioning = c.goal.kind == bolter::goals::Kind::kToolPose;
    int rc = send_goal(c);
    plan_->sent();
    if (rc == kExitOk) rc = wait_done(opt_.done_timeout_s);
    std::optional<msg::GoalStatus> end;
    {
      std::lock_guard lock(seen_.m);
      if (auto it = seen_.statuses.find(last_goal_); it != seen_.statuses.end())
        for (const auto& s : it->second)
          if (s.state() == msg::GOAL_COMPLETED || s.state() == msg::GOAL_STOPPED ||
              s.state() == msg::GOAL_REJECTED)
            end = s;
    }
    plan_->finished(end && end->state() == msg::GOAL_COMPLETED,
                    end ? end->reason().to_string() : std::string("no answer"));
    if (positioning && plan_->phase() == Phase::kWaitConfirm) {
      const auto& r = plan_->results().back();
      // Always printed: the hole's record for the operator.
      std::cout << fmt::format("hole {} ({}): {}", r.number, r.label, end->reason().to_string())
                << std::endl;
    }
    if (rc != kExitOk && plan_->phase() != Phase::kFailed) return rc;
  }
  switch (plan_->phase()) {
    case Phase::kWaitConfirm:
      std::cout << plan_->describe() << std::endl;
      return kExitOk;
    case Phase::kDone:
      std::cout << plan_->describe() << std::endl;
      return kExitOk;
    case Phase::kFailed:
      std::cout << plan_->describe() << std::endl;
      return kExitRejected;
    default:
      return kExitOk;
  }
}

}  // namespace bolter::console_cli
