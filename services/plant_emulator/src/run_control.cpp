#include "bolter/plant_emulator/run_control.hpp"

namespace bolter::plant_emulator {

RunControl::RunControl(const std::vector<std::uint64_t>& breakpoints)
    : breakpoints_(breakpoints.begin(), breakpoints.end()) {}

bool RunControl::apply(std::uint64_t seq, RunCommand command, std::uint64_t tick) {
  std::lock_guard lk(m_);
  if (seq <= newest_seq_) return false;
  newest_seq_ = seq;
  const bool paused = paused_at_ != kNone;
  switch (command) {
    case RunCommand::kResume:
      if (released_ == kNone || tick > released_) released_ = tick;
      break;
    case RunCommand::kPause:
      pause_requested_ = true;
      released_ = kNone;  // what was released before the request no longer is
      break;
    case RunCommand::kStepToTick:
      step_target_ = tick;
      if (paused && tick > paused_at_ && (released_ == kNone || released_ < paused_at_))
        released_ = paused_at_;
      break;
    case RunCommand::kStop:
      stop_ = true;
      break;
  }
  return true;
}

bool RunControl::pause_before(std::uint64_t k) const {
  std::lock_guard lk(m_);
  return breakpoints_.count(k) != 0 || pause_requested_ || (step_target_ && k >= *step_target_);
}

void RunControl::enter_pause(std::uint64_t k) {
  std::lock_guard lk(m_);
  paused_at_ = k;
  pause_requested_ = false;
  // A pause other than a breakpoint waits for a command sent during it.
  if (breakpoints_.count(k) == 0 && released_ != kNone && released_ >= k) released_ = kNone;
}

bool RunControl::released(std::uint64_t k) const {
  std::lock_guard lk(m_);
  return stop_ || (released_ != kNone && released_ >= k);
}

void RunControl::leave_pause(std::uint64_t k) {
  std::lock_guard lk(m_);
  paused_at_ = kNone;
  if (step_target_ && k >= *step_target_) step_target_.reset();
}

bool RunControl::stop_requested() const {
  std::lock_guard lk(m_);
  return stop_;
}

std::uint64_t RunControl::newest_seq() const {
  std::lock_guard lk(m_);
  return newest_seq_;
}

}  // namespace bolter::plant_emulator
