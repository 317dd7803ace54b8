#pragma once
// Executing a bolting plan hole by hole (no DDS): what to send next, when to wait for the
// operator, and each hole's positioning error. The console and the launcher drive it with the
// planner's goal statuses and the operator's confirmations.
//
// Per hole: drill-at the standoff point (the planner moves the bit, straight if it can) ->
// completed, with the planner's "bit error P mm A deg" (measured from the joint states through
// the forward kinematics once settled) -> wait for confirm -> approach standoff + depth ->
// completed -> retract the same -> completed -> the next hole. A goal that is rejected or
// stopped ends the run (failed, with the reason).
#include <optional>
#include <string>
#include <vector>

#include "bolter/bolting/plan.hpp"
#include "bolter/goals/goals.hpp"

namespace bolter::bolting {

struct HoleResult {
  int number = 0;
  std::string label;
  double bit_error_mm = -1.0;  // from the drill-at's completed status (-1: none reported)
  double angle_error_deg = -1.0;
};

// "bit error P mm A deg" in a planner's reason; nullopt when it holds none.
std::optional<std::pair<double, double>> parse_bit_error(std::string_view reason);

class PlanRunner {
 public:
  enum class Phase { kSend, kWaitGoal, kWaitConfirm, kDone, kFailed };

  explicit PlanRunner(Plan plan);

  Phase phase() const { return phase_; }
  // kSend: the goal to send now (then sent()); its text for the operator.
  const goals::Goal& goal() const { return goal_; }
  std::string describe() const;  // "hole 2/9 (row 1 hole 2): drill-at ..." / the prompt
  void sent();
  // The sent goal's end: completed (reason: the planner's), or rejected/stopped (failed).
  void finished(bool completed, const std::string& reason);
  // The operator's go-ahead (kWaitConfirm only; false otherwise).
  bool confirm();

  const std::vector<HoleResult>& results() const { return results_; }
  const std::string& failure() const { return failure_; }
  const Plan& plan() const { return plan_; }
  int hole_index() const { return hole_; }

 private:
  enum class Step { kPosition, kApproach, kRetract };
  void prepare();

  Plan plan_;
  int hole_ = 0;
  Step step_ = Step::kPosition;
  Phase phase_ = Phase::kSend;
  goals::Goal goal_;
  std::vector<HoleResult> results_;
  std::string failure_;
};

}  // namespace bolter::bolting
