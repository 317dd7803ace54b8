#include "bolter/bolting/runner.hpp"

#include <fmt/format.h>

#include <cstdio>

namespace bolter::bolting {

std::optional<std::pair<double, double>> parse_bit_error(std::string_view reason) {
  const auto at = reason.find("bit error ");
  if (at == std::string_view::npos) return std::nullopt;
  double mm = 0.0, deg = 0.0;
  const std::string tail(reason.substr(at));
  if (std::sscanf(tail.c_str(), "bit error %lf mm %lf deg", &mm, &deg) != 2) return std::nullopt;
  return std::pair{mm, deg};
}

PlanRunner::PlanRunner(Plan plan) : plan_(std::move(plan)) {
  if (plan_.holes.empty()) throw PlanError(plan_.source + ": no holes");
  prepare();
}

void PlanRunner::prepare() {
  const Hole& h = plan_.holes[static_cast<std::size_t>(hole_)];
  goal_ = goals::Goal{};
  switch (step_) {
    case Step::kPosition:
      goal_.kind = goals::Kind::kToolPose;
      for (int i = 0; i < 3; ++i) {
        goal_.tool_position[static_cast<std::size_t>(i)] = h.standoff_m[i];
        goal_.tool_direction[static_cast<std::size_t>(i)] = h.direction_m[i];
      }
      break;
    case Step::kApproach:
      goal_.kind = goals::Kind::kFeed;
      goal_.feed = plan_.feed_travel_m();
      break;
    case Step::kRetract:
      goal_.kind = goals::Kind::kFeed;
      goal_.feed = -plan_.feed_travel_m();
      break;
  }
  phase_ = Phase::kSend;
}

std::string PlanRunner::describe() const {
  const Hole& h = plan_.holes[static_cast<std::size_t>(
      std::min<int>(hole_, static_cast<int>(plan_.holes.size()) - 1))];
  const std::string where = fmt::format("hole {}/{} ({})", h.number, plan_.holes.size(), h.label);
  switch (phase_) {
    case Phase::kWaitConfirm:
      return fmt::format("{} at its standoff: confirm to drill", where);
    case Phase::kDone:
      return fmt::format("plan {}: {} holes drilled", plan_.source, results_.size());
    case Phase::kFailed:
      return fmt::format("plan {} stopped at {}: {}", plan_.source, where, failure_);
    default:
      return fmt::format("{}: {}", where, goals::format(goal_));
  }
}

void PlanRunner::sent() {
  if (phase_ == Phase::kSend) phase_ = Phase::kWaitGoal;
}

void PlanRunner::finished(bool completed, const std::string& reason) {
  if (phase_ != Phase::kWaitGoal) return;
  if (!completed) {
    failure_ = fmt::format("{} was not completed: {}", goals::format(goal_), reason);
    phase_ = Phase::kFailed;
    return;
  }
  const Hole& h = plan_.holes[static_cast<std::size_t>(hole_)];
  switch (step_) {
    case Step::kPosition: {
      HoleResult res{h.number, h.label, -1.0, -1.0};
      if (auto e = parse_bit_error(reason)) std::tie(res.bit_error_mm, res.angle_error_deg) = *e;
      results_.push_back(res);
      step_ = Step::kApproach;
      prepare();
      phase_ = Phase::kWaitConfirm;
      return;
    }
    case Step::kApproach:
      step_ = Step::kRetract;
      prepare();
      return;
    case Step::kRetract:
      if (++hole_ == static_cast<int>(plan_.holes.size())) {
        phase_ = Phase::kDone;
        return;
      }
      step_ = Step::kPosition;
      prepare();
      return;
  }
}

bool PlanRunner::confirm() {
  if (phase_ != Phase::kWaitConfirm) return false;
  phase_ = Phase::kSend;
  return true;
}

}  // namespace bolter::bolting
