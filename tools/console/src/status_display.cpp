// What the console shows of the live system: the status table (joints, controllers, service
// heartbeats, the last goal) and the one-line --watch view.
#include <fmt/format.h>

#include <bolter/goals/goals.hpp>
#include <cmath>
#include <iostream>
#include <thread>

#include "session.hpp"

namespace bolter::console_cli {

using namespace std::chrono_literals;

std::string Session::joint_name(int j) const {
  if (params_) return params_->joints[static_cast<std::size_t>(j)].name;
  return "joint" + std::to_string(j + 1);
}

void Session::watch_line() {
  std::lock_guard lock(seen_.m);
  std::string pos;
  double worst = 0.0;
  int worst_joint = 0;
  for (int j = 0; j < 6; ++j) {
    const auto& s = seen_.state[static_cast<std::size_t>(j)];
    const auto& sp = seen_.setpoint[static_cast<std::size_t>(j)];
    const auto& r = seen_.reference[static_cast<std::size_t>(j)];
    pos += s ? fmt::format(" {:.4f}", s->position())
             : (sp ? fmt::format(" {:.4f}*", sp->position()) : std::string(" -"));
    if (s && r && std::abs(r->position() - s->position()) > std::abs(worst)) {
      worst = r->position() - s->position();
      worst_joint = j + 1;
    }
  }
  std::cout << fmt::format("  [{}] x(m):{}{}", state_tick(), pos,
                           worst_joint ? fmt::format(" | max |ref-x| {:.2f} mm (joint {})",
                                                     std::abs(worst) * 1e3, worst_joint)
                                       : std::string())
            << std::endl;
}

std::string Session::state_tick() const {
  for (const auto& s : seen_.state) {
    if (s) return fmt::format("tick {}", s->header().tick());
  }
  for (const auto& s : seen_.setpoint) {
    if (s) return fmt::format("setpoint tick {}", s->header().tick());
  }
  return "no data";
}

void Session::print_status() {
  // Give the streams a moment to deliver if nothing has arrived yet.
  const auto deadline = Clock::now() + 500ms;
  while (Clock::now() < deadline) {
    {
      std::lock_guard lock(seen_.m);
      bool any = false;
      for (const auto& s : seen_.state) any |= s.has_value();
      for (const auto& s : seen_.setpoint) any |= s.has_value();
      if (any && !seen_.heartbeats.empty()) break;
    }
    std::this_thread::sleep_for(20ms);
  }
  std::lock_guard lock(seen_.m);
  auto num = [](const auto& o, auto get, const char* f) {
    return o ? fmt::format(fmt::runtime(f), get(*o)) : std::string("-");
  };
  std::cout << fmt::format("status ({}):\n", state_tick());
  std::cout << fmt::format("  {:<2} {:<14} {:>10} {:>10} {:>10} {:>10} {:>9}  {}\n", "j", "name",
                           "position", "velocity", "setpoint", "reference", "ref-x mm",
                           "controller");
  for (int j = 0; j < 6; ++j) {
    const auto i = static_cast<std::size_t>(j);
    const auto& s = seen_.state[i];
    const auto& sp = seen_.setpoint[i];
    const auto& r = seen_.reference[i];
    const auto& c = seen_.controller[i];
    std::string err = "-";
    if (c) {
      err = fmt::format("{:+.3f}", c->tracking_error() * 1e3);
    } else if (s && r) {
      err = fmt::format("{:+.3f}", (r->position() - s->position()) * 1e3);
    }
    std::string ctrl = "-";
    if (c) {
      ctrl = fmt::format("{} {}{}{}", bolter::msgs::enum_short_name(c->mode()),
                         c->controller_type().to_string(), c->saturated() ? " SATURATED" : "",
                         c->message().size() ? " (" + c->message().to_string() + ")" : "");
    }
    std::cout << fmt::format(
        "  {:<2} {:<14} {:>10} {:>10} {:>10} {:>10} {:>9}  {}\n", j + 1, joint_name(j),
        num(
            s, [](const msg::JointState& x) { return x.position(); }, "{:.5f}"),
        num(
            s, [](const msg::JointState& x) { return x.velocity(); }, "{:+.4f}"),
        num(
            sp, [](const msg::JointSetpoint& x) { return x.position(); }, "{:.5f}"),
        num(
            r, [](const msg::ShapedReference& x) { return x.position(); }, "{:.5f}"),
        err, ctrl);
  }
  if (seen_.heartbeats.empty()) {
    std::cout << "  services: no heartbeats\n";
  } else {
    std::cout << "  services:\n";
    const auto now = Clock::now();
    for (const auto& [name, beat] : seen_.heartbeats) {
      const double age = std::chrono::duration<double>(now - beat.at).count();
      const bool lost = age > 3.0 * beat.hb.period_s();
      std::cout << fmt::format("    {:<22} {:<5} {:<8} {:.1f} s ago{}  {}\n", name,
                               lost ? "LOST" : bolter::msgs::enum_short_name(beat.hb.health()),
                               beat.hb.vendor().to_string(), age, lost ? "" : "",
                               beat.hb.message().to_string());
    }
  }
  std::cout << "  " << describe_authority() << "\n";
  if (last_goal_ != 0) {
    auto it = seen_.statuses.find(last_goal_);
    if (it != seen_.statuses.end() && !it->second.empty()) {
      std::cout << fmt::format("  last goal {}: {}\n", last_goal_number_,
                               bolter::goals::state_name(it->second.back().state()));
    }
  }
  std::cout << std::flush;
}

}  // namespace bolter::console_cli
