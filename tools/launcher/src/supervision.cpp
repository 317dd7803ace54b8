// The processes of a run: starting them, waiting for READY, their events while it runs (crashes,
// restarts, the plant's end), and the end of the run.
#include <fmt/format.h>

#include <algorithm>

#include <bolter/log/log.hpp>
#include <iostream>

#include "bolter/launcher/host_config.hpp"
#include "launch.hpp"

namespace bolter::launch_cli {

using namespace std::chrono_literals;

namespace {

// The emulator publishes ArmState every this many ticks (its --arm-state-every default) and
// never the end tick itself: a host without the plant sees at most this close to the end.
constexpr std::uint64_t kArmStateEvery = 10;
// After that, a host without the plant ends when the plant has left (its ArmState writer
// unmatched), or after this long.
constexpr double kRemoteEndGraceS = 5.0;

}  // namespace

void Launch::pump(std::chrono::milliseconds timeout) {
  for (const auto& ev : sup_->poll(timeout)) {
    const auto& name = sup_->name(ev.index);
    if (ev.kind == bl::ChildEvent::Kind::kExited) {
      const bool is_plant = plant_indices_.contains(ev.index);
      if (is_plant && ev.exit_code == 0) {
        // Every arm's plant ends at the same tick; the run has ended when the last one has.
        plant_finished_ = ++plants_finished_ == plant_indices_.size();
        say(fmt::format("{} finished (exit 0)", name));
      } else {
        // A crash the restart policy answers is reported and the run goes on (the safe state
        // holds the joint meanwhile); any other ends the run as failed.
        if (ev.restarting) {
          crashes_restarted_.push_back(name);
        } else if (opt_.keep_going) {
          crashes_kept_going_.push_back(name);
          stop_exit_reported_.insert(ev.index);
        } else {
          failed_ = true;
          stop_exit_reported_.insert(ev.index);
        }
        warn(fmt::format("process '{}' (pid {}) ended unexpectedly: {}", name, ev.pid,
                         bl::describe_exit(ev.exit_code, ev.signaled, ev.signal)));
      }
    } else if (ev.kind == bl::ChildEvent::Kind::kRestarted) {
      warn(
          fmt::format("restarted '{}' (restart {} of its policy)", name, sup_->restarts(ev.index)));
    }
  }
}

bool Launch::start_processes() {
  std::map<std::string, std::string> values = {
      {"domain", std::to_string(dep_.domain)},
      {"mode", bl::to_string(dep_.mode)},
      {"params", dep_.params.string()},
      {"geometry", dep_.geometry.string()},
      {"profile", dep_.transport_profile.string()},
      {"run_dir", opt_.run_dir.string()},
      {"record_dir", opt_.record_dir.string()},
      {"deployment", opt_.deployment.string()},
      {"duration_s", fmt::format("{:g}", static_cast<double>(end_tick_) * ts_)},
      {"ticks", std::to_string(end_tick_)},
      // The plant holds before tick 0; every later pause is a RUN_STEP_TO_TICK (run_scenario).
      {"breakpoints", "0"},
  };

  sup_ = std::make_unique<bl::Supervisor>([this](const std::string& n, std::string_view line) {
    if (!opt_.quiet || line.substr(0, 5) == "READY" || line.substr(0, 7) == "SUMMARY" ||
        line.find("error") != std::string::npos || line.find("warning") != std::string::npos)
      std::cout << "[" << n << "] " << line << "\n";
  });
  launched_ = Clock::now();
  for (const auto& p : dep_.processes) {
    auto v = values;
    v["vendor"] = p.vendor;
    v["name"] = p.name;
    v["joint"] = p.joint ? std::to_string(*p.joint) : "";
    v["arm"] = p.arm;
    v["params"] = p.params.string();
    bl::ChildSpec c;
    c.name = p.name;
    c.binary = p.binary;
    c.wait_ready = p.wait_ready;
    c.restart = p.restart;
    c.env = {{"BOLTER_DDS_VENDOR", p.vendor}, {"BOLTER_DDS_DOMAIN", std::to_string(dep_.domain)}};
    if (auto it = dds_env_.find(bl::identity_of(p)); it != dds_env_.end())
      c.env.insert(c.env.end(), it->second.begin(), it->second.end());
    try {
      for (const auto& a : p.args) c.args.push_back(bl::expand(a, v));
    } catch (const bl::DeploymentError& e) {
      warn(fmt::format("{}: process '{}': {}", dep_.file.string(), p.name, e.what()));
      return false;
    }
    try {
      const auto i = sup_->start(std::move(c));
      if (p.service == "bolter-plant-emulator" || p.binary.filename() == "bolter-plant-emulator")
        plant_indices_.insert(i);
    } catch (const std::exception& e) {
      warn(e.what());
      return false;
    }
  }
  std::string pids;
  for (size_t i = 0; i < sup_->size(); ++i)
    pids += fmt::format("{}{}={}", i ? " " : "", sup_->name(i), sup_->pid(i));
  say("started " + pids);
  return true;
}

bool Launch::wait_ready() {
  const auto deadline = launched_ + std::chrono::duration<double>(dep_.ready_timeout_s);
  while (!sup_->all_ready()) {
    if (interrupted() || failed_) return false;
    if (Clock::now() > deadline) {
      std::string missing;
      for (size_t i = 0; i < sup_->size(); ++i)
        if (!sup_->ready(i)) missing += (missing.empty() ? "" : ", ") + sup_->name(i);
      warn(fmt::format("not ready after {:.1f} s (ready_timeout_s): {}", dep_.ready_timeout_s,
                       missing));
      return false;
    }
    pump(20ms);
  }
  double last = 0.0;
  for (size_t i = 0; i < sup_->size(); ++i)
    if (auto r = sup_->ready_at(i))
      last = std::max(last, std::chrono::duration<double>(*r - launched_).count());
  say(fmt::format("all {} processes ready {:.3f} s after launch (every participant matched)",
                  sup_->size(), last));
  return true;
}

bool Launch::remote_plant_ended() {
  if (!plant_indices_.empty() || !has_plant_ || end_tick_ == 0) return false;
  {
    std::lock_guard lk(seen_.m);
    if (!seen_.plant_tick || *seen_.plant_tick + kArmStateEvery < end_tick_) return false;
  }
  if (!near_end_since_) near_end_since_ = Clock::now();
  if (std::all_of(arms_.begin(), arms_.end(),
                  [](const ArmLink& a) { return a.arm_reader.status().matched == 0; })) {
    say("the plant emulator reached the end and left");
    return true;
  }
  if (seconds_since(*near_end_since_) > kRemoteEndGraceS) {
    say(fmt::format("the plant emulator reached the end; still matched after {:.0f} s: stopping",
                    kRemoteEndGraceS));
    return true;
  }
  return false;
}

void Launch::wait_until_end() {
  while (!interrupted() && !failed_ && !plant_finished_ && !stalled()) {
    if (remote_plant_ended()) break;
    if (end_tick_ > 0) {
      std::lock_guard lk(seen_.m);
      if (seen_.plant_tick && *seen_.plant_tick >= end_tick_) break;
    }
    pump(5ms);
  }
}

}  // namespace bolter::launch_cli
