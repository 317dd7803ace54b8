#include "launch.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <stdlib.h>

#include <algorithm>
#include <bolter/log/log.hpp>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "bolter/launcher/host_config.hpp"

namespace bolter::launch_cli {

namespace fs = std::filesystem;

std::atomic<int> g_signal{0};
extern "C" void on_signal(int sig) { g_signal = sig; }

void say(const std::string& s) { std::cout << "bolter-launch: " << s << std::endl; }
void warn(const std::string& s) { spdlog::warn("{}", s); }

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

namespace {

std::set<std::string> shm_entries() {
  std::set<std::string> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator("/dev/shm", ec)) out.insert(e.path().filename());
  return out;
}

}  // namespace

bool Launch::write_dds_files() {
  // A host's share, or a secured deployment: this run's own DDS files (unicast to the host
  // list, or loopback; identities), for the launcher's participant and every process.
  if (!host_ && !dep_.security) return true;
  try {
    const auto dir = opt_.run_dir / "dds";
    fs::create_directories(dir);
    auto cfg =
        bl::host_dds(dep_, host_ ? &*host_ : nullptr, dir,
                     opt_.pki.empty() ? std::nullopt : std::optional<fs::path>(opt_.pki), true);
    for (const auto& [path, text] : cfg.files) {
      std::ofstream out(path);
      out << text;
      if (!out) throw std::runtime_error("cannot write " + path.string());
    }
    dds_env_ = std::move(cfg.env);
    const auto self = host_ ? bl::launcher_identity(*host_) : std::string("console");
    for (const auto& [k, v] : dds_env_.at(self)) ::setenv(k.c_str(), v.c_str(), 1);
  } catch (const std::exception& e) {
    warn(fmt::format("DDS configuration: {}", e.what()));
    return false;
  }
  return true;
}

int Launch::run() {
  // Breakpoints: tick 0 (start gate) and, in lockstep, every tick a scenario goal is due.
  breakpoints_.push_back(0);
  if (scenario_) {
    end_tick_ = to_tick(scenario_->end_time_s);
    if (dep_.mode == bl::Mode::kLockstep)
      for (const auto& st : scenario_->steps)
        if (!st.confirm) breakpoints_.push_back(goal_tick(st));  // a plan answers its confirms
  } else if (opt_.duration_s > 0) {
    end_tick_ = to_tick(opt_.duration_s);
  }
  std::sort(breakpoints_.begin(), breakpoints_.end());
  breakpoints_.erase(std::unique(breakpoints_.begin(), breakpoints_.end()), breakpoints_.end());
  while (!breakpoints_.empty() && end_tick_ > 0 && breakpoints_.back() >= end_tick_)
    breakpoints_.pop_back();
  if (breakpoints_.empty()) breakpoints_.push_back(0);

  if (!opt_.host.empty()) host_ = bl::find_host(dep_, opt_.host);
  if (!write_dds_files()) return 1;
  const auto shm_before = shm_entries();
  say(fmt::format(
      "deployment '{}'{} ({}, domain {}, {} processes){}", dep_.name,
      host_ ? fmt::format(" host {} ({} on {}{})", host_->name, host_->address, host_->interface,
                          host_->console ? ", console" : "")
            : "",
      bl::to_string(dep_.mode), dep_.domain, dep_.processes.size(),
      scenario_ ? fmt::format(", scenario {} ({} goals, end at {:.3f} s)", opt_.scenario.string(),
                              scenario_->steps.size(), scenario_->end_time_s)
                : ""));
  try {
    bt::ParticipantOptions po;
    po.vendor = bt::parse_vendor(host_ ? host_->vendor : dep_.vendor);
    po.domain = dep_.domain;
    po.name = "bolter-launch";
    participant_ = bt::Participant::create(po);
    std::vector<std::string> arm_names;
    for (const auto& a : dep_.arms) arm_names.push_back(a.name);
    if (arm_names.empty()) arm_names.emplace_back();  // one boom: the plain names
    seen_.arms = arm_names.size();
    arms_.resize(arm_names.size());
    for (std::size_t i = 0; i < arm_names.size(); ++i) {
      ArmLink& link = arms_[i];
      link.arm = arm_names[i];
      link.arm_reader = participant_->create_reader<msg::ArmState>(
          link.topic("bolter/arm_state"),
          bt::ReaderOptions<msg::ArmState>{
              .on_sample = [this, arm = link.arm](const msg::ArmState& a) {
                std::lock_guard lk(seen_.m);
                seen_.saw_tick(arm, a.header().tick());
              }});
      // Another host's launcher only watches (its identity may not publish).
      if (!drives()) continue;
      link.goal_writer = participant_->create_writer<msg::OperatorGoal>(link.topic("bolter/goal"));
      link.status_reader = participant_->create_reader<msg::GoalStatus>(
          link.topic("bolter/goal_status"),
          bt::ReaderOptions<msg::GoalStatus>{.on_sample = [this](const msg::GoalStatus& s) {
            // Goal ids are the launcher's, unique over every arm.
            std::lock_guard lk(seen_.m);
            if (s.state() == msg::GOAL_COMPLETED || s.state() == msg::GOAL_STOPPED) {
              seen_.goal_end.emplace(s.goal_id(), s);
              return;
            }
            seen_.goal_status.emplace(s.goal_id(), s);
          }});
      link.run_state_reader = participant_->create_reader<msg::RunState>(
          link.topic("bolter/run_state"),
          bt::ReaderOptions<msg::RunState>{
              .on_sample = [this, arm = link.arm](const msg::RunState& s) {
                if (s.phase() != msg::RUN_PAUSED) return;
                std::lock_guard lk(seen_.m);
                seen_.saw_pause(arm, s.header().tick());
              }});
    }
    if (drives()) {
      event_writer_ = participant_->create_writer<msg::RunEvent>("bolter/run_event");
      run_command_writer_ = participant_->create_writer<msg::RunCommand>("bolter/run_command");
    }
  } catch (const std::exception& e) {
    warn(fmt::format("cannot start the launcher's DDS participant: {}", e.what()));
    return 1;
  }

  if (!opt_.record_dir.empty()) say(fmt::format("recording into {}/", opt_.record_dir.string()));
  bool ok = start_processes() && wait_ready() && (!drives() || run_scenario());
  if (ok && !scenario_ && end_tick_ == 0) say(live_hint());
  if (ok) wait_until_end();
  if (interrupted())
    say(fmt::format("interrupted (signal {}): stopping", g_signal.load()));
  else if (ok && !failed_)
    say(fmt::format("run ended at tick {}: stopping", end_tick_));

  const auto t_stop = Clock::now();
  const auto killed =
      sup_
          ? sup_->stop(std::chrono::milliseconds(static_cast<long>(dep_.shutdown_timeout_s * 1000)))
          : std::vector<std::string>{};
  // Exits during stop() are expected (SIGTERM): only SIGKILLed ones are a failure.
  if (!killed.empty()) {
    const std::string names = fmt::format("{}", fmt::join(killed, ", "));
    warn(fmt::format("killed after {:.1f} s without exiting on SIGTERM: {}",
                     dep_.shutdown_timeout_s, names));
    failed_ = true;
  }
  if (sup_) {
    // A process that exited non-zero on SIGTERM did not shut down cleanly.
    for (size_t i = 0; i < sup_->size(); ++i) {
      const auto code = sup_->exit_code(i);
      if (code && *code != 0 && *code != 128 + SIGTERM &&
          std::find(killed.begin(), killed.end(), sup_->name(i)) == killed.end() &&
          stop_exit_reported_.insert(i).second) {
        warn(fmt::format("process '{}' exited with status {} when stopped", sup_->name(i), *code));
        failed_ = true;
      }
    }
    say(fmt::format("stopped {} processes in {:.3f} s", sup_->size(), seconds_since(t_stop)));
    // All processes' CPU, and from tick 0 on (a restarted process's lives added up).
    double cpu = 0.0, startup = 0.0;
    std::string per, since;
    for (size_t i = 0; i < sup_->size(); ++i) {
      const double used = sup_->cpu_seconds(i);
      const double before = i < cpu_at_tick0_.size() ? cpu_at_tick0_[i] : 0.0;
      cpu += used;
      startup += before;
      per += fmt::format("{}{} {:.2f}", i ? ", " : "", sup_->name(i), used);
      since += fmt::format("{}{} {:.2f}", i ? ", " : "", sup_->name(i), used - before);
    }
    say(fmt::format("CPU (user+sys) of all processes: {:.3f} s ({})", cpu, per));
    if (!cpu_at_tick0_.empty()) {
      say(fmt::format("CPU from tick 0 to the end: {:.3f} s (start-up before it: {:.3f} s)",
                      cpu - startup, startup));
      say(fmt::format("CPU from tick 0 to the end per process: {}", since));
    }
    if (!crashes_restarted_.empty()) {
      const std::string names = fmt::format("{}", fmt::join(crashes_restarted_, ", "));
      warn(fmt::format("{} crash(es) during the run, restarted by policy: {}",
                       crashes_restarted_.size(), names));
    }
    if (!crashes_kept_going_.empty()) {
      const std::string names = fmt::format("{}", fmt::join(crashes_kept_going_, ", "));
      warn(fmt::format("{} crash(es) during the run, not restarted (--keep-going): {}",
                       crashes_kept_going_.size(), names));
      failed_ = true;
    }
  }
  arms_.clear();
  event_writer_ = {};
  run_command_writer_ = {};
  participant_.reset();

  // Nothing of ours may stay in /dev/shm.
  std::vector<std::string> left;
  for (const auto& e : shm_entries())
    if (!shm_before.count(e)) left.push_back(e);
  if (!left.empty()) {
    const std::string names = fmt::format("{}", fmt::join(left, ", "));
    warn(fmt::format("new files in /dev/shm after the run: {}", names));
    failed_ = true;
  }
  if (sup_) report_metrics();
  report_recording();
  if (!opt_.keep_run_dir && opt_.run_dir.string().find("/bolter-run-") != std::string::npos)
    fs::remove_all(opt_.run_dir);
  else
    say(fmt::format("run directory kept: {}", opt_.run_dir.string()));
  if (interrupted() && !failed_) {
    say("interrupted; everything stopped cleanly");
    return 130;
  }
  const bool success = ok && !failed_;
  say(success ? "OK" : "FAILED");
  return success ? 0 : 1;
}

void Observed::saw_tick(const std::string& arm, std::uint64_t tick) {
  auto& t = tick_of[arm];
  t = std::max(t, tick);
  if (tick_of.size() < arms) return;
  std::uint64_t least = t;
  for (const auto& [name, k] : tick_of) least = std::min(least, k);
  plant_tick = least;
}

void Observed::saw_pause(const std::string& arm, std::uint64_t tick) {
  auto& by = paused_by[tick];
  by.insert(arm);
  if (by.size() == arms) paused_at.insert(tick);
}

}  // namespace bolter::launch_cli
